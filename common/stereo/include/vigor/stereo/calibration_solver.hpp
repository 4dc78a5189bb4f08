#pragma once
// One fixed camera's intrinsics and pose in the robot base frame from the control patches shown
// by the robot at a set of poses: each patch's position in the base frame comes from the
// forward kinematics (what the controller reports) and the patch layout, its pixel from the
// detector. The points fill a volume, not a plane, so one "view" suffices: a linear estimate of
// the 3x4 projection (normalised DLT, Hartley & Zisserman §7.1) decomposed into K, R, t seeds
// cv::calibrateCamera (CALIB_USE_INTRINSIC_GUESS), which refines everything by
// Levenberg-Marquardt and reports standard deviations.
//
// The patches cover only the part of the image where the robot works, which says little about
// the lens's distortion: by default only k1 is estimated (k2, k3 and the tangential terms stay
// 0; with k2 free the solve put k2 = -0.35 on a lens without distortion). A lens with strong
// distortion is better calibrated first with a chessboard (vigor calibrate-camera).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "vigor/stereo/rig_calibration.hpp"

namespace vigor::stereo {

struct PatchCorrespondence {
  Eigen::Vector3d point_in_base;
  Eigen::Vector2d pixel;
  int sighting = -1;  // the image (pose) it was seen in: a mis-identification spoils them all
};

// Throws std::invalid_argument with fewer than 12 correspondences or points that do not fill a
// volume (all within 1 % of a plane of their spread), std::runtime_error if the solve fails.
enum class DistortionFit { kNone, kK1, kK1K2 };

CameraCalibration calibrate_fixed_camera(const std::string& name, int width, int height,
                                         const std::vector<PatchCorrespondence>& correspondences,
                                         DistortionFit distortion = DistortionFit::kK1);

}  // namespace vigor::stereo
