// The fixed-stereo experiments of paper §4.1 (issue 14), in one process and in simulated time:
// the rig renders both cameras (RigView, the truth), the patch tracker and the stereo law run on
// the images with the committed rig calibration (the belief), and the gateway's screw mapping
// (damped least squares on the RX90's Jacobian) turns the screw into joint velocities, applied
// one frame later (the exposure-to-command latency). The truth judges: the true projection of
// the registered pose, the registered joints.
//
//   fixed_marker_precision  a still effector, 200 frames: each patch centre's spread and bias
//   fixed_repeatability     homing to a registered image position from `runs` starts
//   fixed_stereo_vs_mono    the same homing with one camera and with both
#include <random>

#include "experiment_registry.hpp"
#include "fixed_stereo_world.hpp"
#include "scenes.hpp"
#include "vigor/ibvs_servo/patch_points.hpp"
#include "vigor/ibvs_servo/stereo_ibvs_law.hpp"
#include "vigor/kinematics/rx90.hpp"
#include "vigor/marker_tracker/patch_tracker.hpp"
#include "vigor/robot_gateway/screw_mapper.hpp"
#include "vigor/sim_camera/rig_view.hpp"
#include "vigor/stereo/rig_calibration.hpp"

namespace vigor::experiments {
namespace {

using kinematics::JointVector;
using nlohmann::json;

constexpr double kDeg = M_PI / 180;

sim_camera::RigViewConfig rig_config(const ExperimentOptions& o) {
  // The rig moved after its calibration (paper §4 moves the rig): the truth turns, the
  // calibration the servo uses stays.
  const double moved = o.parameters.count("rig_moved_deg") ? o.parameter("rig_moved_deg") : 0.0;
  const double azimuth = fixed_stereo_world(o).rig.azimuth_deg;
  return fixed_stereo_world(o, {"render.blur_sigma=" + std::to_string(o.parameter("blur_sigma")),
                                "rig.azimuth_deg=" + std::to_string(azimuth + moved)});
}

// The working pose of the cell: the RX90's ready pose, turned a little.
JointVector registered_joints() {
  JointVector q = kinematics::rx90_ready_joints();
  q(0) += 0.05;
  q(1) += 0.03;
  q(4) -= 0.04;
  return q;
}

// What the experiment used, echoed in every line.
json rig_json(const sim_camera::RigViewConfig& c, const sim_camera::RigView& view) {
  const auto& k = view.camera(0).intrinsics;
  const double z = (view.camera(0).base_from_camera.inverse() *
                    kinematics::rx90_model().base_from_flange(registered_joints()).translation())
                       .z();
  return {{"image_size", {k.width, k.height}},
          {"focal_px", k.fx},
          {"baseline_m", c.rig.baseline},
          {"distance_m", c.rig.distance},
          {"patch_radius_px", k.fx * view.patches().radius / z},
          {"noise_sigma", c.noise_sigma},
          {"blur_sigma", c.blur_sigma},
          {"supersampling", c.supersampling}};
}

json marker_precision(const ExperimentOptions& o) {
  const auto config = rig_config(o);
  auto view = sim_camera::RigView::from_config(config);
  const auto calibration =
      stereo::load_rig_calibration(source_path("deploy/config/fixed-stereo-rig-calibration.yaml"));
  const int frames = o.frames > 0 ? o.frames : 200;
  const JointVector q = registered_joints();
  json lines = json::array();
  for (std::size_t c = 0; c < view.camera_count(); ++c) {
    const auto* cal = calibration.find(view.camera(c).name);
    marker_tracker::PatchTracker tracker(view.patches(), geometry::CameraModel(cal->intrinsics),
                                         {});
    const auto truth = view.patch_pixels(c, q);
    const std::size_t m = view.patches().size();
    std::vector<Eigen::Vector2d> sum(m, Eigen::Vector2d::Zero()), sum2(m, Eigen::Vector2d::Zero());
    int seen = 0;
    for (int f = 0; f < frames; ++f) {
      const auto obs = tracker.update(view.render(c, q), f * 40'000'000LL);
      if (obs.visible != m) continue;
      ++seen;
      for (std::size_t k = 0; k < m; ++k) {
        sum[k] += obs.points[k].pixel;
        sum2[k] += obs.points[k].pixel.cwiseProduct(obs.points[k].pixel);
      }
    }
    double var = 0, bias2 = 0, bias_max = 0;
    for (std::size_t k = 0; k < m; ++k) {
      const Eigen::Vector2d mean = sum[k] / seen;
      const Eigen::Vector2d v = sum2[k] / seen - mean.cwiseProduct(mean);
      var += v.sum() / 2;
      const double b = (mean - *truth[k]).norm();
      bias2 += b * b;
      bias_max = std::max(bias_max, b);
    }
    lines.push_back({{"experiment", "fixed_marker_precision"},
                     {"camera", view.camera(c).name},
                     {"frames", frames},
                     {"frames_all_seen", seen},
                     {"precision_px", std::sqrt(var / static_cast<double>(m))},
                     {"bias_px", std::sqrt(bias2 / static_cast<double>(m))},
                     {"bias_max_px", bias_max},
                     {"rig", rig_json(config, view)},
                     {"seed", seed_of(o)}});
  }
  return lines;
}

struct HomingResult {
  bool converged = false;
  int frames = 0;
  double image_rms_px = 0;  // against the true projection of the registered pose
  double joint_rms_deg = 0, joint_max_deg = 0, cartesian_mm = 0;
};

// One homing: registers the image position at `target` (mean of 10 frames, as TEACH does),
// starts at `start`, servos at 25 Hz with a one-frame delay until the servo's own error has
// stayed below converged_px for 10 frames (or max_frames), then holds `hold_frames` more, as an
// armed servo goes on doing, before it is judged.
HomingResult home(sim_camera::RigView& view, const stereo::RigCalibration& calibration,
                  const std::vector<std::size_t>& cameras, const JointVector& target,
                  const JointVector& start, int max_frames, int hold_frames) {
  const auto arm = kinematics::rx90_model();
  const robot_gateway::ScrewMapper mapper(arm, Eigen::Isometry3d::Identity(), 0.05, 0.05);
  std::vector<geometry::CameraModel> models;
  std::vector<const stereo::CameraCalibration*> cals;
  for (std::size_t c : cameras) {
    cals.push_back(calibration.find(view.camera(c).name));
    models.emplace_back(cals.back()->intrinsics);
  }
  std::vector<marker_tracker::PatchTracker> trackers;
  for (std::size_t i = 0; i < cameras.size(); ++i)
    trackers.emplace_back(view.patches(), models[i], marker_tracker::PatchTrackerOptions{});
  // Register the goal: the mean of 10 frames at the target.
  std::vector<std::map<std::uint32_t, Eigen::Vector2d>> goal(cameras.size());
  for (int f = 0; f < 10; ++f) {
    for (std::size_t i = 0; i < cameras.size(); ++i) {
      const auto o = trackers[i].update(view.render(cameras[i], target), f * 40'000'000LL);
      for (const auto& p : o.points) {
        if (p.valid)
          goal[i].try_emplace(p.id, Eigen::Vector2d::Zero()).first->second += p.pixel / 10.0;
      }
    }
  }
  for (auto& t : trackers) t.reset();
  ibvs_servo::IbvsGains gains;
  JointVector q = start, qdot = JointVector::Zero();
  std::optional<Eigen::Isometry3d> last_flange;
  HomingResult r;
  int converged_frames = 0, held = 0;
  const double dt = 0.04;
  for (int f = 0; f < max_frames + hold_frames; ++f) {
    std::vector<ibvs_servo::CameraPatches> seen;
    std::vector<ibvs_servo::CameraFeatures> features;
    for (std::size_t i = 0; i < cameras.size(); ++i) {
      const auto o = trackers[i].update(view.render(cameras[i], q), (100 + f) * 40'000'000LL);
      ibvs_servo::CameraPatches s{&models[i], cals[i]->camera_from_base(), {}};
      for (const auto& p : o.points) {
        if (p.valid) s.pixels[p.id] = p.pixel;
      }
      features.push_back(
          ibvs_servo::camera_features(s.camera_from_base, models[i], s.pixels, goal[i]));
      seen.push_back(std::move(s));
    }
    // The command computed from this frame acts from the next one on.
    q += qdot * dt;
    const auto points = ibvs_servo::locate_patches(seen, view.patches(), last_flange);
    if (points.base_from_flange) last_flange = points.base_from_flange;
    const auto cmd = ibvs_servo::compute_ibvs_command(features, points.in_base, gains);
    qdot = cmd.refusal.empty() ? mapper.joints_from_spatial_twist(q, cmd.screw).qdot
                               : JointVector::Zero();
    if (r.converged) {
      if (++held >= hold_frames) break;
      continue;
    }
    if (f >= max_frames) break;
    r.frames = f + 1;
    converged_frames = cmd.refusal.empty() && cmd.converged ? converged_frames + 1 : 0;
    if (converged_frames >= 10) r.converged = true;
  }
  // Judged by the truth: the registered pose's true projection, and its joints.
  double sum2 = 0;
  int n = 0;
  for (std::size_t c : cameras) {
    const auto now = view.patch_pixels(c, q), then = view.patch_pixels(c, target);
    for (std::size_t k = 0; k < now.size(); ++k) {
      if (!now[k] || !then[k]) continue;
      sum2 += (*now[k] - *then[k]).squaredNorm();
      ++n;
    }
  }
  r.image_rms_px = std::sqrt(sum2 / std::max(n, 1));
  const JointVector dq = (q - target) / kDeg;
  r.joint_rms_deg = dq.norm() / std::sqrt(6.0);
  r.joint_max_deg = dq.cwiseAbs().maxCoeff();
  r.cartesian_mm =
      (arm.base_from_flange(q).translation() - arm.base_from_flange(target).translation()).norm() *
      1e3;
  return r;
}

std::vector<JointVector> starts(int n, unsigned seed, double spread_deg) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<JointVector> out;
  for (int i = 0; i < n; ++i) {
    JointVector q = registered_joints();
    for (int j = 0; j < 6; ++j) q(j) += spread_deg * kDeg * u(rng);
    out.push_back(q);
  }
  return out;
}

json homing_lines(const ExperimentOptions& o, const std::string& experiment,
                  const std::vector<std::vector<std::size_t>>& camera_sets) {
  const auto config = rig_config(o);
  auto view = sim_camera::RigView::from_config(config);
  const auto calibration =
      stereo::load_rig_calibration(source_path("deploy/config/fixed-stereo-rig-calibration.yaml"));
  const int runs = o.runs > 0 ? o.runs : 10;
  const auto from = starts(runs, seed_of(o), o.parameter("start_spread_deg"));
  const int max_frames = static_cast<int>(o.parameter("max_frames"));
  const int hold_frames = static_cast<int>(o.parameter("hold_s") * 25);
  json lines = json::array();
  for (const auto& cameras : camera_sets) {
    double image2 = 0, joint2 = 0, cart2 = 0, seconds = 0, joint_max = 0;
    int converged = 0;
    for (int i = 0; i < runs; ++i) {
      const HomingResult r = home(view, calibration, cameras, registered_joints(),
                                  from[static_cast<std::size_t>(i)], max_frames, hold_frames);
      converged += r.converged ? 1 : 0;
      image2 += r.image_rms_px * r.image_rms_px;
      joint2 += r.joint_rms_deg * r.joint_rms_deg;
      cart2 += r.cartesian_mm * r.cartesian_mm;
      joint_max = std::max(joint_max, r.joint_max_deg);
      seconds += r.frames * 0.04;
    }
    lines.push_back({{"experiment", experiment},
                     {"cameras", cameras.size()},
                     {"runs", runs},
                     {"converged", converged},
                     {"image_rms_px", std::sqrt(image2 / runs)},
                     {"joint_rms_deg", std::sqrt(joint2 / runs)},
                     {"joint_max_deg", joint_max},
                     {"cartesian_rms_mm", std::sqrt(cart2 / runs)},
                     {"mean_time_to_converge_s", seconds / runs},
                     {"rig", rig_json(config, view)},
                     {"parameters", o.parameters_json()},
                     {"seed", seed_of(o)}});
  }
  return lines;
}

const Parameters kRigParameters = {
    {"seed", {0, "seed of the sensor noise and of the starts (0: --seed)"}},
    {"noise_sigma", {2, "sensor noise, grey levels"}},
    {"blur_sigma", {0, "defocus blur, px"}},
};

Parameters with_homing(Parameters p) {
  p["start_spread_deg"] = {4, "starts: each joint off the registered pose by up to this, deg"};
  p["max_frames"] = {600, "a homing that has not converged after this many frames (25 Hz) fails"};
  p["hold_s"] = {2, "after converging the servo goes on this long before the errors are judged"};
  p["rig_moved_deg"] = {0,
                        "the rig turned about the vertical through its fixation point by this "
                        "after it was calibrated (the servo keeps the old calibration), deg"};
  return p;
}

const Registration precision{
    "fixed_marker_precision",
    {"a still effector seen by the fixed rig for 200 frames: each patch centre's spread "
     "(precision_px) and its bias against the true projection (bias_px), per camera",
     marker_precision, kRigParameters}};

const Registration repeatability{
    "fixed_repeatability",
    {"homing to a registered image position (paper §4.1) from --runs starts, both cameras: image "
     "error against the true projection, joint and Cartesian error against the registered pose",
     [](const ExperimentOptions& o) {
       return homing_lines(o, "fixed_repeatability", {{0, 1}});
     },
     with_homing(kRigParameters)}};

const Registration stereo_vs_mono{
    "fixed_stereo_vs_mono",
    {"the same homing with the left camera alone and with both: time to converge and final "
     "errors per case",
     [](const ExperimentOptions& o) {
       return homing_lines(o, "fixed_stereo_vs_mono", {{0}, {0, 1}});
     },
     with_homing(kRigParameters)}};

}  // namespace
}  // namespace vigor::experiments
