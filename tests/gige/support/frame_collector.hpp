#pragma once
// Gathers what a GigeCamera delivers, checking each frame as it arrives (frames are only valid
// inside the callback).

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <vector>
#include <vigor/camera_gige/gige_camera.hpp>

namespace vigor::camera_gige::testing {

struct FrameRecord {
  std::uint64_t frame_id = 0;
  int width = 0;
  int height = 0;
  std::string encoding;
  std::int64_t host_timestamp_ns = 0;
  std::int64_t receive_timestamp_ns = 0;
  std::string problem;  // empty when the frame's content is what the source sent
};

class FrameCollector {
 public:
  // `check` returns an empty string for a good frame, otherwise what is wrong with it.
  explicit FrameCollector(std::function<std::string(const FrameView&)> check)
      : check_(std::move(check)) {}

  GigeCamera::FrameCallback callback() {
    return [this](const FrameView& frame) {
      FrameRecord r{frame.frame_id,
                    frame.width,
                    frame.height,
                    std::string(frame.encoding),
                    frame.host_timestamp_ns,
                    frame.receive_timestamp_ns,
                    check_(frame)};
      std::lock_guard lock(mutex_);
      records_.push_back(std::move(r));
      changed_.notify_all();
    };
  }

  // Waits until at least `count` frames in total arrived or `timeout` passed.
  bool wait_for(std::size_t count, std::chrono::duration<double> timeout) {
    std::unique_lock lock(mutex_);
    return changed_.wait_for(lock, timeout, [&] { return records_.size() >= count; });
  }

  std::vector<FrameRecord> records() const {
    std::lock_guard lock(mutex_);
    return records_;
  }
  std::size_t size() const {
    std::lock_guard lock(mutex_);
    return records_.size();
  }

 private:
  std::function<std::string(const FrameView&)> check_;
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<FrameRecord> records_;
};

}  // namespace vigor::camera_gige::testing
