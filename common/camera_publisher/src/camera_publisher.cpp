#include "vigor/camera_publisher/camera_publisher.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <stdexcept>

#include "vigor/msg_convert/convert.hpp"
#include "vigor/runtime/time.hpp"

namespace vigor::camera_publisher {

PixelView mono8_pixels(const cv::Mat& image) {
  if (image.type() != CV_8UC1 || !image.isContinuous()) {
    throw std::logic_error("the rendered image is not a continuous mono8 image");
  }
  const auto step = static_cast<std::uint32_t>(image.cols);
  return {image.data,
          static_cast<std::size_t>(step) * static_cast<std::size_t>(image.rows),
          static_cast<std::uint32_t>(image.cols),
          static_cast<std::uint32_t>(image.rows),
          step,
          "mono8"};
}

namespace {

// ImageFrame's strings are fixed char arrays: NUL-padded, always NUL-terminated.
template <size_t N>
void copy_string(std::array<char, N>& to, std::string_view from) {
  to.fill('\0');
  std::memcpy(to.data(), from.data(), std::min(from.size(), N - 1));
}

}  // namespace

CameraPublisher::CameraPublisher(runtime::Participant& participant, std::string camera_id,
                                 std::string frame_id)
    : camera_id_(std::move(camera_id)),
      frame_id_(std::move(frame_id)),
      frame_pub_(participant, topic("frame"), runtime::QosKind::kImageFrame),
      image_pub_(participant, topic("image"), runtime::QosKind::kImage),
      info_pub_(participant, topic("info"), runtime::QosKind::kLatched) {}

std::string CameraPublisher::topic(std::string_view leaf) const {
  return "camera/" + camera_id_ + "/" + std::string(leaf);
}

void CameraPublisher::publish_info(const geometry::CameraIntrinsics& intrinsics) {
  msg::CameraInfo info = msg_convert::to_camera_info(intrinsics);
  info.header().stamp_ns(runtime::now_ns());
  info.header().frame_id(frame_id_);
  info_pub_.publish(info);
}

void CameraPublisher::publish(std::int64_t stamp_ns, const PixelView& pixels) {
  const std::uint64_t seq = ++seq_;
  publish_frame(seq, stamp_ns, pixels);
  // The compact copy costs a copy and a serialisation per frame: only for a listener.
  if (image_pub_.matched() > 0) publish_image(seq, stamp_ns, pixels);
}

void CameraPublisher::publish_frame(std::uint64_t seq, std::int64_t stamp_ns,
                                    const PixelView& pixels) {
  msg::ImageFrame* s = frame_pub_.loan();
  if (!s) {
    ++no_loan_;  // every slot still held by readers: drop rather than wait
    return;
  }
  if (pixels.size > s->data().size()) {
    frame_pub_.discard_loan(s);
    ++oversize_;
    return;
  }
  s->stamp_ns(stamp_ns);
  s->seq(seq);
  copy_string(s->frame_id(), frame_id_);
  s->width(pixels.width);
  s->height(pixels.height);
  copy_string(s->encoding(), pixels.encoding);
  s->is_bigendian(0);
  s->step(pixels.step);
  s->data_size(static_cast<std::uint32_t>(pixels.size));
  const auto copy_start = std::chrono::steady_clock::now();
  std::memcpy(s->data().data(), pixels.data, pixels.size);  // the one copy
  copy_ns_ += std::chrono::duration_cast<std::chrono::nanoseconds>(
                  std::chrono::steady_clock::now() - copy_start)
                  .count();
  frame_pub_.publish_loan(s);
  ++published_;
}

void CameraPublisher::publish_image(std::uint64_t seq, std::int64_t stamp_ns,
                                    const PixelView& pixels) {
  image_.header().stamp_ns(stamp_ns);
  image_.header().seq(seq);
  image_.header().frame_id(frame_id_);
  image_.width(pixels.width);
  image_.height(pixels.height);
  image_.encoding(std::string(pixels.encoding));
  image_.is_bigendian(0);
  image_.step(pixels.step);
  image_.data().assign(pixels.data, pixels.data + pixels.size);
  image_pub_.publish(image_);
  ++images_;
}

PublishCounters CameraPublisher::counters() const {
  return {seq_.load(),      published_.load(), no_loan_.load(),
          oversize_.load(), images_.load(),    copy_ns_.load()};
}

void CameraPublisher::report(runtime::HealthReporter& health) {
  const std::uint64_t published = published_.load();
  const std::uint64_t copy_ns = copy_ns_.load();
  if (published > published_at_report_) {
    health.set_stat("copy_us", static_cast<double>(copy_ns - copy_ns_at_report_) / 1e3 /
                                   static_cast<double>(published - published_at_report_));
  }
  published_at_report_ = published;
  copy_ns_at_report_ = copy_ns;
  health.set_stat("published", static_cast<double>(published));
  health.set_stat("dropped_no_loan", static_cast<double>(no_loan_.load()));
  health.set_stat("dropped_oversize", static_cast<double>(oversize_.load()));
}

}  // namespace vigor::camera_publisher
