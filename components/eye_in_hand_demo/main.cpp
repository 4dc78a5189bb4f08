// eye_in_hand_demo: the paper's eye-in-hand experiment (§2.5.2) as an operator would run it on a
// live cell: teach the target by showing, move the robot away, arm, let the servo bring it home,
// then query the robot's position and report the error. Exit 0 on convergence within tolerance.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <iostream>
#include <mutex>
#include <optional>
#include <thread>

#include "vigor/geometry/se3.hpp"
#include "vigor/kinematics/rx90.hpp"
#include "vigor/operator_tool/cell_client.hpp"
#include "vigor/runtime/logging.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/stop_signal.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"

using namespace vigor;
using kinematics::JointVector;
using runtime::QosKind;

namespace {

using operator_tool::wait_until;

struct PoseDifference {
  double translation_mm, rotation_deg;
};
PoseDifference difference(const kinematics::ArmModel& arm, const JointVector& a,
                          const JointVector& b) {
  const Eigen::Isometry3d d = arm.base_from_flange(a).inverse() * arm.base_from_flange(b);
  return {d.translation().norm() * 1e3, geometry::so3_log(d.linear()).norm() * 180.0 / M_PI};
}

}  // namespace

int main(int argc, char** argv) {
  runtime::StopSignal::install();
  CLI::App app{"The eye-in-hand experiment on a running cell: teach, move away, arm, servo home, "
               "report the final error of the robot's position. Exit 0 on convergence.",
               "eye_in_hand_demo"};
  std::vector<double> offset_deg = {5, 4, -5, 6, 7, 9};
  double settle_s = 3;
  double hold_s = 0;
  double timeout_s = 90, tolerance_mm = 0.5, tolerance_deg = 0.1, min_offset_mm = 50,
         min_offset_deg = 10;
  int domain = -1;
  std::string log_level = "info", name;
  app.add_option("--offset-deg", offset_deg, "Joint offsets of the start from the target, deg")
      ->expected(6)->capture_default_str();
  app.add_option("--settle", settle_s, "Seconds of tracking before teaching")->capture_default_str();
  app.add_option("--timeout", timeout_s, "Seconds allowed for the servo to converge")->capture_default_str();
  app.add_option("--hold", hold_s,
                 "After converging, stay armed (the servo holding the pose) this many seconds; a "
                 "stop during the hold fails the run (a soak beside other work)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 86400.0));
  app.add_option("--tolerance-mm", tolerance_mm, "Final flange position error allowed")->capture_default_str();
  app.add_option("--tolerance-deg", tolerance_deg, "Final flange rotation error allowed")->capture_default_str();
  app.add_option("--min-offset-mm", min_offset_mm, "The start must be at least this far")->capture_default_str();
  app.add_option("--min-offset-deg", min_offset_deg, "... and turned at least this much")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id");
  app.add_option("--log-level", log_level, "Log level")->capture_default_str();
  app.add_option("--name", name, "Instance name (ignored; for vigor launch)");
  CLI11_PARSE(app, argc, argv);
  runtime::setup_logging("demo", log_level);

  try {
    runtime::Participant participant(
        runtime::ParticipantOptions{"eye_in_hand_demo", domain, "", "vigor_participant"});
    operator_tool::CellClient cell(participant, "eye_in_hand_demo");
    const auto arm = kinematics::rx90_model();

    spdlog::info("step 1/4: wait for the cell: robot connected and disarmed, tracker TRACKING");
    if (!wait_until("robot connected and disarmed", 30, [&] {
          return cell.mode() == msg::ROBOT_DISARMED && cell.joints() && cell.command_readers() >= 3;
        }))
      return 1;
    if (!wait_until("edge_tracker TRACKING", 30, [&] { return cell.stat("edge_tracker.tracking") == 1; }))
      return 1;
    // The tracker starts off the truth and refines over its first frames: teaching before it has
    // settled would store a biased target (seen as ~1 mm at the end). An operator waits too.
    spdlog::info("the tracker is TRACKING; letting it settle for {} s", settle_s);
    if (runtime::StopSignal::wait_for(std::chrono::duration_cast<std::chrono::nanoseconds>(
            std::chrono::duration<double>(settle_s))))
      return 1;
    if (cell.stat("edge_tracker.tracking") != 1) {
      spdlog::error("the tracker lost the part while settling");
      return 1;
    }
    const JointVector q_target = *cell.joints();

    spdlog::info("step 2/4: teach by showing: the current pose becomes the servo's target");
    cell.send(msg::OP_TEACH, "pose_servo");
    if (!wait_until("pose_servo has the target", 10, [&] { return cell.stat("pose_servo.has_target") == 1; }))
      return 1;

    JointVector q_start = q_target;
    for (int i = 0; i < 6; ++i) q_start(i) += offset_deg[i] * M_PI / 180.0;
    const auto away = difference(arm, q_target, q_start);
    spdlog::info("step 3/4: move the robot away, {:.1f} mm and {:.1f} deg from the target",
                 away.translation_mm, away.rotation_deg);
    if (away.translation_mm < min_offset_mm || away.rotation_deg < min_offset_deg) {
      spdlog::error("the start is too close to the target (need {} mm and {} deg)", min_offset_mm,
                    min_offset_deg);
      return 2;
    }
    cell.send(msg::OP_MOVE_TO, "robot_gateway",
              std::vector<double>(q_start.data(), q_start.data() + 6));
    if (!wait_until("move-to started", 5, [&] { return cell.mode() == msg::ROBOT_MOVING; })) return 1;
    if (!wait_until("move-to finished", 60, [&] { return cell.mode() == msg::ROBOT_DISARMED; })) return 1;
    if (!wait_until("edge_tracker TRACKING at the start", 10,
                    [&] { return cell.stat("edge_tracker.tracking") == 1; }))
      return 1;

    spdlog::info("step 4/4: arm: the servo brings the camera back to the target");
    const auto t0 = std::chrono::steady_clock::now();
    const double lost_before = cell.stat("edge_tracker.lost_frames");
    cell.send(msg::OP_ARM, "robot_gateway");
    if (!wait_until("armed", 5, [&] { return cell.mode() == msg::ROBOT_ARMED; })) return 1;
    int converged_reads = 0;
    bool faulted = false;
    bool converged = wait_until("pose_servo converged", timeout_s, [&] {
      if (cell.mode() == msg::ROBOT_FAULT) {
        spdlog::error("the robot stopped: {}", cell.stop_reason());
        faulted = true;
        return true;
      }
      converged_reads = cell.stat("pose_servo.converged") == 1 ? converged_reads + 1 : 0;
      return converged_reads >= 25;  // 0.5 s of consecutive converged reports
    });
    converged = converged && !faulted;
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // Images the tracker could not follow while the servo moved the camera (its health stat).
    const double lost_frames = cell.stat("edge_tracker.lost_frames") - lost_before;
    bool held = true;
    if (converged && hold_s > 0) {
      spdlog::info("holding the pose armed for {} s", hold_s);
      const auto hold_until = std::chrono::steady_clock::now() +
                              std::chrono::duration_cast<std::chrono::nanoseconds>(
                                  std::chrono::duration<double>(hold_s));
      auto next_report = std::chrono::steady_clock::now() + std::chrono::seconds(60);
      while (std::chrono::steady_clock::now() < hold_until) {
        if (cell.mode() != msg::ROBOT_ARMED) {
          spdlog::error("the robot left ARMED during the hold: {}", cell.stop_reason());
          held = false;
          break;
        }
        if (std::chrono::steady_clock::now() >= next_report) {
          spdlog::info("holding: gateway answers p99 {:.3f} ms, max {:.3f} ms; {} States "
                       "skipped; link loop gap max {:.3f} ms",
                       cell.stat("robot_gateway.answer_p99_ms"),
                       cell.stat("robot_gateway.answer_max_ms"),
                       cell.stat("robot_gateway.states_skipped"),
                       cell.stat("robot_gateway.link_loop_gap_max_ms"));
          next_report += std::chrono::seconds(60);
        }
        if (runtime::StopSignal::wait_for(std::chrono::milliseconds(20))) {
          held = false;
          break;
        }
      }
    }
    cell.send(msg::OP_DISARM, "robot_gateway");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const auto final_error = difference(arm, q_target, *cell.joints());
    std::cout << "{\"experiment\":\"eye_in_hand_demo\",\"converged\":" << (converged ? "true" : "false")
              << ",\"seconds\":" << seconds << ",\"lost_frames\":" << lost_frames
              << ",\"start_offset_mm\":" << away.translation_mm
              << ",\"start_offset_deg\":" << away.rotation_deg
              << ",\"final_error_mm\":" << final_error.translation_mm
              << ",\"final_error_deg\":" << final_error.rotation_deg;
    if (hold_s > 0) {
      // The gateway's heartbeat after the stop carries the stall that caused it.
      if (!held) std::this_thread::sleep_for(std::chrono::milliseconds(1200));
      std::cout << ",\"hold_s\":" << hold_s << ",\"held\":" << (held ? "true" : "false")
                << ",\"answer_p99_ms\":" << cell.stat("robot_gateway.answer_p99_ms")
                << ",\"answer_max_ms\":" << cell.stat("robot_gateway.answer_max_ms")
                << ",\"states_skipped\":" << cell.stat("robot_gateway.states_skipped")
                << ",\"link_loop_gap_max_ms\":" << cell.stat("robot_gateway.link_loop_gap_max_ms");
    }
    std::cout << "}" << std::endl;
    const bool ok = converged && held && final_error.translation_mm <= tolerance_mm &&
                    final_error.rotation_deg <= tolerance_deg;
    spdlog::info("{}: after {:.1f} s the flange is {:.3f} mm and {:.4f} deg from the taught pose "
                 "(tolerance {} mm, {} deg)",
                 ok ? "CONVERGED" : "FAILED", seconds, final_error.translation_mm,
                 final_error.rotation_deg, tolerance_mm, tolerance_deg);
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}
