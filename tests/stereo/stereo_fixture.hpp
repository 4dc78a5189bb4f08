#pragma once
// The default simulated rig of deploy/ (the committed defaults), for the stereo tests.
#include <string>

#include "vigor/kinematics/rx90.hpp"
#include "vigor/runtime/parameters.hpp"
#include "vigor/sim_camera/rig_view.hpp"
#include "vigor/stereo/patch_layout.hpp"

namespace vigor::stereo::testing {

inline std::string source_path(const std::string& relative) {
  return std::string(VIGOR_SOURCE_DIR) + "/" + relative;
}

// The committed fixed-stereo cell (deploy/config/fixed-stereo-cell.yaml): the rig, the hull
// block where the cell puts it, its coded targets, the effector's patches.
inline sim_camera::RigViewConfig rig_config(std::initializer_list<const char*> overrides = {}) {
  sim_camera::RigViewConfig c;
  runtime::Parameters p("test");
  c.declare(p);
  p.load_file(source_path("deploy/config/fixed-stereo-cell.yaml"));
  p.set_override(("model_file=" + source_path("deploy/models/hull_block.obj")).c_str());
  p.set_override(("patches_file=" + source_path("deploy/models/effector_patches.yaml")).c_str());
  p.set_override(("targets_file=" + source_path("deploy/models/workpiece_targets.yaml")).c_str());
  for (const char* o : overrides) p.set_override(o);
  return c;
}

inline PatchLayout default_layout() {
  return load_patch_layout(source_path("deploy/models/effector_patches.yaml"));
}

// The ready pose moved a little, so that the effector is not in a special position.
inline kinematics::JointVector working_pose() {
  kinematics::JointVector q = kinematics::rx90_ready_joints();
  q(0) += 0.05;
  q(1) += 0.03;
  q(4) -= 0.04;
  return q;
}

}  // namespace vigor::stereo::testing
