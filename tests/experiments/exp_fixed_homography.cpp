// fixed_homography_convergence (paper §4.2): how well the goal computed through the projective
// homography H brings the effector to the taught pose on a workpiece that moved, against a
// Euclidean baseline on the same frames.
//
// Each run, in one process: the rig (RigView, the truth) renders both cameras at the taught pose
// (the reference pair, `frames` exposures averaged, as goal_transfer does) and, after the
// workpiece moved by a random rigid motion (and, with rig=repointed, the rig was swung on its
// stand and the right camera re-aimed on its own: a non-rigid change of the rig), with the
// effector elsewhere (the current pair). The cell's own detectors find the coded targets and the
// control patches in the images; extra noise (extra_noise_px) only ever goes on top of real
// detections. From the same frames:
//   projective  goal_transfer's compute_goal on a subset of n targets (no Euclidean calibration);
//   euclidean   the targets triangulated with the rig calibration in both pairs, the rigid motion
//               between them fitted (Umeyama), the taught patches carried by it and projected
//               with the calibration.
// A goal is judged where the servo would bring the effector with it: the flange pose whose
// patches' true images match the goal points best in both cameras (the servo's fixed point; the
// closed loop reaches it to 0.006 px, fixed_repeatability), against the truth, the taught flange
// pose carried by the workpiece's motion: Cartesian error of the flange (mm) and the joint error
// (rms over the six joints, deg). Medians over the runs, one line per case.
#include <Eigen/Geometry>
#include <algorithm>
#include <opencv2/imgproc.hpp>
#include <random>

#include "experiment_registry.hpp"
#include "fixed_stereo_world.hpp"
#include "scenes.hpp"
#include "vigor/goal_transfer/goal_computation.hpp"
#include "vigor/kinematics/rx90.hpp"
#include "vigor/marker_tracker/patch_tracker.hpp"
#include "vigor/projective/least_squares.hpp"
#include "vigor/projective/refusal.hpp"
#include "vigor/sim_camera/rig_view.hpp"
#include "vigor/stereo/ideal_pixels.hpp"
#include "vigor/stereo/rig_calibration.hpp"
#include "vigor/stereo/target_detector.hpp"
#include "vigor/stereo/triangulation.hpp"

