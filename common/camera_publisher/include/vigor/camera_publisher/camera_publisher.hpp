#pragma once
// The DDS side of a camera component (docs/topics.md): every frame goes once into a loaned
// camera/<id>/frame sample (ImageFrame, data sharing, no further copy), and into the compact
// camera/<id>/image only while some reader is matched on it; camera/<id>/info is latched. The
// caller never waits on DDS: without a free loan a frame is dropped and counted.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <string_view>

#include "vigor/geometry/camera_model.hpp"
#include "vigor/runtime/health.hpp"
#include "vigor/runtime/participant.hpp"
#include "vigor/runtime/publisher.hpp"

namespace vigor::camera_publisher {

// One frame's pixels, not owned: `height` rows of `step` bytes each (padding included) in `size`
// bytes, copied verbatim.
struct PixelView {
  const std::uint8_t* data = nullptr;
  std::size_t size = 0;
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  std::uint32_t step = 0;
  std::string_view encoding;  // "mono8", "bayer_rggb8", ... (as Image.encoding)
};

// The pixels of a continuous CV_8UC1 image, as a "mono8" view (the simulated cameras' renders).
// Throws std::logic_error for any other image: a simulator's bug, not bad input.
PixelView mono8_pixels(const cv::Mat& image);

// Since construction.
struct PublishCounters {
  std::uint64_t frames = 0;            // given to publish(); the last seq
  std::uint64_t published = 0;         // written on camera/<id>/frame
  std::uint64_t dropped_no_loan = 0;   // every loan still held by readers
  std::uint64_t dropped_oversize = 0;  // larger than ImageFrame's capacity
  std::uint64_t images = 0;            // written on camera/<id>/image
  std::uint64_t copy_ns = 0;           // spent copying into loans, over `published` frames
};

class CameraPublisher {
 public:
  // Writers on camera/<camera_id>/{frame,image,info} (QoS kinds image_frame, image, latched);
  // every sample carries `frame_id`.
  CameraPublisher(runtime::Participant& participant, std::string camera_id, std::string frame_id);
  CameraPublisher(const CameraPublisher&) = delete;
  CameraPublisher& operator=(const CameraPublisher&) = delete;

  // camera/<id>/<leaf>.
  std::string topic(std::string_view leaf) const;

  // The calibration on camera/<id>/info, stamped now (latched: late joiners get it).
  void publish_info(const geometry::CameraIntrinsics& intrinsics);

  // One frame exposed at `stamp_ns` (host system clock). Its seq is +1 on the last frame's,
  // dropped or not, so a reader sees every drop as a gap. One thread at a time.
  void publish(std::int64_t stamp_ns, const PixelView& pixels);

  PublishCounters counters() const;

  // Health stats published, dropped_no_loan, dropped_oversize and copy_us (the mean copy into a
  // loan since the last report; left as it was when nothing was published). One thread at a time.
  void report(runtime::HealthReporter& health);

 private:
  void publish_frame(std::uint64_t seq, std::int64_t stamp_ns, const PixelView& pixels);
  void publish_image(std::uint64_t seq, std::int64_t stamp_ns, const PixelView& pixels);

  const std::string camera_id_, frame_id_;
  runtime::Publisher<msg::ImageFrame> frame_pub_;
  runtime::Publisher<msg::Image> image_pub_;
  runtime::Publisher<msg::CameraInfo> info_pub_;
  msg::Image image_;  // publish() only: its buffer keeps its capacity from frame to frame

  std::atomic<std::uint64_t> seq_{0}, published_{0}, no_loan_{0}, oversize_{0}, images_{0},
      copy_ns_{0};
  std::uint64_t published_at_report_ = 0, copy_ns_at_report_ = 0;  // report() only
};

}  // namespace vigor::camera_publisher
