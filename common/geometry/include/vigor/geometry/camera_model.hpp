#pragma once
// The pinhole camera of the paper's eqs. 1-4 (K with skew) followed, as in OpenCV, by a lens
// distortion applied to the normalised coordinates (x, y) = (X/Z, Y/Z):
//
//   (x, y) --distortion--> (xd, yd),   u = fx xd + skew yd + cx,   v = fy yd + cy.
//
// Models (coefficients in OpenCV's order):
//   kPlumbBob            k1 k2 p1 p2 k3           (cv::projectPoints, 5 coefficients)
//   kRationalPolynomial  k1 k2 p1 p2 k3 k4 k5 k6  (cv::projectPoints with CALIB_RATIONAL_MODEL)
//   kEquidistant         k1 k2 k3 k4              (cv::fisheye; theta_d = theta (1 + k1 theta^2 ..))
// With skew = fx * alpha this matches cv::fisheye's alpha; cv::projectPoints has no skew.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace vigor::geometry {

enum class DistortionModel { kNone, kPlumbBob, kRationalPolynomial, kEquidistant };

// Names as in ROS camera_info: "none", "plumb_bob", "rational_polynomial", "equidistant".
std::string to_string(DistortionModel model);
// Number of coefficients the model takes (0, 5, 8, 4).
int coefficient_count(DistortionModel model);

struct CameraIntrinsics {
  int width = 640, height = 480;
  double fx = 800, fy = 800, skew = 0, cx = 319.5, cy = 239.5;  // K of eq. 1
  DistortionModel distortion_model = DistortionModel::kNone;
  std::vector<double> distortion;  // OpenCV order (k1 k2 p1 p2 k3 [k4 k5 k6]) or (k1 k2 k3 k4)
                                   // for equidistant; missing trailing entries count as 0
  Eigen::Matrix3d K() const;
};

class CameraModel {
 public:
  // Throws std::invalid_argument if the size or focal lengths are not positive, a number is not
  // finite, or there are more coefficients than the model takes.
  explicit CameraModel(CameraIntrinsics intrinsics);
  const CameraIntrinsics& intrinsics() const { return intrinsics_; }

  // eqs. 3-4 (+ distortion): pixel of a point in camera coordinates; false if behind the camera
  // (z <= 0) or if the result is not finite.
  bool project(const Eigen::Vector3d& p_camera, Eigen::Vector2d& pixel) const;
  // Also d(pixel)/d(p_camera), 2x3, analytic (distortion included).
  bool project_with_jacobian(const Eigen::Vector3d& p_camera, Eigen::Vector2d& pixel,
                             Eigen::Matrix<double, 2, 3>& J) const;
  // The unit-z ray (x, y, 1) whose projection is `pixel` (distortion inverted by Newton's method).
  Eigen::Vector3d unproject(const Eigen::Vector2d& pixel) const;
  // Pixel centres are at integer coordinates: inside means [margin, size - 1 - margin].
  bool in_image(const Eigen::Vector2d& pixel, double margin = 0) const;

 private:
  CameraIntrinsics intrinsics_;
  double coefficients_[8] = {0, 0, 0, 0, 0, 0, 0, 0};
};

// A camera file, its format told by the content (docs/deployment.md, "Camera files"):
//  - ROS camera_info YAML: image_width, image_height, camera_matrix{rows,cols,data},
//    distortion_model, distortion_coefficients{rows,cols,data}, and, optional for a monocular
//    camera, rectification_matrix (absent: I) and projection_matrix (absent: [K | 0]); both are
//    checked for shape when present. Errors "<file>:<line>: <key>: expected ..., got ...".
//  - cv::FileStorage YAML ("%YAML:1.0"), XML or JSON as OpenCV's calibration samples and
//    opencv_interactive-calibration write it: camera_matrix (or cameraMatrix, K),
//    distortion_coefficients (or distCoeffs, dist_coeffs, D) as opencv-matrix, image_width and
//    image_height (or cameraResolution [w, h]); the model from distortion_model, fisheye_model or
//    the coefficient count (5, 8; 12 and 14 with the extra entries zero). Other keys are ignored.
//    Errors "<file>: <key>: expected ..., got ...".
// Both refuse a non-finite number, fx or fy <= 0, a K whose last row is not (0 0 1), a principal
// point more than half an image outside it, a size <= 0, coefficients that do not fit the model.
CameraIntrinsics load_camera_info_yaml(const std::string& path);
// Writes the same format (rectification = I, projection = [K | 0]). Throws if it cannot write.
void save_camera_info_yaml(const std::string& path, const CameraIntrinsics& k,
                           const std::string& camera_name);

}  // namespace vigor::geometry