namespace vigor::experiments {
namespace {

using goal_transfer::PixelsById;
using goal_transfer::StereoObservation;
using kinematics::JointVector;
using nlohmann::json;

constexpr double kDeg = M_PI / 180;

// The rig's two cameras as the calibration believes them, and the truth's.
struct Cameras {
  std::vector<geometry::CameraModel> calibrated;
  std::array<Eigen::Isometry3d, 2> calibrated_camera_from_base;
};

// One pose of the effector seen `frames` times: the per-id mean of every target and patch found
// in every exposure (detected pixels), and the targets' spread (rms standard deviation of one
// coordinate) as the detector's measured sigma.
struct Seen {
  StereoObservation mean;
  double target_sigma_px = 0;
};

Seen observe(sim_camera::RigView& view, const Cameras& cams, const JointVector& q, int frames,
             double extra_noise_px, std::mt19937& rng) {
  std::normal_distribution<double> noise(0, extra_noise_px);
  auto jitter = [&](Eigen::Vector2d p) {
    return extra_noise_px > 0 ? Eigen::Vector2d(p.x() + noise(rng), p.y() + noise(rng)) : p;
  };
  std::array<std::map<std::uint32_t, std::vector<Eigen::Vector2d>>, 2> targets, patches;
  for (std::size_t c = 0; c < 2; ++c) {
    marker_tracker::PatchTracker tracker(view.patches(), cams.calibrated[c], {});
    for (int f = 0; f < frames; ++f) {
      const cv::Mat image = view.render(c, q);
      for (const auto& t : stereo::detect_coded_targets(image)) {
        targets[c][static_cast<std::uint32_t>(t.id)].push_back(jitter(t.centre));
      }
      const auto o = tracker.update(image, f * 40'000'000LL);
      for (const auto& p : o.points) {
        if (p.valid) patches[c][p.id].push_back(jitter(p.pixel));
      }
    }
  }
  Seen s;
  double var = 0;
  int count = 0;
  for (std::size_t c = 0; c < 2; ++c) {
    for (const auto& [id, list] : targets[c]) {
      if (static_cast<int>(list.size()) != frames) continue;  // not seen in every exposure
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (const auto& p : list) mean += p;
      mean /= frames;
      s.mean.targets[c][id] = mean;
      if (frames > 1) {
        double v = 0;
        for (const auto& p : list) v += (p - mean).squaredNorm();
        var += v / (2.0 * (frames - 1));
        ++count;
      }
    }
    for (const auto& [id, list] : patches[c]) {
      if (static_cast<int>(list.size()) != frames) continue;
      Eigen::Vector2d mean = Eigen::Vector2d::Zero();
      for (const auto& p : list) mean += p;
      s.mean.effector[c][id] = mean / frames;
    }
  }
  s.target_sigma_px = count ? std::sqrt(var / count) : 0;
  return s;
}

StereoObservation ideal(const StereoObservation& o, const Cameras& cams) {
  StereoObservation out;
  for (std::size_t c = 0; c < 2; ++c) {
    for (const auto& [id, px] : o.targets[c])
      out.targets[c][id] = stereo::ideal_pixel(cams.calibrated[c], px);
    for (const auto& [id, px] : o.effector[c])
      out.effector[c][id] = stereo::ideal_pixel(cams.calibrated[c], px);
  }
  return out;
}

// The flange pose the servo converges to: its patches' true images (detected pixels) closest
// to the goal points in both cameras.
class ServoFixedPoint : public projective::LocalProblem {
 public:
  ServoFixedPoint(const sim_camera::RigView& view, const std::array<PixelsById, 2>& goal,
                  Eigen::Isometry3d start)
      : view_(view), goal_(goal), T_(start) {
    for (std::size_t c = 0; c < 2; ++c) models_.emplace_back(view.camera(c).intrinsics);
  }
  int tangent_dimension() const override { return 6; }
  int residual_count() const override {
    return 2 * static_cast<int>(goal_[0].size() + goal_[1].size());
  }
  Eigen::VectorXd residuals(const Eigen::VectorXd& step) const override {
    const Eigen::Isometry3d T = moved(step);
    Eigen::VectorXd r(residual_count());
    Eigen::Index k = 0;
    for (std::size_t c = 0; c < 2; ++c) {
      const Eigen::Isometry3d camera_from_flange = view_.camera(c).base_from_camera.inverse() * T;
      for (const auto& [id, g] : goal_[c]) {
        Eigen::Vector2d px;
        if (!models_[c].project(camera_from_flange * view_.patches().positions[id - 1], px)) {
          px = Eigen::Vector2d::Constant(1e6);
        }
        r.segment<2>(k) = px - g;
        k += 2;
      }
    }
    return r;
  }
  void apply(const Eigen::VectorXd& step) override { T_ = moved(step); }
  const Eigen::Isometry3d& pose() const { return T_; }

