// fixed_stereo_demo: the paper's fixed-stereo repeatability experiment (§4.1) as an operator
// would run it on a live cell: register the current image position of the control patches
// (TEACH), move the robot away, arm, let the image-based servo bring the patches back onto the
// registered image points, then report the final image error (the servo's), the joint error per
// joint and the flange's Cartesian error (from the robot's own joints). Exit 0 within tolerance.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <iostream>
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
  CLI::App app{"The fixed-stereo experiment on a running cell: register the patches' image "
               "position, move away, arm, servo home in the images, report the final image, joint "
               "and Cartesian errors. Exit 0 on convergence within tolerance.",
               "fixed_stereo_demo"};
  std::vector<double> offset_deg = {6, -4, 5, 8, -6, 10};
  double settle_s = 1, timeout_s = 90, tolerance_px = 0.1, tolerance_mm = 1.0,
         tolerance_deg = 0.1, min_offset_mm = 40;
  int domain = -1;
  std::string log_level = "info", name;
  app.add_option("--offset-deg", offset_deg, "Joint offsets of the start from the taught pose, deg")
      ->expected(6)->capture_default_str();
  app.add_option("--settle", settle_s, "Seconds of tracking before teaching")->capture_default_str();
  app.add_option("--timeout", timeout_s, "Seconds allowed for the servo to converge")
      ->capture_default_str();
  app.add_option("--tolerance-px", tolerance_px, "Final rms image error allowed")->capture_default_str();
  app.add_option("--tolerance-mm", tolerance_mm, "Final flange position error allowed")
      ->capture_default_str();
  app.add_option("--tolerance-deg", tolerance_deg, "Final error allowed on each joint")
      ->capture_default_str();
  app.add_option("--min-offset-mm", min_offset_mm, "The start must be at least this far")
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

    spdlog::info("step 1/4: wait for the cell: robot connected and disarmed, patches seen in both "
                 "cameras");
    if (!wait_until("robot connected and disarmed", 30, [&] {
          return cell.mode() == msg::ROBOT_DISARMED && cell.joints() && cell.command_readers() >= 3;
        }))
      return 1;
    if (!wait_until("marker_tracker sees the 4 patches in both cameras", 30, all_seen)) return 1;
    if (runtime::StopSignal::wait_for(std::chrono::milliseconds(static_cast<int>(settle_s * 1e3))))
      return 1;
    const JointVector q_target = *cell.joints();

    spdlog::info("step 2/4: register the patches' image position (TEACH)");
    cell.send(msg::OP_TEACH, "ibvs_servo");
    if (!wait_until("ibvs_servo has the goal", 10, [&] { return cell.stat("ibvs_servo.has_goal") == 1; }))
      return 1;

    JointVector q_start = q_target;
    for (int i = 0; i < 6; ++i) q_start(i) += offset_deg[static_cast<std::size_t>(i)] * M_PI / 180.0;
    const double away_mm =
        (arm.base_from_flange(q_start).translation() - arm.base_from_flange(q_target).translation())
            .norm() * 1e3;
    spdlog::info("step 3/4: move the robot away, {:.1f} mm from the registered pose", away_mm);
    if (away_mm < min_offset_mm) {
      spdlog::error("the start is too close (need {} mm)", min_offset_mm);
      return 2;
    }
    cell.send(msg::OP_MOVE_TO, "robot_gateway", std::vector<double>(q_start.data(), q_start.data() + 6));
    if (!wait_until("move-to started", 5, [&] { return cell.mode() == msg::ROBOT_MOVING; })) return 1;
    if (!wait_until("move-to finished", 60, [&] { return cell.mode() == msg::ROBOT_DISARMED; })) return 1;
    if (!wait_until("the patches seen at the start", 10, all_seen)) return 1;
    // The servo's error reaches us in its heartbeat, once a second: the next one after the move.
    if (runtime::StopSignal::wait_for(std::chrono::milliseconds(1200))) return 1;
    const double start_px = cell.stat("ibvs_servo.error_rms_px");

    spdlog::info("step 4/4: arm: the servo brings the patches back onto the registered image points");
    const auto t0 = std::chrono::steady_clock::now();
    cell.send(msg::OP_ARM, "robot_gateway");
    if (!wait_until("armed", 5, [&] { return cell.mode() == msg::ROBOT_ARMED; })) return 1;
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
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double final_px = cell.stat("ibvs_servo.error_rms_px");
    cell.send(msg::OP_DISARM, "robot_gateway");
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const JointVector q_final = *cell.joints();
    const double joint_max_deg = (q_final - q_target).cwiseAbs().maxCoeff() * 180 / M_PI;
    const double joint_rms_deg = (q_final - q_target).norm() / std::sqrt(6.0) * 180 / M_PI;
    const double cartesian_mm =
        (arm.base_from_flange(q_final).translation() - arm.base_from_flange(q_target).translation())
            .norm() * 1e3;
    std::cout << "{\"experiment\":\"fixed_stereo_demo\",\"converged\":"
              << (converged ? "true" : "false") << ",\"seconds\":" << seconds
              << ",\"start_offset_mm\":" << away_mm << ",\"start_error_px\":" << start_px
              << ",\"final_error_px\":" << final_px << ",\"joint_error_max_deg\":" << joint_max_deg
              << ",\"joint_error_rms_deg\":" << joint_rms_deg
              << ",\"cartesian_error_mm\":" << cartesian_mm << "}" << std::endl;
    const bool ok = converged && final_px <= tolerance_px && cartesian_mm <= tolerance_mm &&
                    joint_max_deg <= tolerance_deg;
    spdlog::info("{}: after {:.1f} s the image error is {:.4f} px rms, the joints {:.4f} deg "
                 "(largest) from the registered pose, the flange {:.3f} mm (tolerance {} px, {} "
                 "deg, {} mm)",
                 ok ? "CONVERGED" : "FAILED", seconds, final_px, joint_max_deg, cartesian_mm,
                 tolerance_px, tolerance_deg, tolerance_mm);
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}
