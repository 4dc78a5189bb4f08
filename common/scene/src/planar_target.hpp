#pragma once
// Coded targets printed on the model (PlanarTarget): which face each is on, and its printed
// pieces (backing, centre disk, bright sectors) as convex polygons in the pinhole image.

#include <Eigen/Geometry>
#include <optional>
#include <vector>
#include <vigor/scene/model.hpp>
#include <vigor/scene/renderer.hpp>

#include "canvas.hpp"

namespace vigor::scene::detail {

// In drawing order: the dark backing, the bright disk, the bright sectors' pieces.
struct ProjectedTarget {
  std::vector<std::vector<Eigen::Vector2d>> pieces;  // convex, pinhole pixels
  std::vector<double> greys;
};

// The face the target is printed on, or -1: the face's plane within `tolerance` (m) of the
// centre, its normal within 2 deg of the target's, the centre inside one of its convex parts.
int face_of_target(const Model& model, const PlanarTarget& target, double tolerance);

// nullopt if the target faces away from the eye or reaches behind the near plane.
std::optional<ProjectedTarget> project_target(const PlanarTarget& target,
                                              const Eigen::Isometry3d& camera_from_object,
                                              const PinholeView& pinhole, double white_grey,
                                              double black_grey);

// Fills the pieces, each clipped to `window` (a convex polygon, pinhole pixels) if given.
void draw_target(ImagePipeline& pipeline, const ProjectedTarget& target,
                 const std::vector<Eigen::Vector2d>* window = nullptr);

}  // namespace vigor::scene::detail