 private:
  // Millimetres and milliradians: the step's coordinates of order 1.
  Eigen::Isometry3d moved(const Eigen::VectorXd& step) const {
    Eigen::Isometry3d T = T_;
    T.translation() += step.head<3>() * 1e-3;
    const Eigen::Vector3d w = step.tail<3>() * 1e-3;
    if (w.norm() > 0)
      T.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix() * T.linear();
    return T;
  }
  const sim_camera::RigView& view_;
  std::array<PixelsById, 2> goal_;
  std::vector<geometry::CameraModel> models_;
  Eigen::Isometry3d T_;
};

struct Judged {
  double cartesian_mm = 0, joint_deg = 0, joint_max_deg = 0, goal_error_px = 0;
};

Judged judge(const sim_camera::RigView& view, const std::array<PixelsById, 2>& goal_detected,
             const Eigen::Isometry3d& truth, const JointVector& q_taught) {
  ServoFixedPoint fixed(view, goal_detected, truth);
  projective::solve_levenberg_marquardt(fixed);
  const auto arm = kinematics::rx90_model();
  Judged j;
  j.cartesian_mm = (fixed.pose().translation() - truth.translation()).norm() * 1e3;
  const auto q_truth = arm.inverse_kinematics(truth, q_taught);
  const auto q_conv = arm.inverse_kinematics(fixed.pose(), q_truth.value_or(q_taught));
  if (q_truth && q_conv) {
    const JointVector dq = (*q_conv - *q_truth) / kDeg;
    j.joint_deg = dq.norm() / std::sqrt(6.0);
    j.joint_max_deg = dq.cwiseAbs().maxCoeff();
  } else {
    j.joint_deg = j.joint_max_deg = std::nan("");
  }
  // The goal points against the truth's patches, px rms.
  double sum2 = 0;
  int n = 0;
  for (std::size_t c = 0; c < 2; ++c) {
    const geometry::CameraModel model(view.camera(c).intrinsics);
    for (const auto& [id, g] : goal_detected[c]) {
      Eigen::Vector2d px;
      if (!model.project(
              view.camera(c).base_from_camera.inverse() * truth * view.patches().positions[id - 1],
              px))
        continue;
      sum2 += (px - g).squaredNorm();
      ++n;
    }
  }
  j.goal_error_px = std::sqrt(sum2 / std::max(n, 1));
  return j;
}

// The targets H may use, chosen in the reference left image: `well` spreads n of them over the
// workpiece (farthest-point order from the one farthest from the effector), `poor` takes the
// tightest n (a target and its n - 1 nearest). Empty when a poor set does not fit within
// max_extent of the image.
struct Subset {
  std::set<std::uint32_t> ids;
  bool goal_inside_hull = false;
  double extent = 0;  // its bounding box's area, fraction of the image's
};

Subset choose(const StereoObservation& ref, const StereoObservation& cur, std::size_t n, bool well,
              const cell::RigCamera& camera, double max_extent) {
  std::vector<std::pair<std::uint32_t, Eigen::Vector2d>> available;
  for (const auto& [id, px] : ref.targets[0]) {
    if (ref.targets[1].count(id) && cur.targets[0].count(id) && cur.targets[1].count(id)) {
      available.emplace_back(id, px);
    }
  }
  Eigen::Vector2d goal = Eigen::Vector2d::Zero();
  for (const auto& [id, px] : ref.effector[0])
    goal += px / static_cast<double>(ref.effector[0].size());
  Subset s;
  if (available.size() < n) return s;
  auto farthest_from = [&](const Eigen::Vector2d& p) {
    return std::max_element(available.begin(), available.end(), [&](const auto& a, const auto& b) {
      return (a.second - p).norm() < (b.second - p).norm();
    });
  };
  std::vector<std::pair<std::uint32_t, Eigen::Vector2d>> chosen;
  const auto seed = *farthest_from(goal);
  if (well) {
    chosen.push_back(seed);
    while (chosen.size() < n) {
      double best = -1;
      std::pair<std::uint32_t, Eigen::Vector2d> next = available.front();
      for (const auto& a : available) {
        double d = 1e300;
        for (const auto& c : chosen) d = std::min(d, (a.second - c.second).norm());
        if (d > best) {
          best = d;
          next = a;
        }
      }
      chosen.push_back(next);
    }
  } else {
    // The tightest n: around each target its n - 1 nearest, the set with the smallest extent.
    double tightest = 1e300;
    for (const auto& centre : available) {
      auto sorted = available;
      std::sort(sorted.begin(), sorted.end(), [&](const auto& a, const auto& b) {
        return (a.second - centre.second).norm() < (b.second - centre.second).norm();
      });
      sorted.resize(n);
      Eigen::Vector2d lo = sorted.front().second, hi = lo;
      for (const auto& c : sorted) {
        lo = lo.cwiseMin(c.second);
        hi = hi.cwiseMax(c.second);
      }
      const double extent = (hi.x() - lo.x()) * (hi.y() - lo.y());
      if (extent < tightest) {
        tightest = extent;
        chosen = sorted;
      }
    }
  }
  std::vector<cv::Point2f> points;
  Eigen::Vector2d lo = chosen.front().second, hi = lo;
  for (const auto& c : chosen) {
    points.emplace_back(static_cast<float>(c.second.x()), static_cast<float>(c.second.y()));
    lo = lo.cwiseMin(c.second);
    hi = hi.cwiseMax(c.second);
  }
  s.extent = (hi.x() - lo.x()) * (hi.y() - lo.y()) /
             (static_cast<double>(camera.intrinsics.width) * camera.intrinsics.height);
  std::vector<cv::Point2f> hull;
  cv::convexHull(points, hull);
  s.goal_inside_hull =
      cv::pointPolygonTest(
          hull, cv::Point2f(static_cast<float>(goal.x()), static_cast<float>(goal.y())), false) > 0;
  // Poorly spread: within max_extent of the image's area, and on one side of the goal.
  if (!well && (s.extent > max_extent || s.goal_inside_hull)) return s;
  for (const auto& c : chosen) s.ids.insert(c.first);
  return s;
}

// The Euclidean baseline's goal: the targets triangulated with the calibration in both pairs,
// the rigid motion between them, the taught patches carried by it, projected with the
// calibration. nullopt with fewer than 3 common targets.
std::optional<std::array<PixelsById, 2>> euclidean_goal(const StereoObservation& ref,
                                                        const StereoObservation& cur,
                                                        const std::set<std::uint32_t>& ids,
                                                        const Cameras& cams) {
  const std::vector<stereo::CameraView> views = {
      {&cams.calibrated[0], cams.calibrated_camera_from_base[0]},
      {&cams.calibrated[1], cams.calibrated_camera_from_base[1]}};
  auto locate = [&](const PixelsById& l, const PixelsById& r,
                    std::uint32_t id) -> std::optional<Eigen::Vector3d> {
    const auto a = l.find(id), b = r.find(id);
    if (a == l.end() || b == r.end()) return std::nullopt;
    const auto t = stereo::triangulate(views, {a->second, b->second});
    if (!t) return std::nullopt;
    return t->point_in_base;
  };
  std::vector<Eigen::Vector3d> from, to;
  for (auto id : ids) {
    const auto a = locate(ref.targets[0], ref.targets[1], id),
               b = locate(cur.targets[0], cur.targets[1], id);
    if (a && b) {
      from.push_back(*a);
      to.push_back(*b);
    }
  }
  if (from.size() < 3) return std::nullopt;
  Eigen::Matrix3Xd A(3, from.size()), B(3, to.size());
  for (std::size_t i = 0; i < from.size(); ++i) {
    A.col(static_cast<Eigen::Index>(i)) = from[i];
    B.col(static_cast<Eigen::Index>(i)) = to[i];
  }
  const Eigen::Isometry3d moved(Eigen::umeyama(A, B, false));
  std::array<PixelsById, 2> goal;
  for (const auto& [id, px] : ref.effector[0]) {
    const auto p = locate(ref.effector[0], ref.effector[1], id);
    if (!p) continue;
    for (std::size_t c = 0; c < 2; ++c) {
      Eigen::Vector2d g;
      if (cams.calibrated[c].project(cams.calibrated_camera_from_base[c] * (moved * *p), g))
        goal[c][id] = g;
    }
  }
  return goal;
}

struct CaseStats {
  std::vector<double> cartesian, joint, joint_max, goal_px, sigma;
  int refused = 0;
  bool inside_hull = true;
  double extent = 0;
  std::string last_refusal;
};

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// The taught pose: the torch low over the seam between the stiffeners, its patches seen inside
// the targets' spread (the ready pose's flange lowered by 0.2 m and moved 0.05 m towards the rig).
JointVector taught_joints() {
  return (JointVector() << 0, -0.879804, -1.77224, 0, -0.489567, 0).finished();
}

json homography_convergence(const ExperimentOptions& o) {
  const auto config = fixed_stereo_world(o);
  const auto calibration =
      stereo::load_rig_calibration(source_path("deploy/config/fixed-stereo-rig-calibration.yaml"));
  const int runs = o.runs > 0 ? o.runs : 10;
  const int frames = o.frames > 0 ? o.frames : 10;
  const std::vector<std::size_t> sizes = {5, 8, 12, 20};
  const auto arm = kinematics::rx90_model();
  std::mt19937 rng(seed_of(o));
  std::uniform_real_distribution<double> u(-1, 1);
  json lines = json::array();
  double sigma_sum = 0;
  int sigma_count = 0;
  for (const std::string rig : {"rigid", "repointed"}) {
    std::map<std::string, CaseStats> stats;  // "method/points/spread"
    for (int run = 0; run < runs; ++run) {
      auto view = sim_camera::RigView::from_config(config);
      Cameras cams;
      for (std::size_t c = 0; c < 2; ++c) {
        const auto* cal = calibration.find(view.camera(c).name);
        cams.calibrated.emplace_back(cal->intrinsics);
        cams.calibrated_camera_from_base[c] = cal->camera_from_base();
      }
      const JointVector q_taught = taught_joints();
      const Seen ref = observe(view, cams, q_taught, frames, o.parameter("extra_noise_px"), rng);
      sigma_sum += ref.target_sigma_px;
      ++sigma_count;
      // The workpiece set down elsewhere: about a point under the taught flange.
      const Eigen::Isometry3d taught = arm.base_from_flange(q_taught);
      Eigen::Vector3d pivot = taught.translation();
      pivot.z() = 0;
      Eigen::Isometry3d D = Eigen::Isometry3d::Identity();
      D.translate(pivot + Eigen::Vector3d(u(rng), u(rng), 0) * o.parameter("shift_mm") * 1e-3);
      D.rotate(
          Eigen::AngleAxisd(u(rng) * o.parameter("turn_deg") * kDeg, Eigen::Vector3d::UnitZ()));
      D.translate(-pivot);
      view.set_base_from_part(D * view.base_from_part());
      if (rig == "repointed") {
        const Eigen::Vector3d look_at(config.rig.look_at[0], config.rig.look_at[1],
                                      config.rig.look_at[2]);
        Eigen::Isometry3d swing = Eigen::Isometry3d::Identity();
        swing.translate(look_at);
        swing.rotate(
            Eigen::AngleAxisd(o.parameter("repoint_deg") * kDeg, Eigen::Vector3d::UnitZ()));
        swing.translate(-look_at);
        for (std::size_t c = 0; c < 2; ++c)
          view.set_base_from_camera(c, swing * view.camera(c).base_from_camera);
        // The right camera re-aimed on its own: turned about its own vertical axis.
        Eigen::Isometry3d aim = view.camera(1).base_from_camera;
        aim.linear() =
            Eigen::AngleAxisd(o.parameter("reaim_deg") * kDeg, Eigen::Vector3d::UnitZ()) *
            aim.linear();
        view.set_base_from_camera(1, aim);
      }
      JointVector q_off = q_taught;
      for (int j = 0; j < 6; ++j) q_off(j) += 5 * kDeg * u(rng);
      const Seen cur = observe(view, cams, q_off, frames, o.parameter("extra_noise_px"), rng);
      const Eigen::Isometry3d truth = D * taught;

      for (std::size_t n : sizes) {
        for (const bool well : {true, false}) {
          const Subset subset = choose(ref.mean, cur.mean, n, well, view.camera(0), 0.2);
          const std::string spread = well ? "well" : "poor";
          for (const std::string method : {"projective", "euclidean"}) {
            CaseStats& st = stats[method + "/" + std::to_string(n) + "/" + spread];
            st.extent = std::max(st.extent, subset.extent);
            if (subset.ids.empty()) {
              ++st.refused;
              st.last_refusal =
                  well ? "fewer targets in view than n"
                       : "no n targets within 20 % of the image, the goal outside them";
              continue;
            }
            st.inside_hull = st.inside_hull && subset.goal_inside_hull;
            std::optional<std::array<PixelsById, 2>> goal;
            if (method == "projective") {
              goal_transfer::GoalOptions options;
              options.use_targets = subset.ids;
              // As in the cell: a goal predicted less precise than 0.5 px is refused.
              try {
                const auto g = goal_transfer::compute_goal(ideal(ref.mean, cams),
                                                           ideal(cur.mean, cams), options);
                std::array<PixelsById, 2> detected;
                for (std::size_t c = 0; c < 2; ++c) {
                  for (const auto& [id, p] : g.points[c]) {
                    Eigen::Vector2d px;
                    if (stereo::detected_pixel(cams.calibrated[c], p.pixel, px))
                      detected[c][id] = px;
                  }
                }
                st.sigma.push_back(g.worst_sigma_px);
                goal = detected;
              } catch (const projective::Refusal& e) {
                ++st.refused;
                st.last_refusal = e.what();
              }
            } else {
              goal = euclidean_goal(ref.mean, cur.mean, subset.ids, cams);
              if (!goal) {
                ++st.refused;
                st.last_refusal = "fewer than 3 targets triangulated";
              }
            }
            if (!goal) continue;
            const Judged j = judge(view, *goal, truth, q_taught);
            st.cartesian.push_back(j.cartesian_mm);
            st.joint.push_back(j.joint_deg);
            st.joint_max.push_back(j.joint_max_deg);
            st.goal_px.push_back(j.goal_error_px);
          }
        }
      }
    }
    for (std::size_t n : sizes) {
      for (const std::string spread : {"well", "poor"}) {
        for (const std::string method : {"projective", "euclidean"}) {
          const CaseStats& st = stats[method + "/" + std::to_string(n) + "/" + spread];
          json line = {{"experiment", "fixed_homography_convergence"},
                       {"method", method},
                       {"points", n},
                       {"spread", spread},
                       {"rig", rig},
                       {"runs", st.cartesian.size()},
                       {"refused", st.refused},
                       {"cartesian_mm", median(st.cartesian)},
                       {"joint_deg", median(st.joint)},
                       {"joint_max_deg", median(st.joint_max)},
                       {"goal_error_px", median(st.goal_px)},
                       {"extent_of_image", st.extent},
                       {"goal_inside_hull", st.inside_hull}};
          if (method == "projective") line["goal_sigma_px"] = median(st.sigma);
          if (st.refused) line["refusal"] = st.last_refusal;
          if (st.cartesian.empty()) {
            line["cartesian_mm"] = nullptr;
            line["joint_deg"] = nullptr;
            line["joint_max_deg"] = nullptr;
            line["goal_error_px"] = nullptr;
          }
          lines.push_back(line);
        }
      }
    }
  }
  json summary = {{"experiment", "fixed_homography_convergence"},
                  {"summary", true},
                  {"detector_sigma_px", sigma_count ? sigma_sum / sigma_count : 0.0},
                  {"frames_averaged", frames},
                  {"parameters", o.parameters_json()},
                  {"seed", seed_of(o)}};
  lines.push_back(summary);
  return lines;
}

const Registration registration{
    "fixed_homography_convergence",
    {"the goal through the projective homography (paper §4.2) after random rigid motions of the "
     "workpiece, from n = 5, 8, 12, 20 well or poorly spread targets, rig rigid or re-pointed, "
     "against a Euclidean baseline (calibrated triangulation and a rigid fit) on the same frames: "
     "the flange's Cartesian and joint error where the servo converges (medians over --runs)",
     homography_convergence,
     {{"seed", {0, "seed of the noise, the motions and the starts (0: --seed)"}},
      {"noise_sigma", {2, "sensor noise, grey levels"}},
      {"extra_noise_px", {0, "Gaussian noise added to every detection, px"}},
      {"shift_mm", {30, "the workpiece moves by up to this in x and y, mm"}},
      {"turn_deg", {6, "... and turns about the vertical by up to this, deg"}},
      {"repoint_deg", {4, "rig=repointed: the rig swung on its stand by this, deg"}},
      {"reaim_deg", {1, "rig=repointed: and the right camera re-aimed on its own by this, deg"}}}}};

}  // namespace
}  // namespace vigor::experiments
