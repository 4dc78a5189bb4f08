#pragma once
// Ideal pixels: a detected pixel with the lens distortion removed and put back through K, so
// that the pinhole of the paper's eqs. 1-4 holds (what the servo law and the projective
// reconstruction need), and the way back to what a detector would report.
#include <Eigen/Core>

#include "vigor/geometry/camera_model.hpp"

namespace vigor::stereo {

Eigen::Vector2d ideal_pixel(const geometry::CameraModel& model, const Eigen::Vector2d& detected);
// false when the ideal pixel has no distorted image (far outside the lens' valid field).
bool detected_pixel(const geometry::CameraModel& model, const Eigen::Vector2d& ideal,
                    Eigen::Vector2d& detected);

}  // namespace vigor::stereo
