// gige_sim source=rig: two instances on 127.0.0.2 and 127.0.0.3 are the fixed stereo rig through
// GigE Vision. Captured here through Aravis (vigor_camera_gige, one by serial number, one by
// address), each shows its rig camera's view of the joints it is sent, and the two frames of one
// exposure carry the same device timestamp: a multiple of the frame period, the grid both
// cameras expose on. The test runs in a network namespace of its own whose lo carries the two
// addresses (vigor/test/loopback_namespace.hpp).
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <map>
#include <mutex>
#include <opencv2/core.hpp>
#include <set>
#include <thread>
#include <vigor/camera_gige/gige_camera.hpp>

#include "vigor/geometry/camera_model.hpp"
#include "vigor/kinematics/rx90.hpp"
#include "vigor/runtime/parameters.hpp"
#include "vigor/runtime/participant.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/sim_camera/rig_view.hpp"
#include "vigor/test/loopback_namespace.hpp"
#include "vigor/test/output_lines.hpp"
#include "vigor/test/run_command.hpp"
#include "vigor/test/test_env.hpp"

namespace {

using namespace std::chrono_literals;
using namespace vigor;
using test::eventually;
using test::source_dir;

constexpr double kRateHz = 10;  // light on the 2 cores; the grid is what matters
constexpr std::int64_t kPeriodNs = 100'000'000;

const std::string& loopback_namespace() {
  static const std::string why_not = test::enter_loopback_namespace({"127.0.0.2", "127.0.0.3"});
  return why_not;
}

std::vector<std::string> view_settings() {
  const std::string d = source_dir() + "/deploy";
  return {"model_file=" + d + "/models/ship_part.obj",
          "patches_file=" + d + "/models/effector_patches.yaml", "render.noise_sigma=0"};
}

std::filesystem::path scratch_dir() {
  const auto dir =
      std::filesystem::temp_directory_path() / ("vigor_gige_rig_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

std::vector<std::string> rig_camera_argv(const std::string& camera, const std::string& address,
                                         const std::string& serial,
                                         const std::filesystem::path& info) {
  std::vector<std::string> argv = {test::bin("gige_sim"),
                                   "--set",
                                   "source=rig",
                                   "--set",
                                   "rig.camera=" + camera,
                                   "-i",
                                   address,
                                   "-s",
                                   serial,
                                   "--frame-rate",
                                   std::to_string(kRateHz),
                                   "--config",
                                   source_dir() + "/deploy/config/fixed-stereo-cell.yaml",
                                   "--set",
                                   "camera_info_out=" + info.string(),
                                   "--name",
                                   "gige_sim_" + camera,
                                   "--domain",
                                   std::to_string(test::domain_id())};
  for (const auto& s : view_settings()) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  return argv;
}

msg::JointState joint_state(const kinematics::JointVector& q) {
  msg::JointState m;
  m.header().stamp_ns(runtime::now_ns());
  m.name({"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6"});
  m.position({q(0), q(1), q(2), q(3), q(4), q(5)});
  return m;
}

// Opens a camera once its gige_sim serves (a process started a moment ago).
std::unique_ptr<camera_gige::GigeCamera> open(const std::string& device) {
  camera_gige::CameraConfig c;
  c.device = device;
  c.packet_size = 8192;  // the fake camera does not answer packet-size negotiation
  c.timestamp = "device";
  std::unique_ptr<camera_gige::GigeCamera> camera;
  std::string last_error;
  eventually(
      [&] {
        try {
          camera = std::make_unique<camera_gige::GigeCamera>(c);
          return true;
        } catch (const camera_gige::DeviceError& e) {
          last_error = e.what();
          return false;
        }
      },
      30s);
  if (!camera) ADD_FAILURE() << "cannot open " << device << ": " << last_error;
  return camera;
}

struct Frame {
  std::int64_t stamp_ns;
  cv::Mat image;
};

TEST(GigeSimRig, TwoCamerasOnTwoAddressesExposeOnOneGridAndShowTheirRigViews) {
  if (!loopback_namespace().empty()) GTEST_SKIP() << loopback_namespace();
  const auto dir = scratch_dir();
  const auto left_info = dir / "left.yaml", right_info = dir / "right.yaml";
  test::OutputLines left_out, right_out;
  runtime::ChildProcess left_sim(runtime::ProcessSpec{
      rig_camera_argv("left", "127.0.0.2", "VIGOR-LEFT", left_info), {}, left_out.sink(), {}});
  runtime::ChildProcess right_sim(runtime::ProcessSpec{
      rig_camera_argv("right", "127.0.0.3", "VIGOR-RIGHT", right_info), {}, right_out.sink(), {}});

  // One by serial number (Aravis' discovery, on this namespace's lo), one by address.
  auto left = open("VIGOR-LEFT");
  auto right = open("127.0.0.3");
  ASSERT_TRUE(left && right) << left_out.dump() << right_out.dump();
  EXPECT_EQ(left->device_info().address, "127.0.0.2");
  EXPECT_EQ(right->device_info().serial, "VIGOR-RIGHT");
  EXPECT_EQ(left->payload_bytes(), 1024u * 768u);

  // The truth both instances render, from the same world file.
  sim_camera::RigViewConfig truth_config;
  runtime::Parameters p("truth");
  truth_config.declare(p);
  p.load_file(source_dir() + "/deploy/config/fixed-stereo-cell.yaml");
  for (const auto& s : view_settings()) p.set_override(s);
  auto truth = sim_camera::RigView::from_config(truth_config);
  const kinematics::JointVector q = kinematics::rx90_ready_joints();
  for (std::size_t i = 0; i < 2; ++i) {
    for (const auto& px : truth.patch_pixels(i, q)) ASSERT_TRUE(px) << "a patch unseen in " << i;
  }

  // camera_info_out: the rig's camera, for camera_gige's camera_info_file.
  for (const auto& [path, i] : {std::pair{left_info, 0}, std::pair{right_info, 1}}) {
    ASSERT_TRUE(std::filesystem::exists(path)) << path;
    const auto k = geometry::load_camera_info_yaml(path.string());
    const auto& t = truth.camera(static_cast<std::size_t>(i)).intrinsics;
    EXPECT_EQ(k.width, t.width);
    EXPECT_EQ(k.height, t.height);
    EXPECT_DOUBLE_EQ(k.fx, t.fx);
    EXPECT_DOUBLE_EQ(k.cy, t.cy);
  }

  runtime::Participant participant(
      runtime::ParticipantOptions{"gige_sim_rig_test", test::domain_id(), "", "vigor_participant"});
  runtime::Publisher<msg::JointState> pub(participant, "robot/joint_state",
                                          runtime::QosKind::kState);
  ASSERT_TRUE(eventually([&] { return pub.matched() >= 2; }, 20s));
  std::atomic<bool> stop{false};
  std::thread publisher([&] {
    while (!stop) {
      pub.publish(joint_state(q));
      std::this_thread::sleep_for(20ms);
    }
  });

  // Frames once the joints have had time to arrive (earlier ones may be black).
  const auto from = std::chrono::steady_clock::now() + 1s;
  std::mutex mutex;
  std::map<int, std::vector<Frame>> frames;
  const auto collect = [&](int camera) {
    return [&, camera](const camera_gige::FrameView& f) {
      if (std::chrono::steady_clock::now() < from) return;
      const cv::Mat view(f.height, f.width, CV_8UC1, const_cast<std::uint8_t*>(f.data), f.stride);
      std::lock_guard lock(mutex);
      if (frames[camera].size() < 20) frames[camera].push_back({f.host_timestamp_ns, view.clone()});
    };
  };
  left->start(collect(0));
  right->start(collect(1));
  const bool enough = eventually(
      [&] {
        std::lock_guard lock(mutex);
        return frames[0].size() >= 20 && frames[1].size() >= 20;
      },
      30s);
  const auto left_stats = left->statistics(), right_stats = right->statistics();
  stop = true;
  publisher.join();
  left->stop();
  right->stop();
  ASSERT_TRUE(enough) << left_out.dump() << right_out.dump();

  std::lock_guard lock(mutex);
  std::set<std::int64_t> left_stamps;
  for (const auto& f : frames[0]) left_stamps.insert(f.stamp_ns);
  int paired = 0;
  for (int c = 0; c < 2; ++c) {
    const cv::Mat expected = truth.render(static_cast<std::size_t>(c), q);
    for (const auto& f : frames[c]) {
      EXPECT_EQ(f.stamp_ns % kPeriodNs, 0) << "camera " << c << " stamp " << f.stamp_ns;
      ASSERT_EQ(f.image.size(), expected.size());
      EXPECT_LE(cv::norm(f.image, expected, cv::NORM_INF), 1.0) << "camera " << c;
      if (c == 1 && left_stamps.count(f.stamp_ns)) ++paired;
    }
  }
  // Both cameras expose at every grid instant unless one skipped it (a render slower than the
  // period on this loaded machine): nearly every right frame has a left frame of the same stamp.
  EXPECT_GE(paired, 16) << "of 20";
  EXPECT_GT(cv::norm(frames[0].back().image, frames[1].back().image, cv::NORM_L1), 0)
      << "the two cameras show the same image";
  // Device stamps: the smallest exposure-to-arrival delay, rendering and sending one frame.
  for (const auto& s : {left_stats, right_stats}) {
    ASSERT_TRUE(s.has_clock_offset);
    EXPECT_GT(s.clock_offset_ns, 0);
    EXPECT_LT(s.clock_offset_ns, kPeriodNs);
  }
  EXPECT_TRUE(left_sim.stop().success()) << left_out.dump();
  EXPECT_TRUE(right_sim.stop().success()) << right_out.dump();
}

TEST(GigeSimRig, RefusesAWrongRigCameraAndAContradictorySource) {
  if (!loopback_namespace().empty()) GTEST_SKIP() << loopback_namespace();
  auto r = test::run_command({test::bin("gige_sim"), "--set", "source=rig", "--set",
                              "rig.camera=middle", "-i", "127.0.0.2"});
  EXPECT_NE(r.exit_code(), 0);
  EXPECT_NE(r.output.find("rig.camera"), std::string::npos) << r.output;
  r = test::run_command({test::bin("gige_sim"), "--cell", "--set", "source=rig"});
  EXPECT_EQ(r.exit_code(), 2);
  EXPECT_NE(r.output.find("--cell contradicts --set source=rig"), std::string::npos) << r.output;
  // A rig key is unknown to the eye-in-hand source.
  r = test::run_command({test::bin("gige_sim"), "--cell", "--set", "rig.camera=left"});
  EXPECT_NE(r.exit_code(), 0);
  EXPECT_NE(r.output.find("rig.camera"), std::string::npos) << r.output;
}

}  // namespace
