#pragma once
// Snapshot mode of `vigor record` (as rosbag2's snapshot mode and eCAL's pre-buffer): the last
// `window` of samples stays in memory, a ring of serialized payloads bounded also by `max_bytes`,
// and write() puts it into a new self-contained MCAP file (every topic's schema and channel, the
// samples in log-time order, Metadata records) when a fault or a request asks for it. No DDS.
//
// Thread safety: every member may be called from several threads (one internal mutex); write()
// holds it while the file is written, so samples arriving meanwhile wait in the recorder's queue.
#include <chrono>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <mutex>
#include <vector>
#include <vigor/mcap/writer.hpp>

#include "vigor/recorder/recorded_sample.hpp"
#include "vigor/recorder/split_writer.hpp"

namespace vigor::recorder {

struct SnapshotOptions {
  std::chrono::nanoseconds window = std::chrono::seconds(10);
  std::uint64_t max_bytes = 512ull << 20;  // payload bytes kept; the oldest go first beyond it
};

struct SnapshotResult {
  std::filesystem::path path;
  std::uint64_t messages = 0;
  mcap::Timestamp first_log_time = 0;  // 0: empty snapshot
  mcap::Timestamp last_log_time = 0;
};

class SnapshotRing {
 public:
  explicit SnapshotRing(SnapshotOptions options);

  // Registers a topic; returns the key samples carry (RecordedSample::topic_key).
  std::size_t add_topic(TopicSpec spec);
  // Keeps the sample; forgets samples more than `window` older than the newest one, and the
  // oldest beyond `max_bytes`.
  void push(RecordedSample sample);
  // Writes the samples whose log time is at or after `trigger_time - window` into a new file
  // `path`, then the Metadata records `metadata`. The ring keeps its samples (a fault right
  // after a request still finds its history). Throws mcap::WriteError.
  SnapshotResult write(const std::filesystem::path& path, mcap::Timestamp trigger_time,
                       const std::vector<mcap::Metadata>& metadata,
                       const mcap::WriterOptions& writer_options);

  std::size_t size() const;
  std::uint64_t bytes() const;
  // Samples forgotten because of max_bytes while younger than `window` (the ring then holds
  // less than `window`).
  std::uint64_t evicted_by_size() const;
  const SnapshotOptions& options() const { return options_; }

 private:
  void trim_locked();

  SnapshotOptions options_;
  mutable std::mutex mutex_;
  std::vector<TopicSpec> topics_;
  std::deque<RecordedSample> samples_;  // in arrival order (log times nearly sorted)
  std::uint64_t bytes_ = 0;
  mcap::Timestamp newest_ = 0;
  std::uint64_t evicted_by_size_ = 0;
};

}  // namespace vigor::recorder
