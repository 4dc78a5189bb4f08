// fixed_stereo_demo: the paper's fixed-stereo experiments as an operator would run them on a live
// cell.
//   --goal transfer (§3.3-3.4, §4.2): goal_transfer takes the reference pair at the taught pose
//     (TEACH), the robot moves away, the workpiece is set down elsewhere by a random rigid motion
//     and the rig is re-pointed (the simulator's world changes: OP_SIM_DISPLACE), goal_transfer
//     computes the goal through H (COMPUTE_GOAL), the gateway arms (its interlock requires the
//     goal), the servo converges; the truth judges: the taught flange pose carried by the same
//     rigid motion.
//   --goal registered (§4.1): register the patches' current image position (ibvs_servo TEACH),
//     move away, arm, servo back.
// Reports the final image error (the servo's), the joint errors and the flange's Cartesian error
// (from the robot's own joints). Exit 0 within tolerance.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <iostream>
#include <random>
#include <thread>

#include "vigor/geometry/se3.hpp"
#include "vigor/kinematics/rx90.hpp"
#include "vigor/operator_tool/cell_client.hpp"
#include "vigor/runtime/logging.hpp"
#include "vigor/runtime/stop_signal.hpp"

using namespace vigor;
using kinematics::JointVector;
using operator_tool::wait_until;

