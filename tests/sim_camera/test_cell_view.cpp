// vigor_sim_camera: the eye-in-hand camera's pose from the joints and the cell geometry, its
// cell model (the one robot_sim reads), the rendered view, the joint-state reading and the delay
// line.

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <mutex>
#include <opencv2/core.hpp>
#include <thread>
#include <vector>

#include "vigor/geometry/se3.hpp"
#include "vigor/kinematics/rx90.hpp"
#include "vigor/robot_sim/sim_parameters.hpp"
#include "vigor/runtime/parameters.hpp"
#include "vigor/sim_camera/cell_view_config.hpp"
#include "vigor/sim_camera/delay_line.hpp"
#include "vigor/sim_camera/eye_in_hand_view.hpp"

namespace vigor::sim_camera {
namespace {

using kinematics::JointVector;

CellViewConfig default_config() {
  CellViewConfig c;
  runtime::Parameters p("test");
  c.declare(p);
  return c;
}

CellViewConfig clean_config() {
  CellViewConfig c = default_config();
  c.noise_sigma = 0;
  return c;
}

TEST(CellViewConfig, ReadsTheCellModelRobotSimReads) {
  // One world file for both simulators: the same YAML gives both the same cell.
  const std::string yaml = R"(
cell:
  camera_from_flange:
    translation: [0.01, 0.07, -0.06]
    rotation: [0, 0, 0.1]
  turntable:
    present: true
    angle: 0.2
    base_from_turntable:
      translation: [0.6, 0.05, 0.02]
      rotation: [0, 0, 0.3]
)";
  CellViewConfig view;
  runtime::Parameters ours("sim_camera");
  view.declare(ours);
  ours.load_string(yaml, "cell.yaml");
  robot_sim::SimParameters sim;
  runtime::Parameters theirs("robot_sim");
  sim.declare(theirs);
  theirs.load_string(yaml, "cell.yaml");

  EXPECT_EQ(cell::first_difference(view.cell, sim.cell), "");
  const cell::CellModel m = view.cell.model();
  EXPECT_TRUE(m.camera_from_flange.isApprox(
      geometry::from_translation_rotvec({0.01, 0.07, -0.06}, {0, 0, 0.1})));
  EXPECT_TRUE(m.turntable.base_from_turntable.isApprox(
      geometry::from_translation_rotvec({0.6, 0.05, 0.02}, {0, 0, 0.3})));
  EXPECT_TRUE(m.turntable.present);
  EXPECT_DOUBLE_EQ(m.turntable.initial_angle, 0.2);
  // A world given to only one of them is a difference that names its key.
  theirs.set_override("cell.turntable_from_part.translation=[0, 0, 0.02]");
  EXPECT_EQ(cell::first_difference(view.cell, sim.cell), "cell.turntable_from_part.translation");
}

TEST(CellViewConfig, RefusesBadValuesNamingTheKey) {
  CellViewConfig view;
  runtime::Parameters p("sim_camera");
  view.declare(p);
  try {
    p.load_string("render:\n  noise_sigma: -1\n", "bad.yaml");
    FAIL() << "a negative noise was accepted";
  } catch (const runtime::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("render.noise_sigma"), std::string::npos) << e.what();
  }
}

TEST(EyeInHandView, CameraFromObjectComposesTheCell) {
  const CellViewConfig c = clean_config();
  const EyeInHandView view = EyeInHandView::from_config(c);
  const auto arm = kinematics::rx90_model();
  const JointVector q = (JointVector() << 0.1, -0.5, -1.8, 0.2, -0.7, 0.3).finished();
  const cell::CellModel m = c.cell.model();
  const Eigen::Isometry3d expected = m.camera_from_flange * arm.base_from_flange(q).inverse() *
                                     m.turntable.base_from_turntable * m.turntable_from_part;
  EXPECT_TRUE(view.camera_from_object(q, 0.0).isApprox(expected, 1e-12));
  // Without a turntable the angle changes nothing.
  EXPECT_TRUE(view.camera_from_object(q, 0.7).isApprox(expected, 1e-12));
}

