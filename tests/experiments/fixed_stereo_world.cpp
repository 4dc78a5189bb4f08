#include "fixed_stereo_world.hpp"

#include "scenes.hpp"
#include "vigor/runtime/parameters.hpp"

namespace vigor::experiments {

unsigned seed_of(const ExperimentOptions& o) {
  const double s = o.parameter("seed");
  return s > 0 ? static_cast<unsigned>(s) : o.seed;
}

sim_camera::RigViewConfig fixed_stereo_world(const ExperimentOptions& o,
                                             const std::vector<std::string>& overrides) {
  sim_camera::RigViewConfig c;
  runtime::Parameters p("fixed stereo experiment");
  c.declare(p);
  p.load_file(source_path("deploy/config/fixed-stereo-cell.yaml"));
  std::vector<std::string> sets = {
      "model_file=" + source_path("deploy/models/hull_block.obj"),
      "patches_file=" + source_path("deploy/models/effector_patches.yaml"),
      "targets_file=" + source_path("deploy/models/workpiece_targets.yaml"),
      "render.seed=" + std::to_string(seed_of(o)),
      "render.noise_sigma=" + std::to_string(o.parameter("noise_sigma"))};
  sets.insert(sets.end(), overrides.begin(), overrides.end());
  for (const auto& s : sets) p.set_override(s.c_str());
  return c;
}

}  // namespace vigor::experiments
