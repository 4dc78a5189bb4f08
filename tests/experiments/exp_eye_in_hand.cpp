// The eye-in-hand experiments of issue 4 (paper §2.5.2) on the in-process cell (cell_loop.hpp,
// parameters from deploy/cell-eye-in-hand.yaml), in simulated time:
//   eye_in_hand_repeatability: teach at the ready pose, then home from --runs random starts
//     (>= 5 cm and >= 10 deg away at the flange, the part in view) with realistic errors
//     injected; spread and bias of the final robot poses
//   eye_in_hand_turntable: the part turned --runs x 1 deg on the turntable, the robot homing
//     after each step; a circle fitted to the final positions
// Final poses are the simulator's TRUE joints through forward kinematics (the robot's own
// position, as the paper queried the robot), read 0.3 s after DISARM.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>

#include "cell_config.hpp"
#include "cell_loop.hpp"
#include "cell_protocol.hpp"
#include "experiment_registry.hpp"
#include "pose_statistics.hpp"
#include "scenes.hpp"
#include "vigor/geometry/se3.hpp"

using namespace vigor;
using experiments::CellLoop;
using experiments::CellLoopConfig;
using experiments::ExperimentOptions;
using kinematics::JointVector;
using nlohmann::json;

namespace {

constexpr double kDeg = std::numbers::pi / 180;

// Realistic errors (issue 4): what each component is given differs from the truth. Each is an
// experiment parameter (`--set hand_eye_mm=0` ...), so that each error's share can be measured.
struct InjectedErrors {
  double hand_eye_mm, hand_eye_deg;  // camera -> end-effector given to the gateway
  double intrinsics_fraction;        // fx, fy, cx, cy given to the tracker, all this much high
  double camera_latency_ms;          // exposure to publication
  double encoder_noise_rad;          // std per joint and cycle
  double image_noise_sigma;          // grey levels
  explicit InjectedErrors(const ExperimentOptions& o)
      : hand_eye_mm(o.parameter("hand_eye_mm")),
        hand_eye_deg(o.parameter("hand_eye_deg")),
        intrinsics_fraction(o.parameter("intrinsics_fraction")),
        camera_latency_ms(o.parameter("camera_latency_ms")),
        encoder_noise_rad(o.parameter("encoder_noise_rad")),
        image_noise_sigma(o.parameter("image_noise_sigma")) {}
};

experiments::Parameters cell_parameters() {
  return {
      {"hand_eye_mm", {5, "error of the camera -> end-effector translation given the gateway"}},
      {"hand_eye_deg", {2, "error of the camera -> end-effector rotation"}},
      {"intrinsics_fraction", {0.01, "fx, fy, cx, cy given the tracker this fraction high"}},
      {"camera_latency_ms", {40, "exposure to publication (the cell file: 20)"}},
      {"encoder_noise_rad", {1e-5, "joint encoder noise, std per cycle (the cell's: 1e-6)"}},
      {"image_noise_sigma", {2, "image noise, grey levels (the cell's default)"}},
      {"supersampling", {3, "the simulated camera's canvas pixels per image pixel, each way"}},
      {"settle_s", {3, "tracker settling at the ready pose before teaching (the demo: 3)"}},
      {"extra_servo_s", {3, "servoing on after the demo's convergence criterion"}},
  };
}

// extra_servo_s: servoing goes on after the demo's convergence criterion (0.5 s inside 0.1 mm /
// 0.05 deg of the camera pose) before disarming, so that the final pose is the loop's rest, not a
// point of its decay through the convergence band (time constant 1 s at the gain near the goal).

CellLoopConfig cell_with_errors(const InjectedErrors& e, unsigned seed, int supersampling) {
  CellLoopConfig c =
      experiments::load_cell_config(experiments::source_path("deploy/cell-eye-in-hand.yaml"));
  // The gateway's hand-eye calibration: 5 mm along a generic direction, 2 deg about another.
  const Eigen::Isometry3d truth = c.cell.model().camera_from_flange;
  const Eigen::Vector3d t =
      truth.translation() + e.hand_eye_mm * 1e-3 * Eigen::Vector3d(1, -1, 1).normalized();
  const Eigen::Matrix3d R =
      truth.linear() *
      Eigen::AngleAxisd(e.hand_eye_deg * kDeg, Eigen::Vector3d(1, 2, -1).normalized()).matrix();
  const Eigen::Vector3d r = geometry::so3_log(R);
  c.gateway.camera_from_flange_translation = {t.x(), t.y(), t.z()};
  c.gateway.camera_from_flange_rotation = {r.x(), r.y(), r.z()};
  auto& k = c.tracker_intrinsics;
  const double s = 1 + e.intrinsics_fraction;
  k.fx *= s;
  k.fy *= s;
  k.cx *= s;
  k.cy *= s;
  c.camera_latency_ms = e.camera_latency_ms;
  c.sim.encoder_noise = e.encoder_noise_rad;
  c.sim.noise_seed = static_cast<int>(seed);
  c.view.noise_sigma = e.image_noise_sigma;
  c.view.seed = static_cast<int>(seed);
  c.view.supersampling = supersampling;
  return c;
}

double wall_seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

json pose_json(const Eigen::Isometry3d& p) {
  const Eigen::Vector3d t = p.translation(), r = geometry::so3_log(p.linear());
  return json::array({t.x(), t.y(), t.z(), r.x(), r.y(), r.z()});
}

// How much the tracker's own error (estimate against the truth) changed between teaching and
// now: the servo brings the estimate onto the target, so this change is the final pose error
// the tracker causes (a constant bias of the tracker cancels by teaching by showing).
experiments::PoseOffset tracker_bias_change(const CellLoop& cell,
                                            const Eigen::Isometry3d& taught_truth) {
  const Eigen::Isometry3d truth =
      cell.view().camera_from_object(cell.true_joints(), cell.turntable_angle());
  const Eigen::Isometry3d at_teach = *cell.target() * taught_truth.inverse();
  const Eigen::Isometry3d now = *cell.tracked_pose() * truth.inverse();
  return experiments::pose_offset(now, at_teach);
}

// The part is well in view: at least 80 % of the image box of its vertices inside the image,
// 0.2-0.6 m in front of the camera. (The demo's start keeps 53 %; random starts with 67 % lost
// the part during the move-to: the stiffeners' ends out of view leave a pose unobservable.)
bool part_in_view(const CellLoop& cell, const JointVector& q) {
  const auto& view = cell.view();
  const Eigen::Isometry3d camera_from_object = view.camera_from_object(q, cell.turntable_angle());
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector3d& v : view.model().vertices) {
    const Eigen::Vector3d p = camera_from_object * v;
    Eigen::Vector2d pixel;
    if (p.z() < 0.2 || p.z() > 0.6 || !view.camera().project(p, pixel)) return false;
    box.extend(pixel);
  }
  const auto& k = view.camera().intrinsics();
  const Eigen::AlignedBox2d image(Eigen::Vector2d(0, 0),
                                  Eigen::Vector2d(k.width - 1, k.height - 1));
  return box.intersection(image).volume() >= 0.8 * box.volume();
}

