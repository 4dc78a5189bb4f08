// Paper Fig. 7: "3D convergence in joint space (left) and in Cartesian space (right)". Here the
// panels are stacked on one time axis, so that the robot-mode band and the stop markers line up
// with every curve: joints (deg, relative to their final value), translation error (mm) and
// rotation error (deg), eqs. 13-15 against the taught target when known; in a recording without
// tracked poses (the fixed-stereo cell), the flange's from the joints against its final pose.
#include <spdlog/fmt/fmt.h>

#include <cmath>
#include <limits>
#include <map>
#include <vigor/kinematics/rx90.hpp>
#include <vigor/pose_servo/pose_servo_law.hpp>

#include "plot_common.hpp"
#include "vigor/plot_tool/plots.hpp"

namespace vigor::plot_tool {

namespace {

constexpr double kDegPerRad = 180.0 / M_PI;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct CartesianError {
  std::vector<double> t, mm, deg;
};

// Each TRACKING_OK pose against the reference (eqs. 13-15: T = E E_t^-1, t of T, log of R_T);
// a pose that is not usable breaks the curve.
CartesianError cartesian_error(const Recording& r, const Eigen::Isometry3d& reference) {
  CartesianError e;
  for (const auto& p : r.poses) {
    e.t.push_back(p.t);
    if (!p.camera_from_object) {
      e.mm.push_back(kNaN);
      e.deg.push_back(kNaN);
      continue;
    }
    const pose_servo::PoseError error = pose_servo::pose_error(*p.camera_from_object, reference);
    e.mm.push_back(error.translation_m() * 1e3);
    e.deg.push_back(error.rotation_rad() * kDegPerRad);
  }
  return e;
}

// Without a tracked pose (the fixed-stereo cell: its cameras watch the robot, not from it), the
// flange by the RX90's forward kinematics of the reported joints, against its final pose: the
// paper's Fig. 7 right, "3D convergence in Cartesian space".
CartesianError flange_error(const Recording& r) {
  CartesianError e;
  const auto arm = kinematics::rx90_model();
  auto flange = [&](const std::vector<double>& q) -> std::optional<Eigen::Isometry3d> {
    if (q.size() < 6) return std::nullopt;
    kinematics::JointVector v;
    for (int i = 0; i < 6; ++i) v(i) = q[static_cast<std::size_t>(i)];
    if (!v.allFinite()) return std::nullopt;
    return arm.base_from_flange(v);
  };
  const auto final_pose = flange(r.joints.back().position);
  if (!final_pose) return e;
  for (const auto& sample : r.joints) {
    const auto T = flange(sample.position);
    e.t.push_back(sample.t);
    if (!T) {
      e.mm.push_back(kNaN);
      e.deg.push_back(kNaN);
      continue;
    }
    e.mm.push_back((T->translation() - final_pose->translation()).norm() * 1e3);
    e.deg.push_back(Eigen::AngleAxisd(T->linear() * final_pose->linear().transpose()).angle() *
                    kDegPerRad);
  }
  return e;
}

std::optional<Eigen::Isometry3d> last_tracked_pose(const Recording& r) {
  for (auto p = r.poses.rbegin(); p != r.poses.rend(); ++p) {
    if (p->camera_from_object) return p->camera_from_object;
  }
  return std::nullopt;
}

// The largest finite value in [from, to], where it is, and the last one.
struct Extent {
  double peak = kNaN, peak_t = kNaN, last = kNaN;
};
Extent extent(const std::vector<double>& t, const std::vector<double>& v, double from, double to) {
  Extent e;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] < from || t[i] > to || !std::isfinite(v[i])) continue;
    if (!(v[i] <= e.peak)) e.peak = v[i], e.peak_t = t[i];
    e.last = v[i];
  }
  return e;
}

}  // namespace

