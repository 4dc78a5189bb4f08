#include "canvas.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <opencv2/imgproc.hpp>

namespace vigor::scene::detail {
namespace {

constexpr int kShift = 8;                    // fillPoly fixed-point bits
constexpr double kShiftScale = 1 << kShift;
constexpr int kMaxPinholeScale = 3;          // the pinhole view is at most this many camera sizes

// Where canvas pixel (row, col) samples the image: a fixed pseudo-random point of its own cell,
// offsets in [-0.5, 0.5). Sampling every pixel at its centre would quantise edge positions to
// whole canvas pixels (a third of an image pixel at supersampling 3): the image would not change
// while the pose moves by less than that, a dead zone a tracker settles anywhere in (0.3 mm at the
// eye-in-hand cell's view). Jittered samples make the area average unbiased at every sub-pixel
// position, as a real sensor's integration is; a fixed pattern keeps frames deterministic and
// samples common to two polygons that share an edge.
cv::Point2d sample_offset(int row, int col) {
  auto x = static_cast<std::uint32_t>(row) * 0x9E3779B1u ^ static_cast<std::uint32_t>(col) * 0x85EBCA77u;
  x ^= x >> 16;
  x *= 0x7FEB352Du;
  x ^= x >> 15;
  x *= 0x846CA68Bu;
  x ^= x >> 16;
  constexpr double kScale = 1.0 / 65536.0;
  return {(x & 0xFFFFu) * kScale - 0.5, (x >> 16) * kScale - 0.5};
}

// x of the polygon's left and right boundary at height y (convex polygon); false if the line
// y misses it.
bool span_at(const std::vector<cv::Point2d>& points, double y, double& x_left, double& x_right) {
  x_left = 1e300;
  x_right = -1e300;
  const size_t count = points.size();
  for (size_t i = 0; i < count; ++i) {
    const cv::Point2d& p = points[i];
    const cv::Point2d& q = points[(i + 1) % count];
    if ((p.y > y && q.y > y) || (p.y < y && q.y < y)) continue;
    if (p.y == q.y) {
      x_left = std::min({x_left, p.x, q.x});
      x_right = std::max({x_right, p.x, q.x});
      continue;
    }
    const double x = p.x + (y - p.y) * (q.x - p.x) / (q.y - p.y);
    x_left = std::min(x_left, x);
    x_right = std::max(x_right, x);
  }
  return x_left <= x_right;
}

// Fills the canvas pixels whose sample point (sample_offset) lies inside a convex polygon (on
// the boundary counts as inside). Per row, pixels that are inside wherever their sample falls
// are filled at once; only the few near the boundary are tested.
void fill_convex_jittered(cv::Mat& canvas, const std::vector<cv::Point2d>& points, cv::Vec2b value) {
  const size_t count = points.size();
  double area2 = 0, y_min = 1e300, y_max = -1e300;
  for (size_t i = 0; i < count; ++i) {
    const cv::Point2d& p = points[i];
    const cv::Point2d& q = points[(i + 1) % count];
    area2 += p.x * q.y - q.x * p.y;
    y_min = std::min(y_min, p.y);
    y_max = std::max(y_max, p.y);
  }
  if (area2 == 0) return;  // covers no area, hence no sample
  const double orientation = area2 > 0 ? 1 : -1;
  auto inside = [&](double x, double y) {
    for (size_t i = 0; i < count; ++i) {
      const cv::Point2d& p = points[i];
      const cv::Point2d& q = points[(i + 1) % count];
      if (orientation * ((q.x - p.x) * (y - p.y) - (q.y - p.y) * (x - p.x)) < 0) return false;
    }
    return true;
  };
  // Bounds as ints, clamped first: a polygon can reach far outside the canvas.
  auto first = [](double v, int size) { return static_cast<int>(std::ceil(std::clamp(v, -1.0, size + 1.0))); };
  auto last = [](double v, int size) { return static_cast<int>(std::floor(std::clamp(v, -1.0, size + 1.0))); };
  const int row_begin = std::max(0, first(y_min - 0.5, canvas.rows));
  const int row_end = std::min(canvas.rows - 1, last(y_max + 0.5, canvas.rows));
  for (int row = row_begin; row <= row_end; ++row) {
    const double top = row - 0.5, bottom = row + 0.5;
    // Where a sample of this row can be inside: the polygon clipped to the row's strip.
    double outer_left = 1e300, outer_right = -1e300;
    for (size_t i = 0; i < count; ++i) {
      const cv::Point2d& p = points[i];
      const cv::Point2d& q = points[(i + 1) % count];
      const double lo = std::max(top, std::min(p.y, q.y)), hi = std::min(bottom, std::max(p.y, q.y));
      if (lo > hi) continue;
      if (p.y == q.y) {
        outer_left = std::min({outer_left, p.x, q.x});
        outer_right = std::max({outer_right, p.x, q.x});
        continue;
      }
      for (const double y : {lo, hi}) {
        const double x = p.x + (y - p.y) * (q.x - p.x) / (q.y - p.y);
        outer_left = std::min(outer_left, x);
        outer_right = std::max(outer_right, x);
      }
    }
    if (outer_left > outer_right) continue;
    // Where every sample of this row is inside: the left boundary is convex in y, the right
    // one concave, so their worst values over the strip are at its ends.
    const int col_begin = std::max(0, first(outer_left - 0.5, canvas.cols));
    const int col_end = std::min(canvas.cols - 1, last(outer_right + 0.5, canvas.cols));
    int full_begin = col_end + 1, full_end = col_end;  // none unless the strip is inside
    double l0, r0, l1, r1;
    if (y_min <= top && y_max >= bottom && span_at(points, top, l0, r0) && span_at(points, bottom, l1, r1)) {
      full_begin = std::max(col_begin, first(std::max(l0, l1) + 0.5, canvas.cols));
      full_end = std::min(col_end, last(std::min(r0, r1) - 0.5, canvas.cols));
    }
    auto* pixels = canvas.ptr<cv::Vec2b>(row);
    auto test = [&](int col) {
      const cv::Point2d o = sample_offset(row, col);
      if (inside(col + o.x, row + o.y)) pixels[col] = value;
    };
    if (full_begin > full_end) {
      for (int col = col_begin; col <= col_end; ++col) test(col);
      continue;
    }
    for (int col = col_begin; col < full_begin; ++col) test(col);
    std::fill(pixels + full_begin, pixels + full_end + 1, value);
    for (int col = full_end + 1; col <= col_end; ++col) test(col);
  }
}

// Phi^-1((i + 0.5) / 65536) for i in [0, 65536): Newton's method on erfc.
const std::vector<float>& standard_normal_table() {
  static const std::vector<float> table = [] {
    std::vector<float> t(65536);
    for (int i = 0; i < 65536; ++i) {
      const double p = (i + 0.5) / 65536.0;
      double x = 0;
      for (int iteration = 0; iteration < 60; ++iteration) {
        const double cdf = 0.5 * std::erfc(-x / std::sqrt(2.0));
        const double pdf = std::exp(-0.5 * x * x) / std::sqrt(2 * M_PI);
        const double step = (cdf - p) / std::max(pdf, 1e-300);
        x -= std::clamp(step, -1.0, 1.0);
        if (std::abs(step) < 1e-12) break;
      }
      t[i] = static_cast<float>(x);
    }
    return t;
  }();
  return table;
}

}  // namespace

ImagePipeline::ImagePipeline(const geometry::CameraModel& camera, int supersampling)
    : camera_(camera), ss_(std::max(1, supersampling)) {
  const auto& k = camera.intrinsics();
  distorted_ = k.distortion_model != geometry::DistortionModel::kNone &&
               std::any_of(k.distortion.begin(), k.distortion.end(), [](double c) { return c != 0; });
  // Where the camera's pixels land in the undistorted image (with the camera's own cx, cy).
  cv::Mat map_x(k.height, k.width, CV_32F), map_y(k.height, k.width, CV_32F);
  double min_x = 0, min_y = 0, max_x = k.width - 1, max_y = k.height - 1;
  if (distorted_) {
    min_x = min_y = 1e300;
    max_x = max_y = -1e300;
    for (int v = 0; v < k.height; ++v)
      for (int u = 0; u < k.width; ++u) {
        const Eigen::Vector3d ray = camera.unproject(Eigen::Vector2d(u, v));
        const double qx = k.fx * ray.x() + k.skew * ray.y() + k.cx, qy = k.fy * ray.y() + k.cy;
        map_x.at<float>(v, u) = static_cast<float>(qx);
        map_y.at<float>(v, u) = static_cast<float>(qy);
        min_x = std::min(min_x, qx);
        max_x = std::max(max_x, qx);
        min_y = std::min(min_y, qy);
        max_y = std::max(max_y, qy);
      }
    min_x = std::max(min_x, -(kMaxPinholeScale - 1) * 0.5 * k.width);
    min_y = std::max(min_y, -(kMaxPinholeScale - 1) * 0.5 * k.height);
    max_x = std::min(max_x, (kMaxPinholeScale + 1) * 0.5 * k.width);
    max_y = std::min(max_y, (kMaxPinholeScale + 1) * 0.5 * k.height);
  }
  const int margin = 2;
  const int offset_x = margin - static_cast<int>(std::floor(min_x));
  const int offset_y = margin - static_cast<int>(std::floor(min_y));
  pinhole_.width = static_cast<int>(std::ceil(max_x)) + offset_x + margin + 1;
  pinhole_.height = static_cast<int>(std::ceil(max_y)) + offset_y + margin + 1;
  pinhole_.fx = k.fx;
  pinhole_.fy = k.fy;
  pinhole_.skew = k.skew;
  pinhole_.cx = k.cx + offset_x;
  pinhole_.cy = k.cy + offset_y;
  if (distorted_) {
    map_x += static_cast<float>(offset_x);
    map_y += static_cast<float>(offset_y);
    cv::convertMaps(map_x, map_y, map1_, map2_, CV_16SC2);
  } else {
    // No distortion: the camera image is a crop of the pinhole image.
    map1_ = cv::Mat();
  }
  canvas_ = cv::Mat::zeros(pinhole_.height * ss_, pinhole_.width * ss_, CV_8UC2);
}

void ImagePipeline::mark_dirty(const cv::Rect& canvas_rect) {
  const cv::Rect bounded = canvas_rect & cv::Rect(0, 0, canvas_.cols, canvas_.rows);
  if (bounded.empty()) return;
  dirty_ = dirty_.empty() ? bounded : (dirty_ | bounded);
}

void ImagePipeline::fill_canvas_polygon(std::vector<cv::Point2d>& points, double grey) {
  if (points.size() < 3) return;
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const auto& p : points) {
    x0 = std::min(x0, p.x);
    x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y);
    y1 = std::max(y1, p.y);
  }
  if (x1 < 0 || y1 < 0 || x0 > canvas_.cols || y0 > canvas_.rows) return;
  const auto value = static_cast<std::uint8_t>(std::lround(std::clamp(grey, 0.0, 255.0)));
  fill_convex_jittered(canvas_, points, cv::Vec2b(value, 255));
  auto clamp_int = [](double v) { return static_cast<int>(std::clamp(v, -1e6, 1e6)); };
  mark_dirty(cv::Rect(cv::Point(clamp_int(std::floor(x0)) - 1, clamp_int(std::floor(y0)) - 1),
                      cv::Point(clamp_int(std::ceil(x1)) + 2, clamp_int(std::ceil(y1)) + 2)));
}

