// The whole fixed-stereo cell, every component in its own process (robot_sim over TCP, the
// gateway taking base-frame screws, the stereo rig simulator, the patch tracker, the image-based
// servo), driven through the paper's §4.1 experiment: register the patches' image position, move
// away, arm, servo home. Then the patch-loss policy through the whole cell, and the glints that
// must never become patches.
#include <gtest/gtest.h>

#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>

#include "vigor/kinematics/rx90.hpp"
#include "vigor/operator_tool/cell_client.hpp"
#include "vigor/runtime/parameters.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/sim_camera/rig_view.hpp"
#include "vigor/test/run_command.hpp"
#include "vigor/test/test_env.hpp"

using namespace vigor;
using runtime::ChildProcess;
using runtime::ProcessSpec;
using test::source_dir;

namespace {

std::filesystem::path run_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("vigor_stereo_" + name + "_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

// One of the demo files on the whole cell; the demo's JSON line, and the launch's output.
struct DemoRun {
  std::optional<runtime::ExitStatus> status;
  std::string all, result;
};

DemoRun run_demo(const std::string& demo_file, std::map<std::string, std::string> env) {
  std::mutex mutex;
  DemoRun run;
  env["VIGOR_RUN_DIR"] = run_dir(demo_file).string();
  env["VIGOR_CONTROLLER_PORT"] = std::to_string(31000 + test::domain_id());
  ChildProcess launch(ProcessSpec{
      {test::bin("vigor"), "launch", source_dir() + "/deploy/cell-fixed-stereo.yaml",
       source_dir() + "/deploy/" + demo_file, "--domain", std::to_string(test::domain_id())},
      env,
      [&](const std::string& line) {
        std::lock_guard lock(mutex);
        run.all += line + "\n";
        const auto brace = line.find("{\"experiment\"");
        if (brace != std::string::npos) run.result = line.substr(brace);
      },
      {}});
  run.status = launch.wait_for(std::chrono::seconds(240));
  std::lock_guard lock(mutex);
  return run;
}

// Paper §3.3-3.4: the reference pair at the taught pose, the workpiece moved by a rigid motion and
// the rig swung on its stand, the goal through H, the servo home; judged against the truth.
TEST(FixedStereoCell, ReachesTheTaughtPoseOnAMovedWorkpieceThroughTheHomography) {
  const DemoRun run = run_demo("demo-fixed-stereo.yaml", {});
  ASSERT_TRUE(run.status.has_value()) << "the demo did not finish\n" << run.all;
  ASSERT_FALSE(run.result.empty()) << run.all;
  const auto j = nlohmann::json::parse(run.result);
  EXPECT_EQ(j["goal"], "transfer");
  EXPECT_TRUE(j["converged"].get<bool>()) << run.all;
  EXPECT_GT(j["goal_sigma_px"].get<double>(), 0.0) << run.result;
  EXPECT_LT(j["goal_sigma_px"].get<double>(), 0.5) << run.result;
  EXPECT_LT(j["final_error_px"].get<double>(), 0.1) << run.result;
  // Against the true goal (the taught pose carried by the workpiece's motion), not the servo's
  // own error: the paper's §4.2 figure is 10 to 1.5 mm.
  EXPECT_LT(j["cartesian_error_mm"].get<double>(), 1.0) << run.result;
  EXPECT_LT(j["joint_error_max_deg"].get<double>(), 0.1) << run.result;
  EXPECT_TRUE(run.status->success()) << run.status->describe() << "\n" << run.all;
  EXPECT_NE(run.all.find("the part moved by"), std::string::npos) << run.all;  // stereo_sim
  EXPECT_NE(run.all.find("'goal_transfer' stopped cleanly"), std::string::npos);

  // vigor plot on this real recording: Fig. 7 from the joints (no tracked pose in this cell),
  // Fig. 8 per camera against goal_transfer's goal.
  const auto recording = run_dir("demo-fixed-stereo.yaml") / "demo-fixed-stereo.mcap";
  const auto plots = run_dir("plots");
  const test::CommandResult plot =
      test::run_command({test::bin("vigor"), "plot", recording.string(), "-o", plots.string()});
  ASSERT_EQ(plot.exit_code(), 0) << plot.output;
  EXPECT_NE(plot.output.find("fig7_convergence.png: 7 joints"), std::string::npos) << plot.output;
  EXPECT_NE(plot.output.find("flange (forward kinematics) vs its final pose"), std::string::npos)
      << plot.output;
  for (const std::string camera : {"left", "right"}) {
    EXPECT_TRUE(std::filesystem::exists(plots / ("fig8_points_" + camera + ".png")));
    const auto at = plot.output.find("largest distance to the goal (goal/" + camera + "/points)");
    ASSERT_NE(at, std::string::npos) << plot.output;
    // "... -> 0.05 px": the distance at the end of the recording.
    const auto arrow = plot.output.find("-> ", at);
    ASSERT_NE(arrow, std::string::npos) << plot.output;
    EXPECT_LT(std::stod(plot.output.substr(arrow + 3)), 0.2) << plot.output;
  }
}

TEST(FixedStereoCell, ServoesHomeToTheRegisteredImagePosition) {
  const DemoRun run = run_demo("demo-fixed-stereo-registered.yaml",
                               {{"VIGOR_GOAL_SOURCE", "taught"}, {"VIGOR_ARM_INTERLOCKS", "none"}});
  const auto& status = run.status;
  const std::string& all = run.all;
  const std::string& result = run.result;
  ASSERT_TRUE(status.has_value()) << "the demo did not finish\n" << all;
  ASSERT_FALSE(result.empty()) << all;
  const auto j = nlohmann::json::parse(result);
  EXPECT_TRUE(j["converged"].get<bool>()) << all;
  EXPECT_GE(j["start_offset_mm"].get<double>(), 40.0);
  EXPECT_GT(j["start_error_px"].get<double>(), 10.0) << result;
  EXPECT_LT(j["final_error_px"].get<double>(), 0.1) << result;
  EXPECT_LT(j["joint_error_max_deg"].get<double>(), 0.1) << result;
  EXPECT_LT(j["cartesian_error_mm"].get<double>(), 1.0) << result;
  EXPECT_TRUE(status->success()) << status->describe() << "\n" << all;
  for (const char* p :
       {"robot_sim", "robot_gateway", "stereo_sim", "marker_tracker", "ibvs_servo"}) {
    EXPECT_NE(all.find(std::string("'") + p + "' stopped cleanly"), std::string::npos) << p;
  }
}

// The goal belongs to the workpiece where it was: the gateway does not arm before there is one,
// and when the workpiece is seen to move while the servo follows it, goal_transfer withdraws it
// and the gateway latches a stop (its interlock), although the servo and every other link are
// healthy. The launched cell, driven from here as an operator would.
TEST(FixedStereoCell, AWorkpieceThatMovesUnderTheServoStopsTheArm) {
  std::mutex mutex;
  std::string all;
  ChildProcess launch(
      ProcessSpec{{test::bin("vigor"), "launch", source_dir() + "/deploy/cell-fixed-stereo.yaml",
                   "--domain", std::to_string(test::domain_id())},
                  {{"VIGOR_RUN_DIR", run_dir("moved").string()},
                   {"VIGOR_CONTROLLER_PORT", std::to_string(31000 + test::domain_id())}},
                  [&](const std::string& line) {
                    std::lock_guard lock(mutex);
                    all += line + "\n";
                  },
                  {}});
  auto log = [&] {
    std::lock_guard lock(mutex);
    return all;
  };
  runtime::Participant participant(
      runtime::ParticipantOptions{"test_moved", test::domain_id(), "", "vigor_participant"});
  operator_tool::CellClient c(participant, "test_moved");
  using std::chrono::seconds;
  ASSERT_TRUE(test::eventually(
      [&] {
        return c.mode() == msg::ROBOT_DISARMED && c.stat("marker_tracker.left.visible") == 4 &&
               c.stat("marker_tracker.right.visible") == 4 &&
               c.stat("goal_transfer.references_taken") >= 0;
      },
      seconds(60)))
      << log();
  const std::vector<double> work = {0, -0.879804, -1.77224, 0, -0.489567, 0};
  c.send(msg::OP_MOVE_TO, "robot_gateway", work);
  ASSERT_TRUE(test::eventually([&] { return c.mode() == msg::ROBOT_MOVING; }, seconds(5)));
  ASSERT_TRUE(test::eventually([&] { return c.mode() == msg::ROBOT_DISARMED; }, seconds(60)));
  std::this_thread::sleep_for(std::chrono::seconds(1));
  c.send(msg::OP_TEACH, "goal_transfer");
  ASSERT_TRUE(
      test::eventually([&] { return c.stat("goal_transfer.references_taken") >= 1; }, seconds(20)))
      << c.message("goal_transfer") << "\n"
      << log();
  // No goal yet: ARM refused by the interlock.
  c.send(msg::OP_ARM, "robot_gateway");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  EXPECT_EQ(c.mode(), msg::ROBOT_DISARMED) << "armed without a goal\n" << log();
  // Away, the goal computed, armed.
  std::vector<double> away = work;
  away[0] += 0.08;
  away[2] += 0.06;
  c.send(msg::OP_MOVE_TO, "robot_gateway", away);
  ASSERT_TRUE(test::eventually([&] { return c.mode() == msg::ROBOT_MOVING; }, seconds(5)));
  ASSERT_TRUE(test::eventually([&] { return c.mode() == msg::ROBOT_DISARMED; }, seconds(60)));
  c.send(msg::OP_COMPUTE_GOAL, "goal_transfer");
  ASSERT_TRUE(
      test::eventually([&] { return c.stat("goal_transfer.goal_ready") == 1; }, seconds(20)))
      << c.message("goal_transfer") << "\n"
      << log();
  c.send(msg::OP_ARM, "robot_gateway");
  ASSERT_TRUE(test::eventually([&] { return c.mode() == msg::ROBOT_ARMED; }, seconds(5))) << log();
  // COMPUTE_GOAL is refused while armed: the goal is frozen under the servo.
  const double computed = c.stat("goal_transfer.goals_computed");
  c.send(msg::OP_COMPUTE_GOAL, "goal_transfer");
  // The workpiece knocked 15 mm aside while the arm moves.
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  c.send(msg::OP_SIM_DISPLACE, "stereo_sim", {0.015, 0, 0, 0, 0, 0}, "part");
  ASSERT_TRUE(test::eventually([&] { return c.mode() == msg::ROBOT_FAULT; }, seconds(10)))
      << "the arm went on towards a goal on a workpiece that is no longer there\n"
      << log();
  EXPECT_NE(c.stop_reason().find("interlock goal_transfer.goal_ready does not hold"),
            std::string::npos)
      << c.stop_reason();
  EXPECT_NE(c.stop_reason().find("the workpiece moved"), std::string::npos) << c.stop_reason();
  EXPECT_TRUE(test::eventually([&] { return c.stat("ibvs_servo.has_goal") == 0; }, seconds(3)));
  EXPECT_EQ(c.stat("goal_transfer.goals_computed"), computed) << "a goal recomputed while armed";
  EXPECT_NE(log().find("COMPUTE_GOAL refused: the robot is armed"), std::string::npos);
}

// The cell's five processes started one by one (so that stereo_sim can hide patches), and an
// operator client in this process.
class Cell {
 public:
  explicit Cell(const std::vector<std::string>& stereo_sim_overrides)
      : dir_(run_dir("policy")),
        domain_(std::to_string(test::domain_id())),
        port_(std::to_string(31000 + test::domain_id())),
        participant_(runtime::ParticipantOptions{"test_fixed_stereo_cell", test::domain_id(), "",
                                                 "vigor_participant"}),
        client_(participant_, "test_fixed_stereo_cell") {
    const std::string d = source_dir() + "/deploy";
    start({test::bin("robot_sim"), "--set", "link.port=" + port_});
    start({test::bin("robot_gateway"), "--domain", domain_, "--set", "controller.port=" + port_,
           "--set", "controller.state_timeout_ms=100", "--set", "screw.frame_id=base", "--set",
           "move.speed_fraction=0.05"});
    std::vector<std::string> sim = {test::bin("stereo_sim"),
                                    "--domain",
                                    domain_,
                                    "--config",
                                    d + "/config/fixed-stereo-cell.yaml",
                                    "--set",
                                    "model_file=" + d + "/models/hull_block.obj",
                                    "--set",
                                    "patches_file=" + d + "/models/effector_patches.yaml"};
    for (const auto& o : stereo_sim_overrides) {
      sim.push_back("--set");
      sim.push_back(o);
    }
    start(sim);
    const std::string calibration =
        "calibration_file=" + d + "/config/fixed-stereo-rig-calibration.yaml";
    const std::string patches = "patches_file=" + d + "/models/effector_patches.yaml";
    start(
        {test::bin("marker_tracker"), "--domain", domain_, "--set", calibration, "--set", patches});
    start({test::bin("ibvs_servo"), "--domain", domain_, "--set", calibration, "--set", patches,
           "--set", "goal.file=" + (dir_ / "goal.yaml").string()});
  }
  ~Cell() {
    for (auto it = processes_.rbegin(); it != processes_.rend(); ++it) (*it)->stop();
  }

  operator_tool::CellClient& client() { return client_; }
  runtime::Participant& participant() { return participant_; }
  std::string log() {
    std::lock_guard lock(mutex_);
    return log_;
  }

  // Teaches the current image position and moves the robot away by `offset_deg` per joint.
  void teach_and_move_away(const std::vector<double>& offset_deg) {
    auto& c = client_;
    ASSERT_TRUE(test::eventually(
        [&] {
          return c.mode() == msg::ROBOT_DISARMED && c.stat("marker_tracker.left.visible") == 4 &&
                 c.stat("marker_tracker.right.visible") == 4 &&
                 c.command_readers() >= 2;  // gateway, servo
        },
        std::chrono::seconds(30)))
        << log();
    std::this_thread::sleep_for(std::chrono::milliseconds(800));
    target_ = *c.joints();
    c.send(msg::OP_TEACH, "ibvs_servo");
    ASSERT_TRUE(test::eventually([&] { return c.stat("ibvs_servo.has_goal") == 1; })) << log();
    kinematics::JointVector q = target_;
    for (int i = 0; i < 6; ++i) q(i) += offset_deg[static_cast<std::size_t>(i)] * M_PI / 180;
    c.send(msg::OP_MOVE_TO, "robot_gateway", std::vector<double>(q.data(), q.data() + 6));
    ASSERT_TRUE(
        test::eventually([&] { return c.mode() == msg::ROBOT_MOVING; }, std::chrono::seconds(5)));
    ASSERT_TRUE(test::eventually([&] { return c.mode() == msg::ROBOT_DISARMED; },
                                 std::chrono::seconds(30)));
  }
  const kinematics::JointVector& target() const { return target_; }

 private:
  void start(std::vector<std::string> argv) {
    const std::string name = std::filesystem::path(argv[0]).filename();
    processes_.push_back(
        std::make_unique<ChildProcess>(ProcessSpec{std::move(argv),
                                                   {},
                                                   [this, name](const std::string& line) {
                                                     std::lock_guard lock(mutex_);
                                                     log_ += name + ": " + line + "\n";
                                                   },
                                                   {}}));
  }

  std::filesystem::path dir_;
  std::string domain_, port_;
  std::mutex mutex_;
  std::string log_;
  std::vector<std::unique_ptr<ChildProcess>> processes_;
  runtime::Participant participant_;
  operator_tool::CellClient client_;
  kinematics::JointVector target_ = kinematics::JointVector::Zero();
};

double cartesian_error_mm(const kinematics::JointVector& a, const kinematics::JointVector& b) {
  const auto arm = kinematics::rx90_model();
  return (arm.base_from_flange(a).translation() - arm.base_from_flange(b).translation()).norm() *
         1e3;
}

// Two of four patches hidden (fewer than the servo's three): zero screws, the armed robot stands
// still; once they are seen again the servo goes on and converges.
TEST(FixedStereoCell, PatchLossGivesZeroScrewsThenTheServoResumes) {
  Cell cell({"occlusion.patch_ids=[1, 2]", "occlusion.from_s=14", "occlusion.for_s=6"});
  ASSERT_NO_FATAL_FAILURE(cell.teach_and_move_away({3, -2, 3, 4, -3, 5}));
  auto& c = cell.client();
  ASSERT_TRUE(test::eventually([&] { return c.stat("stereo_sim.patches_hidden") == 2; },
                               std::chrono::seconds(30)))
      << "the occlusion did not start (the cell came up too slowly?)\n"
      << cell.log();
  c.send(msg::OP_ARM, "robot_gateway");
  ASSERT_TRUE(test::eventually([&] { return c.mode() == msg::ROBOT_ARMED; }));
  const auto q0 = *c.joints();
  const double screws0 = c.stat("robot_gateway.rx.robot/cmd_screw");
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  ASSERT_EQ(c.stat("stereo_sim.patches_hidden"), 2) << "the occlusion ended early";
  EXPECT_EQ(c.mode(), msg::ROBOT_ARMED) << c.stop_reason();
  // Screws kept coming (the deadline did not stop the arm): zero ones.
  EXPECT_GT(c.stat("robot_gateway.rx.robot/cmd_screw"), screws0 + 20);
  EXPECT_LT((*c.joints() - q0).cwiseAbs().maxCoeff(), 1e-5) << "the arm moved on two patches";
  EXPECT_NE(c.message("ibvs_servo").find("zero screw"), std::string::npos)
      << c.message("ibvs_servo");
  // Seen again: converges.
  ASSERT_TRUE(test::eventually([&] { return c.stat("ibvs_servo.converged") == 1; },
                               std::chrono::seconds(60)))
      << cell.log();
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  EXPECT_LT(cartesian_error_mm(*c.joints(), cell.target()), 1.0);
}

// One patch hidden for good: the servo carries on three (flagged degraded) and converges; and
// meanwhile every point the tracker reports is a patch, never one of the glints.
TEST(FixedStereoCell, ThreePatchesAreEnoughAndGlintsNeverBecomePatches) {
  Cell cell({"occlusion.patch_ids=[3]", "occlusion.from_s=14"});
  // The truth, for the glint check: the same world file as stereo_sim.
  sim_camera::RigViewConfig truth_config;
  runtime::Parameters p("truth");
  truth_config.declare(p);
  p.load_file(source_dir() + "/deploy/config/fixed-stereo-cell.yaml");
  p.set_override(("patches_file=" + source_dir() + "/deploy/models/effector_patches.yaml").c_str());
  p.set_override(("model_file=" + source_dir() + "/deploy/models/hull_block.obj").c_str());
  const auto truth = sim_camera::RigView::from_config(truth_config);
  std::mutex mutex;
  double worst_px = 0;
  int checked = 0;
  runtime::Subscriber<msg::ImagePoints> left(
      cell.participant(), "markers/left/points", runtime::QosKind::kState,
      [&](const msg::ImagePoints& m, const runtime::SampleMeta&) {
        const auto q = cell.client().joints();
        if (!q || cell.client().mode() != msg::ROBOT_DISARMED) return;  // judged while still
        const auto pixels = truth.patch_pixels(0, *q);
        std::lock_guard lock(mutex);
        for (const auto& pt : m.points()) {
          if (!pt.valid()) continue;
          const auto& t = pixels.at(pt.id() - 1);
          ASSERT_TRUE(t.has_value());
          worst_px = std::max(worst_px, (Eigen::Vector2d(pt.u(), pt.v()) - *t).norm());
          ++checked;
        }
      });
  ASSERT_NO_FATAL_FAILURE(cell.teach_and_move_away({3, -2, 3, 4, -3, 5}));
  auto& c = cell.client();
  ASSERT_TRUE(test::eventually([&] { return c.stat("stereo_sim.patches_hidden") == 1; },
                               std::chrono::seconds(30)));
  ASSERT_TRUE(test::eventually([&] { return c.stat("marker_tracker.left.visible") == 3; }));
  c.send(msg::OP_ARM, "robot_gateway");
  ASSERT_TRUE(test::eventually([&] { return c.stat("ibvs_servo.converged") == 1; },
                               std::chrono::seconds(60)))
      << cell.log();
  EXPECT_EQ(c.stat("ibvs_servo.degraded"), 1);
  EXPECT_EQ(c.stat("ibvs_servo.patches_used"), 3);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));
  EXPECT_LT(cartesian_error_mm(*c.joints(), cell.target()), 1.0);
  std::lock_guard lock(mutex);
  EXPECT_GT(checked, 100);
  EXPECT_LT(worst_px, 0.3) << "a reported patch is not where a patch is";
}

}  // namespace
