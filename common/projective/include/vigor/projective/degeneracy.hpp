#pragma once
// Measures, in pixels, of how far a set of image matches is from the configurations that leave
// a projective reconstruction undetermined, so that a refusal can say by how much.
#include <Eigen/Core>
#include <vector>

namespace vigor::projective {

// The rms distance of the points from their best-fitting line.
double line_residual_px(const std::vector<Eigen::Vector2d>& points);

// The rms transfer residual of the best plane homography taking left[i] onto right[i]: the
// matches' parallax against one plane (near 0: the scene points lie near one plane, or the
// cameras share a centre).
double plane_parallax_px(const std::vector<Eigen::Vector2d>& left,
                         const std::vector<Eigen::Vector2d>& right);

}  // namespace vigor::projective
