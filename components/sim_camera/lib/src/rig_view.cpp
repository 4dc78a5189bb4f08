#include "vigor/sim_camera/rig_view.hpp"

#include <stdexcept>

#include "vigor/kinematics/rx90.hpp"
#include "vigor/runtime/parameters.hpp"
#include "vigor/scene/bsp.hpp"
#include "vigor/stereo/coded_target.hpp"

#ifndef VIGOR_DEFAULT_RIG_MODEL_FILE
#define VIGOR_DEFAULT_RIG_MODEL_FILE "deploy/models/hull_block.obj"
#endif
#ifndef VIGOR_DEFAULT_PATCHES_FILE
#define VIGOR_DEFAULT_PATCHES_FILE "deploy/models/effector_patches.yaml"
#endif
#ifndef VIGOR_DEFAULT_TARGETS_FILE
#define VIGOR_DEFAULT_TARGETS_FILE "deploy/models/workpiece_targets.yaml"
#endif

namespace vigor::sim_camera {

void RigViewConfig::declare(runtime::Parameters& p) {
  cell.declare(p);
  rig.declare(p);
  p.declare("model_file", model_file, VIGOR_DEFAULT_RIG_MODEL_FILE,
            "CAD model of the part (.obj, .cao or .stl)");
  p.declare("patches_file", patches_file, VIGOR_DEFAULT_PATCHES_FILE,
            "the effector's control patches (positions in the flange frame, radius, normal)");
  p.declare("targets_file", targets_file, VIGOR_DEFAULT_TARGETS_FILE,
            "the coded targets on the part (ids, centres and normals in the part frame, radius); "
            "empty: none");
  p.declare("targets.white_albedo", target_white_albedo, 0.7,
            "albedo of a target's white print (0.7: at most 154 grey, below the patch detector's "
            "threshold)",
            runtime::Range{0, 1.2});
  p.declare("targets.black_albedo", target_black_albedo, 0.08, "albedo of a target's black print",
            runtime::Range{0, 1.2});
  p.declare("effector.patch_grey", patch_grey, 250.0, "grey level of a patch", runtime::Range{0, 255});
  p.declare("effector.plate_grey", plate_grey, 25.0,
            "grey level of the dark plate that carries the patches", runtime::Range{0, 255});
  declare_render(p);
}

RigView::RigView(kinematics::ArmModel arm, const RigViewConfig& config, scene::Model model,
                 stereo::PatchLayout patches, stereo::TargetLayout targets)
    : arm_(std::move(arm)),
      cameras_(config.rig.cameras()),
      patches_(std::move(patches)),
      targets_(std::move(targets)),
      reflections_(config.rig.reflection_points()),
      reflection_radius_(config.rig.reflection_radius),
      patch_grey_(config.patch_grey),
      plate_grey_(config.plate_grey),
      base_from_part_(config.cell.model().base_from_part(config.cell.turntable_angle)),
      manufacturing_error_(config.manufacturing_error) {
  scene::RenderOptions options = config.render_options();
  for (std::size_t i = 0; i < cameras_.size(); ++i) {
    models_.emplace_back(cameras_[i].intrinsics);
    options.seed = config.render_options().seed + 7919 * i;  // independent sensor noise
    renderers_.emplace_back(model, models_.back(), options);
  }
  for (const auto& t : targets_.targets) {
    scene::PlanarTarget p;
    p.centre = t.centre;
    p.normal = t.normal;
    p.radius = targets_.radius;
    p.code = stereo::code_of(t.id);
    p.sectors = stereo::coded_target::kSectors;
    p.ring_inner = stereo::coded_target::kGapOuter;
    p.ring_outer = stereo::coded_target::kRingOuter;
    p.backing = stereo::coded_target::kBackingOuter;
    p.white_albedo = config.target_white_albedo;
    p.black_albedo = config.target_black_albedo;
    printed_.push_back(p);
  }
}

RigView RigView::from_config(const RigViewConfig& config) {
  scene::Model model;
  try {
    model = scene::load_model(config.model_file);
  } catch (const std::exception& e) {
    throw std::runtime_error("model_file: " + std::string(e.what()));
  }
  stereo::PatchLayout patches;
  try {
    patches = stereo::load_patch_layout(config.patches_file);
  } catch (const std::exception& e) {
    throw std::runtime_error("patches_file: " + std::string(e.what()));
  }
  stereo::TargetLayout targets;
  if (!config.targets_file.empty()) {
    try {
      targets = stereo::load_target_layout(config.targets_file);
    } catch (const std::exception& e) {
      throw std::runtime_error("targets_file: " + std::string(e.what()));
    }
  }
  return RigView(kinematics::rx90_model(), config, std::move(model), std::move(patches),
                 std::move(targets));
}

std::vector<std::optional<Eigen::Vector2d>> RigView::target_pixels(std::size_t i) const {
  const Eigen::Isometry3d camera_from_part =
      cameras_[i].base_from_camera.inverse() * base_from_part_;
  const Eigen::Vector3d eye = camera_from_part.inverse().translation();
  const scene::Model& model = renderers_[i].rendered_model();
  // Points of the target lifted off its face (by more than the faces' manufacturing shift), so
  // that the face itself does not count as hiding them.
  const double lift = 1e-3 + manufacturing_error_;
  std::vector<std::optional<Eigen::Vector2d>> out(targets_.size());
  for (std::size_t k = 0; k < targets_.size(); ++k) {
    const auto& t = targets_.targets[k];
    if (t.normal.dot((eye - t.centre).normalized()) < std::cos(80.0 * M_PI / 180)) continue;
    const Eigen::Vector3d u = t.normal.unitOrthogonal(), v = t.normal.cross(u);
    const double reach = stereo::coded_target::kBackingOuter * targets_.radius;
    bool hidden = scene::segment_crosses_model(model, eye, t.centre + lift * t.normal);
    for (int j = 0; j < 16 && !hidden; ++j) {
      const double a = 2 * M_PI * j / 16;
      const Eigen::Vector3d rim = t.centre + reach * (std::cos(a) * u + std::sin(a) * v);
      hidden = scene::segment_crosses_model(model, eye, rim + lift * t.normal);
    }
    if (hidden) continue;
    Eigen::Vector2d px;
    if (models_[i].project(camera_from_part * t.centre, px)) out[k] = px;
  }
  return out;
}

bool RigView::faces(std::size_t camera, const Eigen::Isometry3d& base_from_flange,
                    std::size_t patch) const {
  const Eigen::Vector3d centre = base_from_flange * patches_.positions[patch];
  const Eigen::Vector3d normal = base_from_flange.linear() * patches_.normal;
  const Eigen::Vector3d to_camera = cameras_[camera].base_from_camera.translation() - centre;
  // Seen at more than about 80 degrees off its normal a flat patch is a sliver: not drawn.
  return normal.dot(to_camera.normalized()) > 0.17;
}

std::vector<std::optional<Eigen::Vector2d>> RigView::patch_pixels(
    std::size_t i, const kinematics::JointVector& q) const {
  const Eigen::Isometry3d base_from_flange = arm_.base_from_flange(q);
  const Eigen::Isometry3d camera_from_base = cameras_[i].base_from_camera.inverse();
  std::vector<std::optional<Eigen::Vector2d>> out(patches_.size());
  for (std::size_t k = 0; k < patches_.size(); ++k) {
    if (!faces(i, base_from_flange, k)) continue;
    Eigen::Vector2d px;
    if (models_[i].project(camera_from_base * base_from_flange * patches_.positions[k], px)) {
      out[k] = px;
    }
  }
  return out;
}

cv::Mat RigView::render(std::size_t i, const kinematics::JointVector& q,
                        const std::set<std::uint32_t>& hidden) {
  const Eigen::Isometry3d base_from_flange = arm_.base_from_flange(q);
  const Eigen::Isometry3d camera_from_base = cameras_[i].base_from_camera.inverse();
  std::vector<scene::BrightDisk> disks;
  for (const auto& glint : reflections_) {
    disks.push_back({camera_from_base * glint, reflection_radius_, 255});
  }
  // The plate: a dark disk around the patches, behind them (drawn first).
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& p : patches_.positions) centre += p;
  centre /= static_cast<double>(patches_.size());
  double reach = 0;
  for (const auto& p : patches_.positions) reach = std::max(reach, (p - centre).norm());
  bool any_facing = false;
  for (std::size_t k = 0; k < patches_.size(); ++k) any_facing |= faces(i, base_from_flange, k);
  if (any_facing) {
    disks.push_back({camera_from_base * base_from_flange * centre, reach + 3 * patches_.radius,
                     plate_grey_});
  }
  for (std::size_t k = 0; k < patches_.size(); ++k) {
    if (hidden.count(stereo::PatchLayout::id_of(k)) || !faces(i, base_from_flange, k)) continue;
    disks.push_back({camera_from_base * base_from_flange * patches_.positions[k], patches_.radius,
                     patch_grey_});
  }
  return renderers_[i].render(camera_from_base * base_from_part_, disks, printed_).image;
}

}  // namespace vigor::sim_camera