PlotResult plot_convergence(const Recording& r, const PlotOptions& options) {
  PlotResult result{"fig7_convergence", {}, {}, {}};
  const bool has_joints = !r.joints.empty() && !r.joints.back().position.empty();
  const auto reference = options.target ? options.target : last_tracked_pose(r);
  if (!has_joints && !reference && r.servo_errors.empty()) {
    result.summary =
        "skipped: " + missing_topic(r, options.topics.joint_state, "vigor::msg::JointState") +
        " and " + missing_topic(r, options.topics.pose, "vigor::msg::TrackedPose");
    return result;
  }
  const detail::Window w = detail::time_window(r, options);
  Figure figure({1400, 1150}, "Convergence (paper Fig. 7): " + r.file.filename().string(), 3, 1);
  std::vector<std::string> parts;

  Chart& joints = figure.panel(0, 0);
  joints.title("Joint space: joint position - final position").y_label("deg").x_range(w.from, w.to);
  if (has_joints) {
    const std::vector<double>& final_q = r.joints.back().position;
    double largest = 0;
    for (std::size_t j = 0; j < final_q.size(); ++j) {
      Series s;
      s.label = j < r.joint_names.size() && !r.joint_names[j].empty()
                    ? r.joint_names[j]
                    : "joint " + std::to_string(j + 1);
      s.color = palette(j);
      for (const auto& sample : r.joints) {
        if (j >= sample.position.size()) continue;
        s.x.push_back(sample.t);
        s.y.push_back((sample.position[j] - final_q[j]) * kDegPerRad);
        if (sample.t >= w.from && sample.t <= w.to)
          largest = std::max(largest, std::abs(s.y.back()));
      }
      joints.add(std::move(s));
    }
    parts.push_back(fmt::format("{} joints x {} samples, largest offset {:.2f} deg", final_q.size(),
                                r.joints.size(), largest));
  } else {
    joints.note("no data: " +
                missing_topic(r, options.topics.joint_state, "vigor::msg::JointState"));
    parts.push_back("no joints (" +
                    missing_topic(r, options.topics.joint_state, "vigor::msg::JointState") + ")");
  }
  detail::add_robot_status(joints, r);
  if (r.statuses.empty()) {
    const std::string why = missing_topic(r, options.topics.status, "vigor::msg::RobotStatus");
    joints.note("no robot mode: " + why);
    parts.push_back("no robot mode (" + why + ")");
  }

  Chart& translation = figure.panel(1, 0);
  Chart& rotation = figure.panel(2, 0);
  translation.title("Cartesian space: translation error").y_label("mm").x_range(w.from, w.to);
  rotation.title("Cartesian space: rotation error")
      .y_label("deg")
      .x_range(w.from, w.to)
      .x_label("time since the start of the recording (s)");
  translation.log_y(options.log_error);
  rotation.log_y(options.log_error);
  // A target file beside a recording without tracked poses (the fixed-stereo cell's run folder
  // also holds the eye-in-hand one's target) has nothing to be compared with.
  const CartesianError e = reference ? cartesian_error(r, *reference) : CartesianError{};
  if (reference && !e.t.empty()) {
    const std::string against =
        options.target ? "vs taught target" + (options.target_origin.empty()
                                                   ? std::string()
                                                   : " (" + options.target_origin + ")")
                       : "vs the last tracked pose";
    translation.add(Series{"tracked pose " + against, e.t, e.mm, palette(0)});
    rotation.add(Series{"tracked pose " + against, e.t, e.deg, palette(0)});
    const Extent mm = extent(e.t, e.mm, w.from, w.to);
    const Extent deg = extent(e.t, e.deg, w.from, w.to);
    parts.push_back(
        fmt::format("tracked pose {}: peak {:.2f} mm at {:.2f} s, {:.2f} deg at {:.2f} s; "
                    "last {:.3f} mm, {:.3f} deg",
                    against, mm.peak, mm.peak_t, deg.peak, deg.peak_t, mm.last, deg.last));
  } else if (const CartesianError f = has_joints ? flange_error(r) : CartesianError{};
             !f.t.empty()) {
    const std::string what = "flange (forward kinematics) vs its final pose";
    translation.add(Series{what, f.t, f.mm, palette(0)});
    rotation.add(Series{what, f.t, f.deg, palette(0)});
    const Extent mm = extent(f.t, f.mm, w.from, w.to);
    const Extent deg = extent(f.t, f.deg, w.from, w.to);
    parts.push_back(fmt::format("{}: peak {:.2f} mm at {:.2f} s, {:.2f} deg at {:.2f} s", what,
                                mm.peak, mm.peak_t, deg.peak, deg.peak_t));
  } else {
    const std::string why = missing_topic(r, options.topics.pose, "vigor::msg::TrackedPose");
    translation.note("no tracked pose: " + why);
    parts.push_back("no tracked pose (" + why + ")");
  }
  if (!r.servo_errors.empty()) {
    std::map<std::string, std::pair<Series, Series>> by_component;
    for (const auto& s : r.servo_errors) {
      auto& [mm, deg] = by_component[s.component];
      mm.x.push_back(s.t);
      mm.y.push_back(s.error_mm);
      deg.x.push_back(s.t);
      deg.y.push_back(s.error_deg.value_or(kNaN));
    }
    std::size_t colour = 1;
    for (auto& [name, series] : by_component) {
      for (Series* s : {&series.first, &series.second}) {
        s->label = name + " error vs its target (health)";
        s->color = palette(colour);
        s->style = Style::kMarkers;
      }
      translation.add(std::move(series.first));
      rotation.add(std::move(series.second));
      ++colour;
    }
    parts.push_back(fmt::format("{} servo health reports", r.servo_errors.size()));
  }
  detail::add_robot_status(translation, r);
  detail::add_robot_status(rotation, r);

  result.file = detail::output_file(options, result.name);
  figure.save(result.file);
  result.axes = figure.axes();
  std::string summary;
  for (const auto& p : parts) summary += (summary.empty() ? "" : "; ") + p;
  result.summary = summary + detail::describe_stops(r);
  return result;
}

}  // namespace vigor::plot_tool