void ImagePipeline::fill_polygon(const std::vector<Eigen::Vector3d>& points_camera, double grey, double near) {
  std::vector<cv::Point2d> canvas_points;
  const size_t count = points_camera.size();
  const double half = 0.5 * (ss_ - 1);
  auto emit = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d q = pinhole_.project(p);
    canvas_points.emplace_back(ss_ * q.x() + half, ss_ * q.y() + half);
  };
  for (size_t i = 0; i < count; ++i) {
    const Eigen::Vector3d& p = points_camera[i];
    const Eigen::Vector3d& q = points_camera[(i + 1) % count];
    if (p.z() >= near) emit(p);
    if ((p.z() >= near) != (q.z() >= near)) emit(p + (near - p.z()) / (q.z() - p.z()) * (q - p));
  }
  if (canvas_points.size() >= 3) fill_canvas_polygon(canvas_points, grey);
}

void ImagePipeline::fill_image_polygon(const std::vector<Eigen::Vector2d>& pixels, double grey) {
  std::vector<cv::Point2d> canvas_points;
  const double half = 0.5 * (ss_ - 1);
  for (const auto& q : pixels) canvas_points.emplace_back(ss_ * q.x() + half, ss_ * q.y() + half);
  if (canvas_points.size() >= 3) fill_canvas_polygon(canvas_points, grey);
}

