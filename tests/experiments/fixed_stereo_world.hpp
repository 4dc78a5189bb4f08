#pragma once
// What the fixed-stereo experiments share: the seed they take, and the cell's world (the rig,
// the workpiece and its targets, the effector's patches) as the committed files give it.
#include <string>
#include <vector>

#include "experiment_registry.hpp"
#include "vigor/sim_camera/rig_view.hpp"

namespace vigor::experiments {

// --set seed=N (or --seed N): the sensor noise, and whatever the experiment draws at random.
unsigned seed_of(const ExperimentOptions& o);

// deploy/config/fixed-stereo-cell.yaml with the committed model files, render.seed from
// seed_of(o) and render.noise_sigma from o's noise_sigma, then `overrides` ("key=value").
sim_camera::RigViewConfig fixed_stereo_world(const ExperimentOptions& o,
                                             const std::vector<std::string>& overrides = {});

}  // namespace vigor::experiments
