#include "vigor/recorder/recorder.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>
#include <vigor/mcap/errors.hpp>
#include <vigor_msgs/idl_schemas.hpp>

#include "vigor/recorder/qos_metadata.hpp"
#include "vigor/recorder/record_metadata.hpp"

namespace vigor::recorder {

namespace {

mcap::WriterOptions writer_options(const RecordOptions& o) {
  mcap::WriterOptions w;
  w.compression = o.compression;
  w.chunk_max_age = o.chunk_max_age;
  return w;
}

std::string megabytes(std::uint64_t bytes) {
  return fmt::format("{:.1f} MB", static_cast<double>(bytes) / 1e6);
}

mcap::Timestamp wall_clock_ns() {
  return static_cast<mcap::Timestamp>(std::chrono::duration_cast<std::chrono::nanoseconds>(
                                          std::chrono::system_clock::now().time_since_epoch())
                                          .count());
}

}  // namespace

std::uint64_t RecordReport::lost() const {
  std::uint64_t n = 0;
  for (const auto& t : topics) n += t.lost();
  return n;
}

std::uint64_t RecordReport::dropped() const {
  std::uint64_t n = 0;
  for (const auto& t : topics) n += t.queue_dropped;
  return n;
}

Recorder::Recorder(RecordOptions options)
    : options_(std::move(options)), graph_(options_.participant) {
  if (options_.snapshot) {
    ring_ = std::make_unique<SnapshotRing>(*options_.snapshot);
    return;
  }
  files_ = std::make_unique<SplitWriter>(options_.output, options_.split, writer_options(options_));
  files_->set_close_metadata([this] { return current_loss_metadata(); });
}

Recorder::~Recorder() {
  {
    std::lock_guard lock(subscriptions_mutex_);
    for (auto& s : subscriptions_) s.reader.reset();
  }
  {
    std::lock_guard lock(queue_mutex_);
    draining_ = true;
  }
  queue_changed_.notify_all();
  if (writer_thread_.joinable()) writer_thread_.join();
  files_.reset();  // closes with the loss report while the subscriptions still exist
}

void Recorder::subscribe_new_topics() {
  const auto& schemas = msg::idl_schemas();
  for (const auto& topic : graph_.topics()) {
    if (topic.writers.empty() || ignored_.count(topic.name)) continue;
    {
      std::lock_guard lock(subscriptions_mutex_);
      bool known = false;
      for (const auto& s : subscriptions_) known = known || s.topic == topic.name;
      if (known) continue;
    }
    if (!options_.filter.wanted(topic.name)) {
      const bool plain_frame = glob_match(kPlainFramePattern, topic.name);
      ignored_[topic.name] = "filtered";
      if (plain_frame && options_.filter.topics.empty()) {
        spdlog::info(
            "not recording {}: plain camera frames are left out by --all (10 MB each); the "
            "compact camera/<id>/image carries the same pixels, or name it with --topics",
            topic.name);
      } else {
        spdlog::debug("not recording {} (not selected)", topic.name);
      }
      continue;
    }
    if (topic.type_conflict) {
      spdlog::warn("writers of {} disagree on the type; recording it as {}", topic.name,
                   topic.type_name);
    }
    TopicSpec spec{topic.name, topic.type_name, "", qos_metadata(topic)};
    if (auto it = schemas.find(topic.type_name); it != schemas.end()) {
      spec.schema_text = it->second;
    } else {
      spdlog::warn("no IDL known for type {} of {}: recording it without a schema", topic.type_name,
                   topic.name);
    }
    // Registered before subscriptions_mutex_ is taken: a SplitWriter closing a file holds its
    // own lock while it asks for the loss report (which takes subscriptions_mutex_).
    const std::size_t topic_key = files_ ? files_->add_topic(spec) : ring_->add_topic(spec);
    std::unique_lock lock(subscriptions_mutex_);
    Subscription& sub = subscriptions_.emplace_back();
    sub.topic = topic.name;
    sub.type_name = topic.type_name;
    sub.topic_key = topic_key;
    if (ring_ && options_.snapshot_on_fault && topic.type_name == kRobotStatusType) {
      sub.fault = std::make_unique<FaultTrigger>();
      spdlog::info("a new stop reason or fault on {} writes a snapshot", topic.name);
    }
    if (ring_ && topic.type_name == kOperatorCommandType) {
      sub.command = std::make_unique<SnapshotCommandTrigger>("vigor_record");
      spdlog::info("OP_SNAPSHOT on {} (vigor op snapshot) writes a snapshot", topic.name);
    }
    try {
      Subscription* target = &sub;
      dds_raw::RawReaderOptions reader_options;
      reader_options.history_depth = 64;
      sub.reader = std::make_unique<dds_raw::RawSubscriber>(
          graph_.participant(), topic,
          [this, target](std::span<const std::uint8_t> payload, const dds_raw::RawSampleInfo& info) {
            on_sample(target, payload, info);
          },
          reader_options);
    } catch (const std::exception& e) {
      spdlog::error("cannot record {} ({}): {}", topic.name, topic.type_name, e.what());
      subscriptions_.pop_back();
      ignored_[topic.name] = e.what();
      continue;
    }
    spdlog::info("recording {} ({}, {})", topic.name, topic.type_name,
                 topic.writers.front().qos_summary());
  }
}

void Recorder::on_sample(Subscription* sub, std::span<const std::uint8_t> payload,
                         const dds_raw::RawSampleInfo& info) {
  sub->received.fetch_add(1);
  std::optional<std::string> fault, requested;
  {
    std::lock_guard lock(sub->sequence_mutex);
    auto [it, first] = sub->last_sequence.try_emplace(info.writer_guid, info.writer_sequence);
    if (!first) {
      if (info.writer_sequence > it->second + 1) {
        sub->gaps.fetch_add(info.writer_sequence - it->second - 1);
      }
      it->second = std::max(it->second, info.writer_sequence);
    }
    if (sub->fault) {
      try {
        fault = sub->fault->update(payload);
      } catch (const std::invalid_argument& e) {
        spdlog::warn("{}: cannot read the robot status for the fault trigger: {}", sub->topic,
                     e.what());
      }
    }
    if (sub->command) {
      try {
        requested = sub->command->update(payload);
      } catch (const std::invalid_argument& e) {
        spdlog::warn("{}: cannot read the operator command: {}", sub->topic, e.what());
      }
    }
  }
  Queued q;
  RecordedSample& s = q.sample;
  s.topic_key = sub->topic_key;
  s.log_time = static_cast<mcap::Timestamp>(std::max<int64_t>(0, info.reception_timestamp_ns));
  s.publish_time = static_cast<mcap::Timestamp>(std::max<int64_t>(0, info.source_timestamp_ns));
  s.sequence = static_cast<std::uint32_t>(info.writer_sequence);
  s.data.assign(payload.begin(), payload.end());
  const mcap::Timestamp received_at = s.log_time;
  {
    std::lock_guard lock(queue_mutex_);
    if (!accepting_) return;
    if (!queue_.empty() && queue_bytes_ + s.data.size() > options_.queue_bytes) {
      sub->dropped.fetch_add(1);
    } else {
      queue_bytes_ += s.data.size();
      queue_.push_back(std::move(q));
    }
  }
  queue_changed_.notify_one();
  if (fault) {
    spdlog::warn("{}: {}: writing a snapshot", sub->topic, *fault);
    enqueue_marker({"fault", sub->topic + ": " + *fault, received_at});
  }
  if (requested) {
    spdlog::info("{}: {}: writing a snapshot", sub->topic, *requested);
    enqueue_marker({"request", *requested, received_at});
  }
}

void Recorder::request_snapshot(const std::string& trigger, const std::string& reason) {
  if (!ring_) {
    spdlog::warn("snapshot requested ({}), but not recording in snapshot mode (--snapshot)",
                 reason);
    return;
  }
  spdlog::info("snapshot requested: {}", reason);
  enqueue_marker({trigger, reason, wall_clock_ns()});
}

void Recorder::enqueue_marker(SnapshotRequest request) {
  Queued q;
  q.snapshot = std::move(request);
  {
    std::lock_guard lock(queue_mutex_);
    if (!accepting_) return;
    queue_.push_back(std::move(q));  // markers are never dropped
  }
  queue_changed_.notify_one();
}

std::filesystem::path Recorder::snapshot_path(std::size_t index, const std::string& trigger) const {
  const auto& base = options_.output;
  return base.parent_path() / (base.stem().string() + "_snapshot_" + std::to_string(index) + "_" +
                               trigger + base.extension().string());
}

void Recorder::take_snapshot(const SnapshotRequest& request) {
  std::size_t index = 0;
  {
    std::lock_guard lock(snapshots_mutex_);
    index = snapshots_.size();
  }
  const auto path = snapshot_path(index, request.trigger);
  std::vector<mcap::Metadata> metadata = current_loss_metadata();
  const double window_s = std::chrono::duration<double>(ring_->options().window).count();
  metadata.push_back({kSnapshotMetadata,
                      {{"trigger", request.trigger},
                       {"reason", request.reason},
                       {"trigger_time_ns", std::to_string(request.time)},
                       {"window_s", fmt::format("{}", window_s)},
                       {"evicted_by_size", std::to_string(ring_->evicted_by_size())}}});
  try {
    const SnapshotResult r = ring_->write(path, request.time, metadata, writer_options(options_));
    spdlog::info(
        "snapshot written: {} ({} messages, {:.2f} s before the trigger; {})", path.string(),
        r.messages,
        r.messages
            ? static_cast<double>(request.time - std::min(request.time, r.first_log_time)) * 1e-9
            : 0.0,
        request.reason);
    std::lock_guard lock(snapshots_mutex_);
    snapshots_.push_back(r);
  } catch (const std::exception& e) {
    // A snapshot that cannot be written must not end the recording: the next may succeed.
    spdlog::error("snapshot {} failed: {}", path.string(), e.what());
  }
}

std::vector<mcap::Metadata> Recorder::current_loss_metadata() const {
  std::vector<TopicLoss> losses;
  std::lock_guard lock(subscriptions_mutex_);
  for (const auto& s : subscriptions_) {
    const std::uint64_t middleware = s.reader ? s.reader->lost() : s.middleware_lost;
    losses.push_back({s.topic, std::max(s.gaps.load(), middleware), s.dropped.load()});
  }
  return loss_metadata(losses);
}

void Recorder::writer_loop() {
  std::deque<Queued> batch;
  for (;;) {
    {
      std::unique_lock lock(queue_mutex_);
      queue_changed_.wait_for(lock, std::chrono::milliseconds(100),
                              [&] { return !queue_.empty() || draining_; });
      if (queue_.empty() && draining_) return;
      batch.swap(queue_);
      queue_bytes_ = 0;
    }
    try {
      for (auto& q : batch) {
        if (q.snapshot) {
          take_snapshot(*q.snapshot);
        } else if (ring_) {
          ring_->push(std::move(q.sample));
        } else {
          const RecordedSample& s = q.sample;
          files_->write(s.topic_key, s.log_time, s.publish_time, s.sequence, s.data);
        }
      }
      batch.clear();
      if (files_) files_->tick(options_.chunk_max_age);
    } catch (const mcap::WriteError& e) {
      error_ = e.what();
      std::lock_guard lock(queue_mutex_);
      accepting_ = false;
      queue_.clear();
      failed_ = true;
      return;
    }
  }
}

void Recorder::log_progress() {
  const RecordReport r = report();
  std::uint64_t received = 0;
  for (const auto& t : r.topics) received += t.received;
  if (ring_) {
    spdlog::info(
        "snapshot ring: {} topics, {} received, {} samples held ({}), lost {}, "
        "dropped {}, {} snapshots",
        r.topics.size(), received, ring_->size(), megabytes(ring_->bytes()), r.lost(), r.dropped(),
        r.snapshots.size());
    return;
  }
  spdlog::info(
      "recording: {} topics, {} received, {} messages in the file ({}), lost {}, "
      "dropped {}",
      r.topics.size(), received, r.messages_written, megabytes(r.bytes_written), r.lost(),
      r.dropped());
}

RecordReport Recorder::report() const {
  RecordReport r;
  if (files_) {
    r.files = files_->files();
    r.messages_written = files_->messages_written();
    r.bytes_written = files_->bytes_written();
  } else {
    std::lock_guard lock(snapshots_mutex_);
    r.snapshots = snapshots_;
    for (const auto& s : snapshots_) {
      r.files.push_back(s.path);
      r.messages_written += s.messages;
      std::error_code ec;
      r.bytes_written += std::filesystem::file_size(s.path, ec);
    }
  }
  std::lock_guard lock(subscriptions_mutex_);
  for (const auto& s : subscriptions_) {
    TopicReport t;
    t.topic = s.topic;
    t.type_name = s.type_name;
    t.received = s.received.load();
    t.sequence_gaps = s.gaps.load();
    t.middleware_lost = s.reader ? s.reader->lost() : s.middleware_lost;
    t.queue_dropped = s.dropped.load();
    r.topics.push_back(t);
  }
  if (failed_) r.error = error_;
  return r;
}

RecordReport Recorder::run(const std::function<bool()>& stop) {
  writer_thread_ = std::thread([this] { writer_loop(); });
  if (files_) {
    spdlog::info("recording into {} (domain {})", files_->files().front().string(),
                 graph_.participant().domain_id());
  } else {
    spdlog::info(
        "snapshot mode: keeping the last {:.1f} s (at most {}) in memory; snapshots go "
        "to {} (domain {})",
        std::chrono::duration<double>(options_.snapshot->window).count(),
        megabytes(options_.snapshot->max_bytes), snapshot_path(0, "<trigger>").string(),
        graph_.participant().domain_id());
  }
  auto next_progress = std::chrono::steady_clock::now() + options_.progress_period;
  std::uint64_t generation = 0;
  while (!stop() && !failed_) {
    generation = graph_.wait_for_change(generation, std::chrono::milliseconds(200));
    subscribe_new_topics();
    if (std::chrono::steady_clock::now() >= next_progress) {
      log_progress();
      next_progress += options_.progress_period;
    }
  }
  {
    std::lock_guard lock(subscriptions_mutex_);
    for (auto& s : subscriptions_) {
      if (!s.reader) continue;
      s.middleware_lost = s.reader->lost();
      s.reader.reset();
    }
  }
  {
    std::lock_guard lock(queue_mutex_);
    draining_ = true;
  }
  queue_changed_.notify_all();
  writer_thread_.join();
  try {
    if (files_) files_->close();
  } catch (const mcap::WriteError& e) {
    if (error_.empty()) error_ = e.what();
    failed_ = true;
  }
  return report();
}

}  // namespace vigor::recorder
