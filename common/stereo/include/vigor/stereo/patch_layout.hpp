#pragma once
// The effector's control patches (paper §3: "four highly reflective control patches"), as the
// drawing of the effector gives them: positions in the flange frame, one radius, the direction
// they face. Read from a model file (deploy/models/effector_patches.yaml):
//
//   patches:
//     positions: [x1, y1, z1, x2, y2, z2, ...]   # m, flange frame; patch id i+1 is triple i
//     radius: 0.008                               # m
//     normal: [-1, 0, 0]                          # flange frame: the side they are seen from
//
// The patches look alike; their identity comes from the layout, which must therefore have no
// symmetry: every pairwise distance differs from every other by more than `min_distance_gap`.
#include <Eigen/Core>
#include <string>
#include <vector>

namespace vigor::stereo {

struct PatchLayout {
  std::vector<Eigen::Vector3d> positions;  // flange frame, m; id = index + 1
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, flange frame
  double radius = 0.008;                              // m

  std::size_t size() const { return positions.size(); }
  static std::uint32_t id_of(std::size_t index) { return static_cast<std::uint32_t>(index + 1); }
};

// Throws std::runtime_error naming the file and the key (and line) of the first problem: fewer
// than 4 patches, not a multiple of 3 numbers, a NaN, overlapping patches, a symmetric layout
// (two pairwise distances within 5 mm: the identity would be ambiguous), a zero normal.
PatchLayout load_patch_layout(const std::string& path);
// The checks of load_patch_layout on a layout built in code; "" when it is usable.
std::string layout_problem(const PatchLayout& layout);

}  // namespace vigor::stereo
