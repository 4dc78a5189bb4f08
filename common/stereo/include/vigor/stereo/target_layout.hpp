#pragma once
// The coded targets stuck to the workpiece (coded_target.hpp), as a model file gives them
// (deploy/models/workpiece_targets.yaml): one radius, and per target its id, its centre in the
// part frame and the outward normal of the face it is on.
//
//   radius: 0.008                 # m, r: the centre disk's radius
//   targets:
//     - {id: 0, centre: [0.09, 0.25, 0.13], normal: [0.88, 0, 0.48]}
//     - ...
//
// The identity of a target is read from the image (its code), never from this file: the file
// says where each id is on the part.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace vigor::stereo {

struct WorkpieceTarget {
  int id = 0;                                         // index into valid_codes()
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();   // part frame, m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, part frame: the side it is seen from
};

struct TargetLayout {
  double radius = 0.008;  // m, the centre disk's; the whole target is coded_target::kBackingOuter r
  std::vector<WorkpieceTarget> targets;

  std::size_t size() const { return targets.size(); }
  // nullptr if no target has this id.
  const WorkpieceTarget* find(int id) const;
};

// Throws std::runtime_error "<file>:<line>: <key>: <what>" on the first problem: a missing or
// unknown key, no targets, an id that is no valid code, the same id twice, a centre that is not
// finite, a zero normal, two targets that overlap (centres closer than 2 x 3.5 r).
TargetLayout load_target_layout(const std::string& path);
// The checks of load_target_layout on a layout built in code ("" when it is usable); `targets[i]`
// names the offending entry by its index in the list.
std::string target_layout_problem(const TargetLayout& layout);

}  // namespace vigor::stereo
