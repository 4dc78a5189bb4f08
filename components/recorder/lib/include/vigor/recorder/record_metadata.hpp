#pragma once
// The MCAP Metadata records `vigor record` writes into each file it closes (and into each
// snapshot), so that a file tells by itself what the recording missed:
//   "lost_samples":    topic -> samples the DDS side never delivered (sequence gaps per writer,
//                      or the reader's SampleLost count, whichever is larger)
//   "dropped_samples": topic -> samples received but dropped because the disk fell behind
// Values are decimal counts since the recording started (cumulative over split files).
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>
#include <vigor/mcap/records.hpp>

namespace vigor::recorder {

inline constexpr const char* kLostSamplesMetadata = "lost_samples";
inline constexpr const char* kDroppedSamplesMetadata = "dropped_samples";
// A snapshot's trigger: keys "trigger" (request|fault), "reason", "trigger_time_ns", "window_s".
inline constexpr const char* kSnapshotMetadata = "snapshot";

struct TopicLoss {
  std::string topic;
  std::uint64_t lost = 0;
  std::uint64_t dropped = 0;
};

std::vector<mcap::Metadata> loss_metadata(const std::vector<TopicLoss>& topics);

// Per topic counts of a "lost_samples" / "dropped_samples" record among `metadata`; nullopt if
// the file has no such record. A value that is not a number throws std::runtime_error.
std::optional<std::map<std::string, std::uint64_t>> counts_from_metadata(
    const std::vector<mcap::Metadata>& metadata, const std::string& name);

}  // namespace vigor::recorder
