#include "vigor/recorder/recorder.hpp"

#include <spdlog/spdlog.h>

#include <vigor_msgs/idl_schemas.hpp>

#include <vigor/mcap/errors.hpp>

#include "vigor/recorder/qos_metadata.hpp"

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
    : options_(std::move(options)),
      graph_(options_.participant),
      files_(options_.output, options_.split, writer_options(options_)) {}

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
      spdlog::warn("no IDL known for type {} of {}: recording it without a schema",
                   topic.type_name, topic.name);
    }
    std::unique_lock lock(subscriptions_mutex_);
    Subscription& sub = subscriptions_.emplace_back();
    sub.topic = topic.name;
    sub.type_name = topic.type_name;
    try {
      sub.topic_key = files_.add_topic(spec);
      Subscription* target = &sub;
      raw::RawReaderOptions reader_options;
      reader_options.history_depth = 64;
      sub.reader = std::make_unique<raw::RawSubscriber>(
          graph_.participant(), topic,
          [this, target](std::span<const std::uint8_t> payload, const raw::RawSampleInfo& info) {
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
                         const raw::RawSampleInfo& info) {
  sub->received.fetch_add(1);
  {
    std::lock_guard lock(sub->sequence_mutex);
    auto [it, first] = sub->last_sequence.try_emplace(info.writer_guid, info.writer_sequence);
    if (!first) {
      if (info.writer_sequence > it->second + 1) {
        sub->gaps.fetch_add(info.writer_sequence - it->second - 1);
      }
      it->second = std::max(it->second, info.writer_sequence);
    }
  }
  Queued q;
  q.topic_key = sub->topic_key;
  q.log_time = static_cast<mcap::Timestamp>(std::max<int64_t>(0, info.reception_timestamp_ns));
  q.publish_time = static_cast<mcap::Timestamp>(std::max<int64_t>(0, info.source_timestamp_ns));
  q.sequence = static_cast<std::uint32_t>(info.writer_sequence);
  q.data.assign(payload.begin(), payload.end());
  {
    std::lock_guard lock(queue_mutex_);
    if (!accepting_) return;
    if (!queue_.empty() && queue_bytes_ + q.data.size() > options_.queue_bytes) {
      sub->dropped.fetch_add(1);
      return;
    }
    queue_bytes_ += q.data.size();
    queue_.push_back(std::move(q));
  }
  queue_changed_.notify_one();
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
      for (const auto& q : batch) {
        files_.write(q.topic_key, q.log_time, q.publish_time, q.sequence, q.data);
      }
      batch.clear();
      files_.tick(options_.chunk_max_age);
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
  spdlog::info("recording: {} topics, {} received, {} messages in the file ({}), lost {}, "
               "dropped {}",
               r.topics.size(), received, r.messages_written, megabytes(r.bytes_written), r.lost(),
               r.dropped());
}

RecordReport Recorder::report() const {
  RecordReport r;
  r.files = files_.files();
  r.messages_written = files_.messages_written();
  r.bytes_written = files_.bytes_written();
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
  spdlog::info("recording into {} (domain {})", files_.files().front().string(),
               graph_.participant().domain_id());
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
    files_.close();
  } catch (const mcap::WriteError& e) {
    if (error_.empty()) error_ = e.what();
    failed_ = true;
  }
  return report();
}

}  // namespace vigor::recorder
