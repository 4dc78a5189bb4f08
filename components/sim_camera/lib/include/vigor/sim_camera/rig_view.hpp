#pragma once
// What the fixed stereo rig of the simulated cell sees (paper §3): each camera, fixed in the
// base frame (cell::StereoRigParameters, the truth), renders the part where the cell model puts
// it, and the effector where the forward kinematics put the flange: a dark plate carrying the
// bright control patches of the layout file, and the specular glints on the part that are not
// patches. A patch faces one way (the layout's normal): turned away from a camera, or hidden on
// purpose (an occluding cable, `hidden`), it is not drawn. The coded targets of the workpiece's
// target layout (stereo::TargetLayout) are printed on the part and move with it.
//
// Not thread-safe (the renderers keep scratch state): one per thread.
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "vigor/cell/cell_model.hpp"
#include "vigor/cell/cell_model_parameters.hpp"
#include "vigor/cell/stereo_rig.hpp"
#include "vigor/kinematics/arm_model.hpp"
#include "vigor/scene/model.hpp"
#include "vigor/scene/renderer.hpp"
#include "vigor/sim_camera/render_config.hpp"
#include "vigor/stereo/patch_layout.hpp"
#include "vigor/stereo/target_layout.hpp"

namespace vigor::runtime {
class Parameters;
}

namespace vigor::sim_camera {

struct RigViewConfig : RenderConfig {
  cell::CellModelParameters cell;  // where the part is (the turntable, if any, stays at its angle)
  cell::StereoRigParameters rig;
  std::string model_file, patches_file, targets_file;  // targets_file "": no coded targets
  double patch_grey = 250, plate_grey = 25;
  double target_white_albedo = 0.7, target_black_albedo = 0.08;

  // Keys cell.*, rig.*, model_file, patches_file, targets_file, effector.*, targets.*, render.*;
  // defaults applied at once.
  void declare(runtime::Parameters& p);
};

class RigView {
 public:
  RigView(kinematics::ArmModel arm, const RigViewConfig& config, scene::Model model,
          stereo::PatchLayout patches, stereo::TargetLayout targets = {});
  // Throws std::runtime_error naming the file if the model, the patch layout or the target
  // layout cannot be read.
  static RigView from_config(const RigViewConfig& config);

  std::size_t camera_count() const { return cameras_.size(); }
  const cell::RigCamera& camera(std::size_t i) const { return cameras_[i]; }
  std::vector<std::string> camera_names() const {
    std::vector<std::string> names;
    for (const auto& c : cameras_) names.push_back(c.name);
    return names;
  }
  const stereo::PatchLayout& patches() const { return patches_; }
  const stereo::TargetLayout& targets() const { return targets_; }

  // Where the part (and the targets on it) is; the cell model's placement at the start. Moving
  // it moves the workpiece, as between teaching and a later job.
  const Eigen::Isometry3d& base_from_part() const { return base_from_part_; }
  void set_base_from_part(const Eigen::Isometry3d& base_from_part) {
    base_from_part_ = base_from_part;
  }
  // Where camera i truly is: moving it re-points the rig (or one camera of it) after its
  // calibration, as a bumped stand or a re-aimed camera would.
  void set_base_from_camera(std::size_t i, const Eigen::Isometry3d& base_from_camera) {
    cameras_[i].base_from_camera = base_from_camera;
  }

  // The truth, for tests and experiments (never for a detector): the image of each target's
  // centre in camera i, in layout order; nullopt unless the whole target faces the camera
  // (within 80 deg) and no face of the part hides any of it.
  std::vector<std::optional<Eigen::Vector2d>> target_pixels(std::size_t i) const;

  // The true image of each patch's centre in camera i (nullopt: facing away or behind).
  std::vector<std::optional<Eigen::Vector2d>> patch_pixels(std::size_t i,
                                                           const kinematics::JointVector& q) const;
  // CV_8UC1 of camera i's size; patches whose id is in `hidden` are not drawn.
  cv::Mat render(std::size_t i, const kinematics::JointVector& q,
                 const std::set<std::uint32_t>& hidden = {});

 private:
  bool faces(std::size_t camera, const Eigen::Isometry3d& base_from_flange,
             std::size_t patch) const;

  kinematics::ArmModel arm_;
  std::vector<cell::RigCamera> cameras_;
  std::vector<geometry::CameraModel> models_;
  std::vector<scene::SceneRenderer> renderers_;
  stereo::PatchLayout patches_;
  stereo::TargetLayout targets_;
  std::vector<scene::PlanarTarget> printed_;  // targets_ as drawn, part frame
  std::vector<Eigen::Vector3d> reflections_;
  double reflection_radius_, patch_grey_, plate_grey_;
  Eigen::Isometry3d base_from_part_;
  double manufacturing_error_;  // m, render.manufacturing_error
};

}  // namespace vigor::sim_camera