// A random start of the demo's size: every joint off by 3-9 deg either way; kept when the flange
// is >= 50 mm and >= 10 deg from the target and the part is in view.
JointVector random_start(const CellLoop& cell, const JointVector& q_target, std::mt19937& rng) {
  std::uniform_real_distribution<double> magnitude(3, 9);
  std::bernoulli_distribution sign(0.5);
  for (int attempt = 0; attempt < 10000; ++attempt) {
    JointVector q = q_target;
    for (int i = 0; i < 6; ++i) q(i) += (sign(rng) ? 1 : -1) * magnitude(rng) * kDeg;
    const auto away = experiments::flange_difference(cell.arm(), q_target, q);
    if (away.mm >= 50 && away.deg >= 10 && part_in_view(cell, q)) return q;
  }
  throw std::runtime_error("no random start with the part in view after 10000 draws");
}

json eye_in_hand_repeatability(const ExperimentOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  const int runs = options.runs > 0 ? options.runs : 10;
  const InjectedErrors errors(options);
  CellLoop cell(
      cell_with_errors(errors, options.seed, static_cast<int>(options.parameter("supersampling"))));
  experiments::settle_and_teach(cell, options.parameter("settle_s"));
  const JointVector q_target = cell.true_joints();
  const Eigen::Isometry3d taught_flange = cell.base_from_flange();
  const Eigen::Isometry3d taught_camera = cell.base_from_camera();
  const Eigen::Isometry3d taught_truth =
      cell.view().camera_from_object(q_target, cell.turntable_angle());

  std::mt19937 rng(options.seed);
  experiments::HomingOptions homing;
  homing.extra_servo_s = options.parameter("extra_servo_s");
  std::vector<Eigen::Isometry3d> flanges, cameras;
  json per_run = json::array();
  std::vector<double> seconds;
  std::string failure;                // ends the runs
  std::vector<std::string> failures;  // runs left out of the figures
  for (int run = 0; run < runs && failure.empty(); ++run) {
    const JointVector q_start = random_start(cell, q_target, rng);
    const auto away = experiments::flange_difference(cell.arm(), q_target, q_start);
    json entry = {{"start_offset_mm", away.mm}, {"start_offset_deg", away.deg}};
    try {
      experiments::move_to(cell, q_start);
      const int lost_before = cell.lost_frames();
      const experiments::HomingResult h = experiments::home(cell, homing);
      const auto final_error = experiments::flange_difference(cell.arm(), q_target, h.true_joints);
      entry.update({{"converged", h.converged},
                    {"seconds", h.seconds},
                    {"final_error_mm", final_error.mm},
                    {"final_error_deg", final_error.deg},
                    {"lost_frames", cell.lost_frames() - lost_before}});
      if (cell.tracked_pose()) {
        const auto drift = tracker_bias_change(cell, taught_truth);
        // What the servo still sees at the end (its error, eqs. 13-15).
        const pose_servo::PoseError seen =
            pose_servo::pose_error(*cell.tracked_pose(), *cell.target());
        entry.update({{"tracker_bias_change_mm", drift.translation_m * 1e3},
                      {"tracker_bias_change_deg", drift.rotation_rad / kDeg},
                      {"servo_error_mm", seen.translation_m() * 1e3},
                      {"servo_error_deg", seen.rotation_rad() / kDeg}});
      }
      if (!h.converged) {
        // Counted as a failure and left out of the figures; the next run starts from here if
        // the arm can still move and the tracker still sees the part.
        failures.push_back("run " + std::to_string(run) + " did not converge" +
                           (h.stop_reason.empty() ? "" : ": " + h.stop_reason));
        if (cell.gateway().status().mode == robot_gateway::Mode::kFault) cell.gateway().clear();
        cell.run_for(0.5);
        if (!cell.tracking()) failure = failures.back() + ", and the tracker lost the part";
      } else {
        flanges.push_back(h.base_from_flange);
        cameras.push_back(h.base_from_camera);
        seconds.push_back(h.seconds);
      }
    } catch (const std::exception& e) {
      failure = "run " + std::to_string(run) + ": " + e.what();
      failures.push_back(failure);
    }
    spdlog::info("repeatability run {}: {}", run, entry.dump());
    per_run.push_back(entry);
  }
  if (flanges.empty()) throw std::runtime_error(failures.empty() ? "no run" : failures.front());

  const auto flange = experiments::spread_about_mean(flanges);
  const auto camera = experiments::spread_about_mean(cameras);
  const auto flange_bias = experiments::pose_offset(flange.mean, taught_flange);
  const auto camera_bias = experiments::pose_offset(camera.mean, taught_camera);
  std::sort(seconds.begin(), seconds.end());
  return {{"experiment", "eye_in_hand_repeatability"},
          {"runs", runs},
          {"converged_runs", flanges.size()},
          {"failures", failures},
          {"rms_translation_mm", flange.rms_translation_m * 1e3},
          {"rms_rotation_deg", flange.rms_rotation_rad / kDeg},
          {"bias_translation_mm", flange_bias.translation_m * 1e3},
          {"bias_rotation_deg", flange_bias.rotation_rad / kDeg},
          {"camera_rms_translation_mm", camera.rms_translation_m * 1e3},
          {"camera_bias_translation_mm", camera_bias.translation_m * 1e3},
          {"camera_bias_rotation_deg", camera_bias.rotation_rad / kDeg},
          {"paper_rms_translation_mm", 0.08},
          {"paper_rms_rotation_deg", 0.06},
          {"goal_mm", 0.02},
          {"goal_deg", 0.02},
          {"seconds_median", seconds[seconds.size() / 2]},
          {"seconds_max", seconds.back()},
          {"per_run", per_run},
          {"parameters", options.parameters_json()},
          {"taught_flange", pose_json(taught_flange)},
          {"frames", cell.frames()},
          {"lost_frames", cell.lost_frames()},
          {"simulated_s", cell.now_s()},
          {"wall_s", wall_seconds_since(wall0)},
          {"seed", options.seed}};
}