void ImagePipeline::fill_disk(const Eigen::Vector3d& center, double radius, double grey) {
  if (center.z() <= radius) return;
  const Eigen::Vector2d q = pinhole_.project(center);
  const double half = 0.5 * (ss_ - 1);
  const double r = ss_ * pinhole_.fx * radius / center.z();
  const cv::Point2d c(ss_ * q.x() + half, ss_ * q.y() + half);
  if (c.x < -r || c.y < -r || c.x > canvas_.cols + r || c.y > canvas_.rows + r) return;
  const int value = static_cast<int>(std::lround(std::clamp(grey, 0.0, 255.0)));
  cv::circle(canvas_, cv::Point(static_cast<int>(std::lround(c.x * kShiftScale)), static_cast<int>(std::lround(c.y * kShiftScale))),
             static_cast<int>(std::lround(r * kShiftScale)), cv::Scalar(value, 255), cv::FILLED, cv::LINE_8, kShift);
  mark_dirty(cv::Rect(static_cast<int>(c.x - r) - 2, static_cast<int>(c.y - r) - 2, static_cast<int>(2 * r) + 5,
                      static_cast<int>(2 * r) + 5));
}

cv::Rect ImagePipeline::drawn_bounds() const {
  if (dirty_.empty()) return {};
  const int x0 = dirty_.x / ss_, y0 = dirty_.y / ss_;
  const int x1 = (dirty_.x + dirty_.width + ss_ - 1) / ss_, y1 = (dirty_.y + dirty_.height + ss_ - 1) / ss_;
  return cv::Rect(x0, y0, x1 - x0, y1 - y0);
}

