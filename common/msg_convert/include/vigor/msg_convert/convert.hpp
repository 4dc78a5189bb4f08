#pragma once
// Conversions at the edge of a component: messages in, Eigen/OpenCV inside.
// Every conversion from a message validates it: a sample from outside may carry NaN or nonsense.
#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "vigor/geometry/camera_model.hpp"
#include "vigor/geometry/se3.hpp"
#include "vigor/runtime/msg_types.hpp"

namespace vigor::msg_convert {

// TrackedPose.translation/rotation <-> camera_from_object. Returns nullopt (with `why`) if the
// numbers are not finite or the quaternion is not unit length within 1e-3.
std::optional<Eigen::Isometry3d> pose_of(const msg::TrackedPose& m, std::string* why = nullptr);
void set_pose(msg::TrackedPose& m, const Eigen::Isometry3d& camera_from_object);

// VelocityScrew <-> twist (v, w). nullopt if any component is not finite.
std::optional<geometry::Vector6d> twist_of(const msg::VelocityScrew& m);
void set_twist(msg::VelocityScrew& m, const geometry::Vector6d& twist);

msg::CameraInfo to_camera_info(const geometry::CameraIntrinsics& k);
// Throws std::invalid_argument naming the field if the message is not a usable calibration.
geometry::CameraIntrinsics intrinsics_of(const msg::CameraInfo& m);

// A cv::Mat header over an image message's pixels (no copy; valid while the message lives).
// Supports mono8 (CV_8UC1), mono16 (CV_16UC1), rgb8/bgr8 (CV_8UC3). Throws std::invalid_argument
// naming the field if the sizes, step or encoding are inconsistent.
cv::Mat view_of(const msg::Image& m);
cv::Mat view_of(const msg::ImageFrame& m);
// The grey levels of an image view_of() gave: the image itself if mono8, else converted into
// `scratch` (colour to grey, 16 bits to their high byte) and that returned.
cv::Mat mono8_of(const cv::Mat& image, cv::Mat& scratch);
// Fills an image message from a Mat (copy), encoding from its type unless given.
void fill_image(msg::Image& m, const cv::Mat& image, const std::string& encoding = "");

}  // namespace vigor::msg_convert