double distance_to_circle(const experiments::CircleFit& fit, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - fit.centre;
  const double h = d.dot(fit.normal);
  return std::hypot(h, (d - h * fit.normal).norm() - fit.radius);
}

json circle_json(const experiments::CircleFit& fit, const cell::CellModel& cell,
                 const Eigen::Vector3d& taught) {
  // Against the true turntable axis (z of base_from_turntable through its origin).
  const Eigen::Vector3d axis = cell.turntable.base_from_turntable.linear().col(2);
  const Eigen::Vector3d origin = cell.turntable.base_from_turntable.translation();
  const Eigen::Vector3d d = fit.centre - origin;
  const double axis_angle = std::acos(std::min(1.0, std::abs(fit.normal.dot(axis))));
  const Eigen::Vector3d t = taught - origin;
  return {{"rms_mm", fit.rms_residual * 1e3},
          {"max_mm", fit.max_residual * 1e3},
          {"out_of_plane_rms_mm", fit.rms_out_of_plane * 1e3},
          {"radius_mm", fit.radius * 1e3},
          {"true_radius_mm", (t - t.dot(axis) * axis).norm() * 1e3},
          {"normal_to_axis_deg", axis_angle / kDeg},
          {"centre_to_axis_mm", (d - d.dot(axis) * axis).norm() * 1e3},
          {"taught_point_to_circle_mm", distance_to_circle(fit, taught) * 1e3}};
}

