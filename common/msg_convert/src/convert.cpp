#include "vigor/msg_convert/convert.hpp"

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <cstring>
#include <stdexcept>

namespace vigor::msg_convert {

std::optional<Eigen::Isometry3d> pose_of(const msg::TrackedPose& m, std::string* why) {
  const auto& t = m.translation();
  const auto& q = m.rotation();
  for (double v : t) {
    if (!std::isfinite(v)) {
      if (why) *why = "translation is not finite";
      return std::nullopt;
    }
  }
  for (double v : q) {
    if (!std::isfinite(v)) {
      if (why) *why = "rotation is not finite";
      return std::nullopt;
    }
  }
  const Eigen::Quaterniond quat(q[3], q[0], q[1], q[2]);
  if (std::abs(quat.norm() - 1.0) > 1e-3) {
    if (why) *why = "rotation quaternion is not unit length";
    return std::nullopt;
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = quat.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return T;
}

void set_pose(msg::TrackedPose& m, const Eigen::Isometry3d& camera_from_object) {
  const Eigen::Quaterniond q(camera_from_object.linear());
  const Eigen::Vector3d& t = camera_from_object.translation();
  m.translation({t.x(), t.y(), t.z()});
  m.rotation({q.x(), q.y(), q.z(), q.w()});
}

std::optional<geometry::Vector6d> twist_of(const msg::VelocityScrew& m) {
  geometry::Vector6d xi;
  xi << m.linear()[0], m.linear()[1], m.linear()[2], m.angular()[0], m.angular()[1],
      m.angular()[2];
  if (!xi.allFinite()) return std::nullopt;
  return xi;
}

void set_twist(msg::VelocityScrew& m, const geometry::Vector6d& twist) {
  m.linear({twist(0), twist(1), twist(2)});
  m.angular({twist(3), twist(4), twist(5)});
}

msg::CameraInfo to_camera_info(const geometry::CameraIntrinsics& k) {
  msg::CameraInfo m;
  m.width(static_cast<uint32_t>(k.width));
  m.height(static_cast<uint32_t>(k.height));
  m.distortion_model(geometry::to_string(k.distortion_model));
  m.d(k.distortion);
  m.k({k.fx, k.skew, k.cx, 0, k.fy, k.cy, 0, 0, 1});
  m.r({1, 0, 0, 0, 1, 0, 0, 0, 1});
  m.p({k.fx, k.skew, k.cx, 0, 0, k.fy, k.cy, 0, 0, 0, 1, 0});
  m.binning_x(1);
  m.binning_y(1);
  return m;
}

geometry::CameraIntrinsics intrinsics_of(const msg::CameraInfo& m) {
  geometry::CameraIntrinsics k;
  k.width = static_cast<int>(m.width());
  k.height = static_cast<int>(m.height());
  k.fx = m.k()[0];
  k.skew = m.k()[1];
  k.cx = m.k()[2];
  k.fy = m.k()[4];
  k.cy = m.k()[5];
  const std::string model = m.distortion_model().to_string();
  if (model == "none" || model.empty()) {
    k.distortion_model = geometry::DistortionModel::kNone;
  } else if (model == "plumb_bob") {
    k.distortion_model = geometry::DistortionModel::kPlumbBob;
  } else if (model == "rational_polynomial") {
    k.distortion_model = geometry::DistortionModel::kRationalPolynomial;
  } else if (model == "equidistant") {
    k.distortion_model = geometry::DistortionModel::kEquidistant;
  } else {
    throw std::invalid_argument("CameraInfo.distortion_model: unknown model '" + model + "'");
  }
  k.distortion = m.d();
  // CameraModel's constructor checks sizes, focal lengths and finiteness.
  try {
    geometry::CameraModel check(k);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("CameraInfo: ") + e.what());
  }
  return k;
}

namespace {

int cv_type_of(const std::string& encoding, size_t& bytes_per_pixel) {
  if (encoding == "mono8" || encoding.rfind("bayer_", 0) == 0) {
    bytes_per_pixel = 1;
    if (encoding.size() > 7 && encoding.substr(encoding.size() - 2) == "16") {
      bytes_per_pixel = 2;
      return CV_16UC1;
    }
    return CV_8UC1;
  }
  if (encoding == "mono16") {
    bytes_per_pixel = 2;
    return CV_16UC1;
  }
  if (encoding == "rgb8" || encoding == "bgr8") {
    bytes_per_pixel = 3;
    return CV_8UC3;
  }
  throw std::invalid_argument("Image.encoding: unsupported '" + encoding + "'");
}

cv::Mat view(uint32_t width, uint32_t height, uint32_t step, const std::string& encoding,
             const uint8_t* data, size_t size) {
  size_t bpp = 0;
  const int type = cv_type_of(encoding, bpp);
  if (width == 0 || height == 0) throw std::invalid_argument("Image: width or height is 0");
  if (step < width * bpp) {
    throw std::invalid_argument("Image.step: " + std::to_string(step) + " is less than width * " +
                                std::to_string(bpp));
  }
  if (size < static_cast<size_t>(step) * height) {
    throw std::invalid_argument("Image.data: " + std::to_string(size) + " bytes, expected " +
                                std::to_string(static_cast<size_t>(step) * height));
  }
  return cv::Mat(static_cast<int>(height), static_cast<int>(width), type,
                 const_cast<uint8_t*>(data), step);
}

std::string encoding_of(const cv::Mat& image, const std::string& encoding) {
  if (!encoding.empty()) return encoding;
  switch (image.type()) {
    case CV_8UC1:
      return "mono8";
    case CV_16UC1:
      return "mono16";
    case CV_8UC3:
      return "bgr8";
  }
  throw std::invalid_argument("fill_image: unsupported cv::Mat type " + std::to_string(image.type()));
}

}  // namespace

cv::Mat view_of(const msg::Image& m) {
  return view(m.width(), m.height(), m.step(), m.encoding().to_string(), m.data().data(),
              m.data().size());
}

cv::Mat mono8_of(const cv::Mat& image, cv::Mat& scratch) {
  if (image.type() == CV_8UC3) {
    cv::cvtColor(image, scratch, cv::COLOR_RGB2GRAY);
    return scratch;
  }
  if (image.type() == CV_16UC1) {
    image.convertTo(scratch, CV_8U, 1.0 / 256);
    return scratch;
  }
  return image;
}

cv::Mat view_of(const msg::ImageFrame& m) {
  const std::string encoding(m.encoding().data(), strnlen(m.encoding().data(), m.encoding().size()));
  const size_t size = std::min<size_t>(m.data_size(), m.data().size());
  return view(m.width(), m.height(), m.step(), encoding, m.data().data(), size);
}

void fill_image(msg::Image& m, const cv::Mat& image, const std::string& encoding) {
  m.encoding(encoding_of(image, encoding));
  m.width(static_cast<uint32_t>(image.cols));
  m.height(static_cast<uint32_t>(image.rows));
  const size_t row = image.cols * image.elemSize();
  m.step(static_cast<uint32_t>(row));
  m.data().resize(row * image.rows);
  for (int r = 0; r < image.rows; ++r) std::memcpy(m.data().data() + r * row, image.ptr(r), row);
}

}  // namespace vigor::msg_convert
