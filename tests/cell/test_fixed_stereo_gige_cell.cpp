// The fixed-stereo cell with its rig behind the GigE Vision stack
// (deploy/cell-fixed-stereo-gige.yaml: two gige_sim on 127.0.0.2 and 127.0.0.3, two camera_gige)
// driven through the paper's §4.1 experiment (deploy/demo-fixed-stereo-registered.yaml), as
// test_fixed_stereo_cell drives the stereo_sim cell. The two cameras' frames of one exposure must
// pair in the servo: their stamps are the same grid instant, crossing Aravis as the frames' device
// timestamps. The launch runs in a network namespace of the test's own whose lo carries the two
// addresses (vigor/test/loopback_namespace.hpp; needs root, else skipped).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <filesystem>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>

#include "vigor/operator_tool/cell_client.hpp"
#include "vigor/runtime/participant.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/test/loopback_namespace.hpp"
#include "vigor/test/test_env.hpp"

using namespace vigor;
using test::source_dir;

namespace {

TEST(FixedStereoGigeCell, ServoesHomeThroughGigEVisionWithPairedFrames) {
  const std::string no_namespace = test::enter_loopback_namespace({"127.0.0.2", "127.0.0.3"});
  if (!no_namespace.empty()) GTEST_SKIP() << no_namespace;
  const auto dir =
      std::filesystem::temp_directory_path() / ("vigor_stereo_gige_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);

  // Hears every heartbeat of the cell, for the pairing counters after the launch has ended.
  runtime::Participant participant(runtime::ParticipantOptions{
      "test_fixed_stereo_gige_cell", test::domain_id(), "", "vigor_participant"});
  operator_tool::CellClient cell(participant, "test_fixed_stereo_gige_cell");
  // When each camera's points of each stamp arrived here: which exposures both cameras gave,
  // and how far apart (the servo waits pair.wait_ms for a partner).
  std::mutex points_mutex;
  std::map<std::int64_t, std::array<std::int64_t, 2>> arrivals;
  const auto on_points = [&](int c) {
    return [&, c](const msg::ImagePoints& m, const runtime::SampleMeta&) {
      std::lock_guard lock(points_mutex);
      arrivals.try_emplace(m.header().stamp_ns(), std::array<std::int64_t, 2>{0, 0})
          .first->second[static_cast<std::size_t>(c)] = runtime::monotonic_ns();
    };
  };
  runtime::Subscriber<msg::ImagePoints> left_points(participant, "markers/left/points",
                                                    runtime::QosKind::kState, on_points(0));
  runtime::Subscriber<msg::ImagePoints> right_points(participant, "markers/right/points",
                                                     runtime::QosKind::kState, on_points(1));

  std::mutex mutex;
  std::string all, result;
  runtime::ChildProcess launch(runtime::ProcessSpec{
      {test::bin("vigor"), "launch", source_dir() + "/deploy/cell-fixed-stereo-gige.yaml",
       source_dir() + "/deploy/demo-fixed-stereo-registered.yaml", "--domain",
       std::to_string(test::domain_id())},
      {{"VIGOR_RUN_DIR", dir.string()},
       {"VIGOR_GOAL_SOURCE", "taught"},
       {"VIGOR_ARM_INTERLOCKS", "none"},
       {"VIGOR_CONTROLLER_PORT", std::to_string(31000 + test::domain_id())}},
      [&](const std::string& line) {
        std::lock_guard lock(mutex);
        all += line + "\n";
        const auto brace = line.find("{\"experiment\"");
        if (brace != std::string::npos) result = line.substr(brace);
      },
      {}});
  const auto status = launch.wait_for(std::chrono::seconds(240));
  ASSERT_TRUE(status.has_value()) << "the demo did not finish\n" << all;
  std::lock_guard lock(mutex);
  ASSERT_FALSE(result.empty()) << all;
  const auto j = nlohmann::json::parse(result);
  EXPECT_TRUE(j["converged"].get<bool>()) << all;
  EXPECT_GE(j["start_offset_mm"].get<double>(), 40.0);
  EXPECT_GT(j["start_error_px"].get<double>(), 10.0) << result;
  EXPECT_LT(j["final_error_px"].get<double>(), 0.1) << result;
  EXPECT_LT(j["joint_error_max_deg"].get<double>(), 0.1) << result;
  EXPECT_LT(j["cartesian_error_mm"].get<double>(), 1.0) << result;
  EXPECT_TRUE(status->success()) << status->describe() << "\n" << all;
  for (const char* p : {"robot_sim", "robot_gateway", "gige_sim_left", "gige_sim_right",
                        "camera_left", "camera_right", "marker_tracker", "ibvs_servo"}) {
    EXPECT_NE(all.find(std::string("'") + p + "' stopped cleanly"), std::string::npos) << p;
  }

  // The frames came through Aravis, and the servo paired the two cameras' points by stamp.
  const double paired = cell.stat("ibvs_servo.paired"), unpaired = cell.stat("ibvs_servo.unpaired");
  std::cout << "through GigE: ibvs_servo paired " << paired << ", unpaired " << unpaired
            << "; camera_left delivered " << cell.stat("camera_left.delivered") << " failed "
            << cell.stat("camera_left.failed") << " clock_offset_ms "
            << cell.stat("camera_left.clock_offset_ms") << "; camera_right delivered "
            << cell.stat("camera_right.delivered") << " failed " << cell.stat("camera_right.failed")
            << " clock_offset_ms " << cell.stat("camera_right.clock_offset_ms")
            << "; gige_sim render_ms " << cell.stat("gige_sim_left.render_ms") << " / "
            << cell.stat("gige_sim_right.render_ms") << ", skipped "
            << cell.stat("gige_sim_left.skipped") << " / " << cell.stat("gige_sim_right.skipped")
            << std::endl;
  std::vector<double> skew_ms;
  int one_camera = 0;
  {
    std::lock_guard points_lock(points_mutex);
    for (const auto& [stamp, t] : arrivals) {
      if (t[0] == 0 || t[1] == 0) {
        ++one_camera;
      } else {
        skew_ms.push_back(std::abs(static_cast<double>(t[0] - t[1])) * 1e-6);
      }
    }
  }
  std::sort(skew_ms.begin(), skew_ms.end());
  ASSERT_FALSE(skew_ms.empty()) << "no stamp came from both cameras";
  std::cout << "stamps from both cameras " << skew_ms.size() << ", from one only " << one_camera
            << "; arrival skew ms p50 " << skew_ms[skew_ms.size() / 2] << " p99 "
            << skew_ms[skew_ms.size() * 99 / 100] << " max " << skew_ms.back() << std::endl;
  // Equal stamps: every exposure both cameras delivered crossed Aravis with the same grid
  // instant (the stamps of the default estimated mapping differ by a few ms and match none: with
  // it TEACH is refused, no paired sample). An exposure from one camera only is one the other
  // skipped, its render having overrun the 40 ms period (gige_sim's `skipped`): about 1 % on the
  // idle machine, a third or more beside a parallel build; not judged here.
  EXPECT_GT(skew_ms.size(), 100u);
  EXPECT_GT(cell.stat("camera_left.delivered"), 100);
  EXPECT_GT(cell.stat("camera_right.delivered"), 100);
  // And the servo paired them (pair.tolerance_ms 1); those it did not came before it started,
  // or had their partner more than pair.wait_ms (30 ms) late: 4-12 % on this machine, a fifth
  // when renders overrun the period on average (load 10).
  EXPECT_GT(paired, 0.7 * static_cast<double>(skew_ms.size()))
      << "the two cameras' frames of one exposure do not pair";
}

}  // namespace