json eye_in_hand_turntable(const ExperimentOptions& options) {
  const auto wall0 = std::chrono::steady_clock::now();
  const int steps = options.runs > 0 ? options.runs : 15;
  constexpr double kStepDeg = 1.0;
  constexpr double kTableSpeedDegS = 2.0;  // a real table turns; the tracker follows the part
  const InjectedErrors errors(options);
  CellLoopConfig config =
      cell_with_errors(errors, options.seed, static_cast<int>(options.parameter("supersampling")));
  config.cell.turntable_present = true;
  config.cell.turntable_speed = kTableSpeedDegS * kDeg;
  CellLoop cell(config);
  const cell::CellModel true_cell = config.cell.model();

  // The target is taught once, on the part; after each step the robot must follow the part.
  experiments::settle_and_teach(cell, options.parameter("settle_s"));
  // The circle is fitted to the homed positions only: the taught pose is where the tracker was
  // taught, and the tracker's estimate of the same pose shifts after the first motion
  // (tracker_bias_change of eye_in_hand_repeatability); its distance to the circle is reported.
  std::vector<Eigen::Vector3d> flange_points, camera_points;
  const Eigen::Isometry3d taught_flange = cell.base_from_flange();
  const Eigen::Isometry3d taught_camera = cell.base_from_camera();
  experiments::HomingOptions homing;
  homing.extra_servo_s = options.parameter("extra_servo_s");
  json per_step = json::array();
  std::vector<double> seconds, from_ideal;
  std::string failure;
  const double angle0 = cell.turntable_angle();
  for (int step = 1; step <= steps && failure.empty(); ++step) {
    const double angle = angle0 + step * kStepDeg * kDeg;
    json entry = {{"turntable_deg", angle / kDeg}};
    try {
      cell.request_turntable(angle);
      if (!cell.run_until([&] { return std::abs(cell.turntable_angle() - angle) < 1e-12; }, 10)) {
        throw std::runtime_error("the turntable did not reach its angle");
      }
      if (!cell.tracking()) throw std::runtime_error("the tracker lost the part while it turned");
      const int lost_before = cell.lost_frames();
      const experiments::HomingResult h = experiments::home(cell, homing);
      // Where the flange should be: the taught pose carried round the axis with the part.
      const Eigen::Isometry3d turn = true_cell.turntable.base_from_turntable *
                                     Eigen::AngleAxisd(angle - angle0, Eigen::Vector3d::UnitZ()) *
                                     true_cell.turntable.base_from_turntable.inverse();
      const auto off_ideal = experiments::pose_offset(h.base_from_flange, turn * taught_flange);
      entry.update({{"converged", h.converged},
                    {"seconds", h.seconds},
                    {"from_ideal_mm", off_ideal.translation_m * 1e3},
                    {"from_ideal_deg", off_ideal.rotation_rad / kDeg},
                    {"lost_frames", cell.lost_frames() - lost_before}});
      if (!h.converged) {
        failure = "step " + std::to_string(step) + " did not converge: " + h.stop_reason;
      } else {
        flange_points.push_back(h.base_from_flange.translation());
        camera_points.push_back(h.base_from_camera.translation());
        seconds.push_back(h.seconds);
        from_ideal.push_back(off_ideal.translation_m * 1e3);
      }
    } catch (const std::exception& e) {
      failure = "step " + std::to_string(step) + ": " + e.what();
    }
    spdlog::info("turntable step {}: {}", step, entry.dump());
    per_step.push_back(entry);
  }
  if (flange_points.size() < 3) throw std::runtime_error(failure);

  const auto flange_fit = experiments::fit_circle_3d(flange_points);
  const auto camera_fit = experiments::fit_circle_3d(camera_points);
  std::sort(seconds.begin(), seconds.end());
  double ss = 0;
  for (double d : from_ideal) ss += d * d;
  return {{"experiment", "eye_in_hand_turntable"},
          {"steps", steps},
          {"step_deg", kStepDeg},
          {"points", flange_points.size()},
          {"failure", failure},
          {"circle_fit_rms_mm", flange_fit.rms_residual * 1e3},
          {"camera_circle_fit_rms_mm", camera_fit.rms_residual * 1e3},
          {"paper_circle_fit_rms_mm", 0.12},
          {"goal_mm", 0.05},
          {"flange_circle", circle_json(flange_fit, true_cell, taught_flange.translation())},
          {"camera_circle", circle_json(camera_fit, true_cell, taught_camera.translation())},
          {"from_ideal_rms_mm", std::sqrt(ss / std::max<size_t>(1, from_ideal.size()))},
          {"seconds_median", seconds.empty() ? 0.0 : seconds[seconds.size() / 2]},
          {"seconds_max", seconds.empty() ? 0.0 : seconds.back()},
          {"per_step", per_step},
          {"parameters", options.parameters_json()},
          {"turntable_speed_deg_s", kTableSpeedDegS},
          {"frames", cell.frames()},
          {"lost_frames", cell.lost_frames()},
          {"simulated_s", cell.now_s()},
          {"wall_s", wall_seconds_since(wall0)},
          {"seed", options.seed}};
}

const experiments::Registration repeatability_registration{
    "eye_in_hand_repeatability",
    {"in-process cell: home from --runs (10) random starts with injected errors; spread and bias "
     "of the final flange poses (paper 2.5.2)",
     eye_in_hand_repeatability, cell_parameters()}};
const experiments::Registration turntable_registration{
    "eye_in_hand_turntable",
    {"in-process cell: the part turned --runs (15) x 1 deg, homing after each step; circle fit "
     "to the final positions (paper 2.5.2)",
     eye_in_hand_turntable, cell_parameters()}};

}  // namespace
