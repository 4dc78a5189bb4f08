#include "vigor/camera_gige/clock_offset.hpp"

namespace vigor::camera_gige {

std::int64_t ClockOffsetEstimator::to_host(std::int64_t camera_ns, std::int64_t host_receive_ns) {
  const std::int64_t offset = host_receive_ns - camera_ns;
  // A sample larger than a later one can never be the minimum again: drop it from the back.
  while (!samples_.empty() && samples_.back().offset_ns >= offset) samples_.pop_back();
  samples_.push_back({host_receive_ns, offset});
  while (samples_.front().host_ns < host_receive_ns - window_ns_) samples_.pop_front();
  return camera_ns + samples_.front().offset_ns;
}

}  // namespace vigor::camera_gige
