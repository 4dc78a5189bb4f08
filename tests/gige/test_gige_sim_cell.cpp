// gige_sim --cell: the simulated GigE camera shows the eye-in-hand view of the cell rendered
// from robot/joint_state, captured here through Aravis' GigE Vision stack (vigor_camera_gige).

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <mutex>
#include <opencv2/core.hpp>
#include <optional>
#include <thread>
#include <vigor/camera_gige/gige_camera.hpp>

#include "fake_camera_process.hpp"
#include "vigor/kinematics/rx90.hpp"
#include "vigor/runtime/parameters.hpp"
#include "vigor/runtime/participant.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/sim_camera/eye_in_hand_view.hpp"
#include "vigor/test/test_env.hpp"

namespace {

using namespace std::chrono_literals;
using namespace vigor;
using vigor::test::eventually;

const std::vector<std::string> kViewSettings = {"render.noise_sigma=0", "render.seed=3"};

msg::JointState joint_state(const kinematics::JointVector& q) {
  msg::JointState m;
  m.header().stamp_ns(runtime::now_ns());
  m.name({"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6", "turntable"});
  m.position({q(0), q(1), q(2), q(3), q(4), q(5), 0.0});
  return m;
}

TEST(GigeSimCell, FramesAreTheRenderedViewOfTheJoints) {
  ASSERT_FALSE(camera_gige::testing::gvcp_port_in_use()) << "another camera serves 127.0.0.1";
  std::vector<std::string> argv = {test::bin("gige_sim"), "--cell", "-i", "127.0.0.1",
                                   "-s", "VIGORCELL", "--frame-rate", "20", "--name",
                                   "gige_sim_cell", "--domain", std::to_string(test::domain_id())};
  for (const auto& s : kViewSettings) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  runtime::ChildProcess sim(runtime::ProcessSpec{argv, {}, {}, {}});
  ASSERT_TRUE(eventually([] { return camera_gige::testing::gvcp_port_in_use(); }, 20s))
      << "gige_sim --cell did not start serving";

  runtime::Participant participant(
      runtime::ParticipantOptions{"gige_sim_cell_test", test::domain_id(), "", "vigor_participant"});
  std::mutex mutex;
  std::optional<msg::Health> health;
  runtime::Subscriber<msg::Health> health_sub(
      participant, "health", runtime::QosKind::kLatched,
      [&](const msg::Health& h, const runtime::SampleMeta&) {
        if (h.name().to_string() != "gige_sim_cell") return;
        std::lock_guard lock(mutex);
        health = h;
      });
  const auto severity = [&]() -> std::optional<msg::Severity> {
    std::lock_guard lock(mutex);
    if (!health) return std::nullopt;
    return health->severity();
  };

  camera_gige::CameraConfig config;
  config.device = "127.0.0.1";
  config.packet_size = 8192;
  camera_gige::GigeCamera camera(config);
  std::vector<cv::Mat> black, rendered;
  bool joints_sent = false;
  camera.start([&](const camera_gige::FrameView& f) {
    const cv::Mat view(f.height, f.width, CV_8UC1, const_cast<std::uint8_t*>(f.data), f.stride);
    std::lock_guard lock(mutex);
    if (!joints_sent) {
      if (black.size() < 3) black.push_back(view.clone());
    } else if (rendered.size() < 40) {
      rendered.push_back(view.clone());
    }
  });
  ASSERT_TRUE(eventually(
      [&] {
        std::lock_guard lock(mutex);
        return black.size() >= 3;
      },
      20s));
  EXPECT_EQ(severity(), msg::HEALTH_WARNING);
  for (const auto& b : black) EXPECT_EQ(cv::countNonZero(b), 0) << "an image before any joint state";

  kinematics::JointVector q = kinematics::rx90_ready_joints();
  q(5) += 0.1;
  runtime::Publisher<msg::JointState> pub(participant, "robot/joint_state", runtime::QosKind::kState);
  ASSERT_TRUE(eventually([&] { return pub.matched() > 0; }, 20s));
  {
    std::lock_guard lock(mutex);
    joints_sent = true;
  }
  std::atomic<bool> stop{false};
  std::thread publisher([&] {
    while (!stop) {
      pub.publish(joint_state(q));
      std::this_thread::sleep_for(20ms);
    }
  });
  const bool enough = eventually(
      [&] {
        std::lock_guard lock(mutex);
        return rendered.size() >= 40;
      },
      40s);
  const bool healthy = eventually([&] { return severity() == msg::HEALTH_OK; }, 5s);
  stop = true;
  publisher.join();
  camera.stop();
  ASSERT_TRUE(enough);
  EXPECT_TRUE(healthy);

  sim_camera::CellViewConfig c;
  runtime::Parameters p("reference");
  c.declare(p);
  for (const auto& s : kViewSettings) p.set_override(s);
  sim_camera::EyeInHandView reference = sim_camera::EyeInHandView::from_config(c);
  const cv::Mat expected = reference.render(q, 0.0);
  // The first frames may still be black or show the joints' arrival; the last ones must match.
  int matching = 0;
  for (size_t i = 0; i < rendered.size(); ++i) {
    ASSERT_EQ(rendered[i].size(), expected.size());
    const double worst = cv::norm(rendered[i], expected, cv::NORM_INF);
    if (worst <= 1.0) ++matching;
    if (i >= 20) {
      EXPECT_LE(worst, 1.0) << "frame " << i;
    }
  }
  EXPECT_GE(matching, 20);
  const auto status = sim.stop();
  EXPECT_TRUE(status.success()) << status.describe();
}

}  // namespace