cv::Mat ImagePipeline::compose(const cv::Mat& background, double background_grey, const PostProcessing& post, cv::RNG& rng) {
  // Background, then the area-averaged canvas over it: I = P + (1 - A) B (premultiplied).
  if (background.empty()) {
    work_.create(pinhole_.height, pinhole_.width, CV_32F);
    work_.setTo(cv::Scalar(background_grey));
  } else {
    background.convertTo(work_, CV_32F);
  }
  const cv::Rect region = drawn_bounds() & cv::Rect(0, 0, pinhole_.width, pinhole_.height);
  if (!region.empty()) {
    const cv::Rect canvas_region(region.x * ss_, region.y * ss_, region.width * ss_, region.height * ss_);
    cv::Mat canvas_roi = canvas_(canvas_region & cv::Rect(0, 0, canvas_.cols, canvas_.rows));
    cv::resize(canvas_roi, small_, region.size(), 0, 0, cv::INTER_AREA);
    cv::Mat target = work_(region);
    for (int r = 0; r < region.height; ++r) {
      const auto* s = small_.ptr<cv::Vec2b>(r);
      auto* t = target.ptr<float>(r);
      for (int c = 0; c < region.width; ++c) {
        const float coverage = s[c][1] * (1.0f / 255.0f);
        t[c] = static_cast<float>(s[c][0]) + (1.0f - coverage) * t[c];
      }
    }
    canvas_roi.setTo(cv::Scalar(0, 0));
  }
  dirty_ = cv::Rect();

  const auto& k = camera_.intrinsics();
  if (distorted_) {
    cv::remap(work_, distorted_image_, map1_, map2_, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  } else {
    const int offset_x = static_cast<int>(std::lround(pinhole_.cx - k.cx));
    const int offset_y = static_cast<int>(std::lround(pinhole_.cy - k.cy));
    work_(cv::Rect(offset_x, offset_y, k.width, k.height)).copyTo(distorted_image_);
  }
  if (post.blur_sigma > 0) cv::GaussianBlur(distorted_image_, distorted_image_, cv::Size(0, 0), post.blur_sigma);
  // Sensor noise: uniform 16-bit draws through the inverse normal CDF (much faster than
  // cv::RNG's Gaussian), added while rounding to 8 bits.
  cv::Mat out(distorted_image_.size(), CV_8U);
  const bool noisy = post.noise_sigma > 0;
  if (noisy) {
    uniform_.create(distorted_image_.size(), CV_16U);
    rng.fill(uniform_, cv::RNG::UNIFORM, 0, 65536);
  }
  const std::vector<float>& gauss = standard_normal_table();
  const auto sigma = static_cast<float>(post.noise_sigma);
  for (int r = 0; r < out.rows; ++r) {
    const float* in = distorted_image_.ptr<float>(r);
    const std::uint16_t* u = noisy ? uniform_.ptr<std::uint16_t>(r) : nullptr;
    std::uint8_t* o = out.ptr<std::uint8_t>(r);
    for (int c = 0; c < out.cols; ++c) {
      const float value = noisy ? in[c] + sigma * gauss[u[c]] : in[c];
      o[c] = cv::saturate_cast<std::uint8_t>(value);
    }
  }
  return out;
}

}  // namespace vigor::scene::detail