TEST(EyeInHandView, TurntableTurnsThePartAboutItsAxis) {
  CellViewConfig c = clean_config();
  c.cell.turntable_present = true;
  c.cell.base_from_turntable_translation = {0.55, 0.02, 0.0};
  c.cell.turntable_from_part_translation = {0.03, -0.02, 0.01};
  const EyeInHandView view = EyeInHandView::from_config(c);
  const JointVector q = kinematics::rx90_ready_joints();
  const cell::CellModel m = c.cell.model();
  const Eigen::Isometry3d base_from_camera = view.camera_from_object(q, 0).inverse() *
                                             m.turntable_from_part.inverse() *
                                             m.turntable.base_from_turntable.inverse();
  const double angle = 15.0 * M_PI / 180.0;
  // The part's origin in the base frame, before and after the turn.
  const Eigen::Vector3d p0 = (base_from_camera * view.camera_from_object(q, 0)).translation();
  const Eigen::Vector3d p1 = (base_from_camera * view.camera_from_object(q, angle)).translation();
  const Eigen::Vector3d axis(0.55, 0.02, 0.0);
  const Eigen::Vector2d r0 = (p0 - axis).head<2>(), r1 = (p1 - axis).head<2>();
  EXPECT_NEAR(r0.norm(), r1.norm(), 1e-12);
  EXPECT_NEAR(std::atan2(r0.x() * r1.y() - r0.y() * r1.x(), r0.dot(r1)), angle, 1e-12);
  EXPECT_NEAR(p0.z(), p1.z(), 1e-12);
}

TEST(EyeInHandView, ReadyPoseLooksDownAtThePartInTheMiddleOfTheImage) {
  const EyeInHandView view = EyeInHandView::from_config(clean_config());
  const Eigen::Isometry3d camera_from_object =
      view.camera_from_object(kinematics::rx90_ready_joints(), 0.0);
  const Eigen::Vector3d origin = camera_from_object.translation();
  // Part 0.31..0.42 m in front (README: 0.35-0.40 m keeps the part in view).
  EXPECT_GT(origin.z(), 0.30);
  EXPECT_LT(origin.z(), 0.42);
  // Object z (up) points back at the camera.
  EXPECT_LT(camera_from_object.linear().col(2).z(), -0.99);
  Eigen::Vector2d pixel;
  ASSERT_TRUE(view.camera().project(origin, pixel));
  EXPECT_NEAR(pixel.x(), 319.5, 20);
  EXPECT_NEAR(pixel.y(), 239.5, 20);
  // Every model vertex is in the image.
  for (const auto& v : view.model().vertices) {
    ASSERT_TRUE(view.camera().project(camera_from_object * v, pixel));
    EXPECT_TRUE(view.camera().in_image(pixel)) << v.transpose() << " -> " << pixel.transpose();
  }
}

TEST(EyeInHandView, RendersThePartWhereItProjects) {
  CellViewConfig c = clean_config();
  c.clutter = false;
  c.background_grey = 30;
  EyeInHandView view = EyeInHandView::from_config(c);
  const JointVector q = kinematics::rx90_ready_joints();
  const cv::Mat image = view.render(q, 0.0);
  ASSERT_EQ(image.type(), CV_8UC1);
  ASSERT_EQ(image.cols, 640);
  ASSERT_EQ(image.rows, 480);
  // A point on the plate's top face between the stiffeners (object (0, 0.01, 0)) is lit, the
  // image corners (beyond the part) are the background.
  Eigen::Vector2d pixel;
  ASSERT_TRUE(
      view.camera().project(view.camera_from_object(q, 0) * Eigen::Vector3d(0, 0.01, 0), pixel));
  const int on_part =
      image.at<std::uint8_t>(static_cast<int>(pixel.y()), static_cast<int>(pixel.x()));
  EXPECT_GT(on_part, 60);
  EXPECT_EQ(image.at<std::uint8_t>(2, 2), 30);
  EXPECT_EQ(image.at<std::uint8_t>(477, 637), 30);
}

TEST(EyeInHandView, SameSeedSameImageAndTheNoiseIsSeeded) {
  const JointVector q = kinematics::rx90_ready_joints();
  CellViewConfig c = default_config();  // clutter and noise on
  EyeInHandView a = EyeInHandView::from_config(c);
  EyeInHandView b = EyeInHandView::from_config(c);
  const cv::Mat ia = a.render(q, 0), ib = b.render(q, 0);
  EXPECT_EQ(cv::norm(ia, ib, cv::NORM_INF), 0.0);
  c.seed = 2;
  EyeInHandView d = EyeInHandView::from_config(c);
  EXPECT_GT(cv::norm(ia, d.render(q, 0), cv::NORM_INF), 0.0);
}