int main(int argc, char** argv) {
  runtime::StopSignal::install();
  CLI::App app{
      "The fixed-stereo experiment on a running cell: register the patches' image "
      "position, move away, arm, servo home in the images, report the final image, joint "
      "and Cartesian errors. Exit 0 on convergence within tolerance.",
      "fixed_stereo_demo"};
  std::vector<double> offset_deg = {6, -4, 5, 8, -6, 10};
  // The torch low over the seam between the block's stiffeners, its patches seen inside the
  // spread of the workpiece's targets.
  std::vector<double> work_joints = {0, -0.879804, -1.77224, 0, -0.489567, 0};
  double settle_s = 1, timeout_s = 90, tolerance_px = 0.1, tolerance_mm = 1.0, tolerance_deg = 0.1,
         min_offset_mm = 40;
  int domain = -1;
  std::string log_level = "info", name, goal_mode = "transfer";
  double part_shift_mm = 30, part_turn_deg = 6, repoint_deg = 3;
  unsigned seed = 1;
  std::vector<std::string> world = {"stereo_sim"};
  app.add_option("--offset-deg", offset_deg, "Joint offsets of the start from the taught pose, deg")
      ->expected(6)
      ->capture_default_str();
  app.add_option("--work-joints", work_joints,
                 "The working pose taught (rad); the robot is moved there first")
      ->expected(6)
      ->capture_default_str();
  app.add_option("--settle", settle_s, "Seconds of tracking before teaching")
      ->capture_default_str();
  app.add_option("--timeout", timeout_s, "Seconds allowed for the servo to converge")
      ->capture_default_str();
  app.add_option("--tolerance-px", tolerance_px, "Final rms image error allowed")
      ->capture_default_str();
  app.add_option("--tolerance-mm", tolerance_mm, "Final flange position error allowed")
      ->capture_default_str();
  app.add_option("--tolerance-deg", tolerance_deg, "Final error allowed on each joint")
      ->capture_default_str();
  app.add_option("--min-offset-mm", min_offset_mm, "The start must be at least this far")
      ->capture_default_str();
  app.add_option("--goal", goal_mode,
                 "transfer: the goal through the projective homography after the workpiece moved "
                 "(goal_transfer); registered: the patches' registered image position (ibvs_servo)")
      ->check(CLI::IsMember({"transfer", "registered"}))
      ->capture_default_str();
  app.add_option("--part-shift-mm", part_shift_mm,
                 "transfer: the workpiece is moved by up to this in x and y, mm")
      ->check(CLI::Range(0.0, 200.0))
      ->capture_default_str();
  app.add_option("--part-turn-deg", part_turn_deg,
                 "transfer: ... and turned about the vertical by up to this, deg")
      ->check(CLI::Range(0.0, 45.0))
      ->capture_default_str();
  app.add_option("--repoint-deg", repoint_deg,
                 "transfer: the rig is turned about the vertical through its fixation point by "
                 "this after the reference (its calibration is not updated), deg")
      ->check(CLI::Range(-30.0, 30.0))
      ->capture_default_str();
  app.add_option("--seed", seed, "transfer: the workpiece's random motion")->capture_default_str();
  app.add_option("--world", world,
                 "transfer: the simulators that hold the rig's world and move it (OP_SIM_DISPLACE)")
      ->delimiter(',')
      ->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id");
  app.add_option("--log-level", log_level, "Log level")->capture_default_str();
  app.add_option("--name", name, "Instance name (ignored; for vigor launch)");
  CLI11_PARSE(app, argc, argv);
  runtime::setup_logging("demo", log_level);

  try {
    runtime::Participant participant(
        runtime::ParticipantOptions{"fixed_stereo_demo", domain, "", "vigor_participant"});
    operator_tool::CellClient cell(participant, "fixed_stereo_demo");
    const auto arm = kinematics::rx90_model();
    auto all_seen = [&] {
      return cell.stat("marker_tracker.left.visible") == 4 &&
             cell.stat("marker_tracker.right.visible") == 4;
    };

    const bool transfer = goal_mode == "transfer";
    const int steps = transfer ? 7 : 5;
    int step = 0;
    auto announce = [&](const std::string& what) {
      spdlog::info("step {}/{}: {}", ++step, steps, what);
    };

    announce("wait for the cell: robot connected and disarmed, patches seen in both cameras");
    if (!wait_until("robot connected and disarmed", 30, [&] {
          return cell.mode() == msg::ROBOT_DISARMED && cell.joints() && cell.command_readers() >= 3;
        }))
      return 1;
    if (!wait_until("marker_tracker sees the 4 patches in both cameras", 30, all_seen)) return 1;
    if (transfer && !wait_until("goal_transfer is up", 30,
                                [&] { return cell.stat("goal_transfer.references_taken") >= 0; }))
      return 1;
    JointVector q_work;
    for (int i = 0; i < 6; ++i) q_work(i) = work_joints[static_cast<std::size_t>(i)];
    announce("move to the working pose");
    if ((*cell.joints() - q_work).cwiseAbs().maxCoeff() > 1e-3) {
      cell.send(msg::OP_MOVE_TO, "robot_gateway", work_joints);
      if (!wait_until("move-to started", 5, [&] { return cell.mode() == msg::ROBOT_MOVING; }))
        return 1;
      if (!wait_until("move-to finished", 60, [&] { return cell.mode() == msg::ROBOT_DISARMED; }))
        return 1;
      if (!wait_until("the patches seen at the working pose", 10, all_seen)) return 1;
    }
    if (runtime::StopSignal::wait_for(std::chrono::milliseconds(static_cast<int>(settle_s * 1e3))))
      return 1;
    const JointVector q_target = *cell.joints();

    if (transfer) {
      announce("the reference pair at the taught pose: workpiece targets and effector (TEACH)");
      const double before = cell.stat("goal_transfer.references_taken");
      cell.send(msg::OP_TEACH, "goal_transfer");
      if (!wait_until("goal_transfer took the reference", 20,
                      [&] { return cell.stat("goal_transfer.references_taken") > before; })) {
        spdlog::error("goal_transfer: {}", cell.message("goal_transfer"));
        return 1;
      }
    } else {
      announce("register the patches' image position (TEACH)");
      cell.send(msg::OP_TEACH, "ibvs_servo");
      if (!wait_until("ibvs_servo has the goal", 10,
                      [&] { return cell.stat("ibvs_servo.has_goal") == 1; }))
        return 1;
    }

    JointVector q_start = q_target;
    for (int i = 0; i < 6; ++i)
      q_start(i) += offset_deg[static_cast<std::size_t>(i)] * M_PI / 180.0;
    const double away_mm =
        (arm.base_from_flange(q_start).translation() - arm.base_from_flange(q_target).translation())
            .norm() *
        1e3;
    announce(fmt::format("move the robot away, {:.1f} mm from the taught pose", away_mm));
    if (away_mm < min_offset_mm) {
      spdlog::error("the start is too close (need {} mm)", min_offset_mm);
      return 2;
    }
    cell.send(msg::OP_MOVE_TO, "robot_gateway",
              std::vector<double>(q_start.data(), q_start.data() + 6));
    if (!wait_until("move-to started", 5, [&] { return cell.mode() == msg::ROBOT_MOVING; }))
      return 1;
    if (!wait_until("move-to finished", 60, [&] { return cell.mode() == msg::ROBOT_DISARMED; }))
      return 1;
    if (!wait_until("the patches seen at the start", 10, all_seen)) return 1;

    // Where the flange must end: the taught pose carried by the workpiece's motion.
    Eigen::Isometry3d goal_flange = arm.base_from_flange(q_target);
    double goal_sigma_px = 0;
    if (transfer) {
      std::mt19937 rng(seed);
      std::uniform_real_distribution<double> u(-1, 1);
      // About a point under the taught flange, on the table: a part set down a little elsewhere.
      Eigen::Vector3d pivot = goal_flange.translation();
      pivot.z() = 0;
      Eigen::Isometry3d part = Eigen::Isometry3d::Identity();
      part.translate(pivot + Eigen::Vector3d(u(rng), u(rng), 0) * part_shift_mm * 1e-3);
      part.rotate(Eigen::AngleAxisd(u(rng) * part_turn_deg * M_PI / 180, Eigen::Vector3d::UnitZ()));
      part.translate(-pivot);
      // The rig swung on its stand: turned about the vertical through the point it watches.
      const Eigen::Vector3d look_at(0.5, 0, 0.2);
      Eigen::Isometry3d rig = Eigen::Isometry3d::Identity();
      rig.translate(look_at);
      rig.rotate(Eigen::AngleAxisd(repoint_deg * M_PI / 180, Eigen::Vector3d::UnitZ()));
      rig.translate(-look_at);
      goal_flange = part * goal_flange;
      announce(fmt::format(
          "the workpiece moved by {:.1f} mm and {:.2f} deg, the rig turned by "
          "{:.1f} deg",
          (goal_flange.translation() - arm.base_from_flange(q_target).translation()).norm() * 1e3,
          Eigen::AngleAxisd(part.linear()).angle() * 180 / M_PI, repoint_deg));
      auto displace = [&](const Eigen::Isometry3d& D, const std::string& what) {
        const Eigen::Vector3d rv =
            Eigen::AngleAxisd(D.linear()).angle() * Eigen::AngleAxisd(D.linear()).axis();
        // Every simulator of the rig's world (stereo_sim, or each gige_sim) moves it.
        std::vector<double> before;
        for (const auto& w : world) before.push_back(cell.stat(w + ".displacements"));
        cell.send(
            msg::OP_SIM_DISPLACE, world.size() == 1 ? world.front() : std::string(),
            {D.translation().x(), D.translation().y(), D.translation().z(), rv.x(), rv.y(), rv.z()},
            what);
        return wait_until("the simulators moved the " + what, 10, [&] {
          for (std::size_t i = 0; i < world.size(); ++i) {
            if (!(cell.stat(world[i] + ".displacements") > before[i])) return false;
          }
          return true;
        });
      };
      if (!displace(part, "part") || (repoint_deg != 0 && !displace(rig, "rig"))) return 1;
      if (runtime::StopSignal::wait_for(std::chrono::milliseconds(500))) return 1;

      announce("the goal through H from the current pair (COMPUTE_GOAL)");
      const double goals = cell.stat("goal_transfer.goals_computed");
      const double refusals = cell.stat("goal_transfer.goals_refused");
      cell.send(msg::OP_COMPUTE_GOAL, "goal_transfer");
      if (!wait_until("goal_transfer computed the goal", 20, [&] {
            return cell.stat("goal_transfer.goals_computed") > goals ||
                   cell.stat("goal_transfer.goals_refused") > refusals;
          }))
        return 1;
      if (cell.stat("goal_transfer.goal_ready") != 1) {
        spdlog::error("no goal: {}", cell.message("goal_transfer"));
        return 1;
      }
      goal_sigma_px = cell.stat("goal_transfer.goal_sigma_px");
      if (!wait_until("ibvs_servo has the goal", 10,
                      [&] { return cell.stat("ibvs_servo.has_goal") == 1; }))
        return 1;
    }
    // The servo's error reaches us in its heartbeat, once a second: the next one after the move.
    if (runtime::StopSignal::wait_for(std::chrono::milliseconds(1200))) return 1;
    const double start_px = cell.stat("ibvs_servo.error_rms_px");

    announce("arm: the servo brings the patches onto the goal image points");
    const auto t0 = std::chrono::steady_clock::now();
    cell.send(msg::OP_ARM, "robot_gateway");
    if (!wait_until("armed", 5, [&] { return cell.mode() == msg::ROBOT_ARMED; })) {
      spdlog::error("robot_gateway: {}", cell.message("robot_gateway"));
      return 1;
    }
    int converged_reads = 0;
    bool faulted = false;
    bool converged = wait_until("ibvs_servo converged", timeout_s, [&] {
      if (cell.mode() == msg::ROBOT_FAULT) {
        spdlog::error("the robot stopped: {}", cell.stop_reason());
        faulted = true;
        return true;
      }
      converged_reads = cell.stat("ibvs_servo.converged") == 1 ? converged_reads + 1 : 0;
      return converged_reads >= 25;  // 0.5 s of consecutive converged reports
    });
    converged = converged && !faulted;
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double final_px = cell.stat("ibvs_servo.error_rms_px");
    cell.send(msg::OP_DISARM, "robot_gateway");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const JointVector q_final = *cell.joints();
    // The joints of the true goal, on the branch the robot is on.
    const JointVector q_goal = arm.inverse_kinematics(goal_flange, q_final).value_or(q_target);
    const double joint_max_deg = (q_final - q_goal).cwiseAbs().maxCoeff() * 180 / M_PI;
    const double joint_rms_deg = (q_final - q_goal).norm() / std::sqrt(6.0) * 180 / M_PI;
    const double cartesian_mm =
        (arm.base_from_flange(q_final).translation() - goal_flange.translation()).norm() * 1e3;
    std::cout << "{\"experiment\":\"fixed_stereo_demo\",\"goal\":\"" << goal_mode
              << "\",\"converged\":" << (converged ? "true" : "false") << ",\"seconds\":" << seconds
              << ",\"start_offset_mm\":" << away_mm << ",\"start_error_px\":" << start_px
              << ",\"final_error_px\":" << final_px << ",\"goal_sigma_px\":" << goal_sigma_px
              << ",\"joint_error_max_deg\":" << joint_max_deg
              << ",\"joint_error_rms_deg\":" << joint_rms_deg
              << ",\"cartesian_error_mm\":" << cartesian_mm << "}" << std::endl;
    const bool ok = converged && final_px <= tolerance_px && cartesian_mm <= tolerance_mm &&
                    joint_max_deg <= tolerance_deg;
    spdlog::info(
        "{}: after {:.1f} s the image error is {:.4f} px rms, the joints {:.4f} deg "
        "(largest) from the {} pose, the flange {:.3f} mm (tolerance {} px, {} deg, {} mm)",
        ok ? "CONVERGED" : "FAILED", seconds, final_px, joint_max_deg,
        transfer ? "true goal" : "registered", cartesian_mm, tolerance_px, tolerance_deg,
        tolerance_mm);
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}
