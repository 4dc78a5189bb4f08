#pragma once
// `vigor record`: follows discovery (TopicGraph), subscribes raw to every wanted topic with a
// QoS its writers accept, and writes each sample's CDR payload to MCAP (log time = reception,
// publish time = source stamp). DDS listener threads only copy the payload into a bounded queue;
// one writer thread feeds the SplitWriter (compression and fdatasync happen there) and closes a
// chunk at least every `chunk_max_age`, so after kill -9 at most that much is lost. Each file
// ends with Metadata records of the samples lost and dropped per topic (record_metadata.hpp).
//
// Snapshot mode (RecordOptions::snapshot): nothing is written continuously; the writer thread
// keeps the last seconds in a SnapshotRing and writes them to `<stem>_snapshot_<n>_<trigger>.mcap`
// on request_snapshot() (SIGUSR1 in `vigor record`) and when a recorded RobotStatus topic reports
// a new latched stop reason or fault (FaultTrigger).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "vigor/dds_raw/raw_subscriber.hpp"
#include "vigor/dds_raw/topic_graph.hpp"
#include "vigor/recorder/fault_trigger.hpp"
#include "vigor/recorder/recorded_sample.hpp"
#include "vigor/recorder/snapshot_ring.hpp"
#include "vigor/recorder/split_writer.hpp"
#include "vigor/recorder/topic_filter.hpp"

namespace vigor::recorder {

struct RecordOptions {
  std::filesystem::path output;
  TopicFilter filter;
  SplitOptions split;
  mcap::Compression compression = mcap::Compression::kZstd;
  std::chrono::nanoseconds chunk_max_age = std::chrono::milliseconds(900);
  std::uint64_t queue_bytes = 512ull << 20;  // samples waiting for the writer thread
  std::chrono::nanoseconds progress_period = std::chrono::seconds(5);
  runtime::ParticipantOptions participant{"vigor_record", -1, "", "vigor_participant"};
  std::optional<SnapshotOptions> snapshot;  // set: snapshot mode (no continuous file)
  bool snapshot_on_fault = true;            // snapshot when a RobotStatus topic reports a fault
};

struct TopicReport {
  std::string topic;
  std::string type_name;
  std::uint64_t received = 0;
  std::uint64_t sequence_gaps = 0;    // samples missing between a writer's sequence numbers
  std::uint64_t middleware_lost = 0;  // SampleLost status of the raw reader
  std::uint64_t queue_dropped = 0;    // received but dropped: the writer thread fell behind
  std::uint64_t lost() const { return std::max(sequence_gaps, middleware_lost); }
};

struct RecordReport {
  std::vector<std::filesystem::path> files;
  std::uint64_t messages_written = 0;
  std::uint64_t bytes_written = 0;
  std::vector<TopicReport> topics;
  std::vector<SnapshotResult> snapshots;  // snapshot mode: the files written (also in `files`)
  std::string error;  // non-empty: recording stopped on a write error (disk full)
  std::uint64_t lost() const;
  std::uint64_t dropped() const;
};

class Recorder {
 public:
  explicit Recorder(RecordOptions options);
  ~Recorder();
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  // Records until `stop()` returns true or a write fails; then stops the readers, drains the
  // queue and closes the file(s).
  RecordReport run(const std::function<bool()>& stop);

  // Snapshot mode: write the ring to a new file once the samples received so far are in it.
  // `trigger` names the file ("request", "fault"); `reason` goes into its metadata. Thread-safe.
  // Ignored (with a warning) without snapshot mode.
  void request_snapshot(const std::string& trigger, const std::string& reason);

 private:
  struct SnapshotRequest {
    std::string trigger;
    std::string reason;
    mcap::Timestamp time = 0;  // the ring's window ends here (reception clock)
  };
  struct Queued {
    RecordedSample sample;
    std::optional<SnapshotRequest> snapshot;  // set: a marker, not a sample
  };
  struct Subscription {
    std::string topic;
    std::string type_name;
    std::size_t topic_key = 0;
    std::unique_ptr<dds_raw::RawSubscriber> reader;
    std::mutex sequence_mutex;                                            // listener threads
    std::map<std::array<std::uint8_t, 16>, std::uint64_t> last_sequence;  // per writer GUID
    std::atomic<std::uint64_t> received{0};
    std::atomic<std::uint64_t> gaps{0};
    std::atomic<std::uint64_t> dropped{0};
    std::uint64_t middleware_lost = 0;    // the reader's count, kept when it is deleted
    std::unique_ptr<FaultTrigger> fault;  // RobotStatus topics in snapshot mode (sequence_mutex)
    // OperatorCommand topics in snapshot mode: OP_SNAPSHOT (sequence_mutex)
    std::unique_ptr<SnapshotCommandTrigger> command;
  };

  void subscribe_new_topics();
  void on_sample(Subscription* sub, std::span<const std::uint8_t> payload,
                 const dds_raw::RawSampleInfo& info);
  void writer_loop();
  void take_snapshot(const SnapshotRequest& request);
  void enqueue_marker(SnapshotRequest request);
  void log_progress();
  RecordReport report() const;
  // The loss report as MCAP Metadata, for a file being closed (no SplitWriter lock taken).
  std::vector<mcap::Metadata> current_loss_metadata() const;
  std::filesystem::path snapshot_path(std::size_t index, const std::string& trigger) const;

  RecordOptions options_;
  dds_raw::TopicGraph graph_;
  std::unique_ptr<SplitWriter> files_;  // continuous mode
  std::unique_ptr<SnapshotRing> ring_;  // snapshot mode
  mutable std::mutex snapshots_mutex_;
  std::vector<SnapshotResult> snapshots_;
  std::map<std::string, std::string> ignored_;  // topic → why (logged once)

  mutable std::mutex subscriptions_mutex_;
  std::deque<Subscription> subscriptions_;  // deque: stable addresses for the listeners

  std::mutex queue_mutex_;
  std::condition_variable queue_changed_;
  std::deque<Queued> queue_;
  std::uint64_t queue_bytes_ = 0;
  bool accepting_ = true;
  bool draining_ = false;

  std::atomic<bool> failed_{false};
  std::string error_;  // set by the writer thread before failed_
  std::thread writer_thread_;
};

}  // namespace vigor::recorder