TEST(EyeInHandView, MovingTheArmMovesTheImage) {
  EyeInHandView view = EyeInHandView::from_config(clean_config());
  JointVector q = kinematics::rx90_ready_joints();
  const cv::Mat before = view.render(q, 0);
  q(5) += 0.05;  // turn the wrist: the part turns in the image
  EXPECT_GT(cv::norm(before, view.render(q, 0), cv::NORM_L1) / before.total(), 1.0);
}

TEST(EyeInHandView, BadModelFileIsNamed) {
  CellViewConfig c = clean_config();
  c.model_file = "/nonexistent/part.obj";
  try {
    EyeInHandView::from_config(c);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/part.obj"), std::string::npos) << e.what();
  }
}

TEST(CellJoints, SixJointsThenTheTurntable) {
  const std::vector<double> p = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7};
  auto j = cell_joints_from({"j1", "j2", "j3", "j4", "j5", "j6", "turntable"}, p);
  ASSERT_TRUE(j);
  EXPECT_DOUBLE_EQ(j->q(5), 0.6);
  ASSERT_TRUE(j->turntable_angle);
  EXPECT_DOUBLE_EQ(*j->turntable_angle, 0.7);
  // By name when it is not seventh.
  j = cell_joints_from({"j1", "j2", "j3", "j4", "j5", "j6", "gripper", "turntable"},
                       {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 9.0, -0.3});
  ASSERT_TRUE(j && j->turntable_angle);
  EXPECT_DOUBLE_EQ(*j->turntable_angle, -0.3);
  // No turntable entry.
  j = cell_joints_from({}, {0.1, 0.2, 0.3, 0.4, 0.5, 0.6});
  ASSERT_TRUE(j);
  EXPECT_FALSE(j->turntable_angle);
}

TEST(CellJoints, RefusesShortOrNonFiniteStates) {
  std::string why;
  EXPECT_FALSE(cell_joints_from({}, {0.1, 0.2, 0.3}, &why));
  EXPECT_NE(why.find("3 entries"), std::string::npos) << why;
  EXPECT_FALSE(cell_joints_from({}, {0.1, 0.2, NAN, 0.4, 0.5, 0.6}, &why));
  EXPECT_NE(why.find("position[2]"), std::string::npos) << why;
  EXPECT_FALSE(cell_joints_from({}, {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, INFINITY}, &why));
  EXPECT_NE(why.find("turntable"), std::string::npos) << why;
}

TEST(DelayLine, ReleasesEachItemInOrderNotBeforeItsDueTime) {
  using Clock = std::chrono::steady_clock;
  std::mutex mutex;
  std::vector<std::pair<int, Clock::time_point>> released;
  std::vector<Clock::time_point> due;
  {
    DelayLine<int> line([&](int& i) {
      std::lock_guard lock(mutex);
      released.emplace_back(i, Clock::now());
    });
    const auto start = Clock::now();
    for (int i = 0; i < 10; ++i) {
      due.push_back(start + std::chrono::milliseconds(5 * i + 20));
      line.push(due.back(), int{i});
    }
    while (true) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      std::lock_guard lock(mutex);
      if (released.size() == 10) break;
    }
  }
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(released[i].first, i);
    EXPECT_GE(released[i].second, due[i]);
  }
}

TEST(DelayLine, StopDropsWhatIsNotDueAndAFullLineDropsTheOldest) {
  int calls = 0;
  DelayLine<int> line([&](int&) { ++calls; }, 2);
  const auto later = std::chrono::steady_clock::now() + std::chrono::hours(1);
  for (int i = 0; i < 5; ++i) line.push(later, int{i});
  EXPECT_EQ(line.pending(), 2u);
  EXPECT_EQ(line.dropped(), 3u);
  line.stop();
  EXPECT_EQ(calls, 0);
}

}  // namespace
}  // namespace vigor::sim_camera
