#include "vigor/recorder/snapshot_ring.hpp"

#include <algorithm>
#include <stdexcept>

namespace vigor::recorder {

SnapshotRing::SnapshotRing(SnapshotOptions options) : options_(options) {
  if (options_.window.count() <= 0) throw std::invalid_argument("snapshot window must be > 0");
  if (options_.max_bytes == 0) throw std::invalid_argument("snapshot size cap must be > 0");
}

std::size_t SnapshotRing::add_topic(TopicSpec spec) {
  std::lock_guard lock(mutex_);
  topics_.push_back(std::move(spec));
  return topics_.size() - 1;
}

void SnapshotRing::push(RecordedSample sample) {
  std::lock_guard lock(mutex_);
  newest_ = std::max(newest_, sample.log_time);
  bytes_ += sample.data.size();
  samples_.push_back(std::move(sample));
  trim_locked();
}

void SnapshotRing::trim_locked() {
  const auto window = static_cast<mcap::Timestamp>(options_.window.count());
  const mcap::Timestamp oldest_kept = newest_ > window ? newest_ - window : 0;
  while (!samples_.empty()) {
    const RecordedSample& front = samples_.front();
    const bool too_old = front.log_time < oldest_kept;
    // The newest sample stays even if alone it exceeds the cap.
    const bool too_big = bytes_ > options_.max_bytes && samples_.size() > 1;
    if (!too_old && !too_big) break;
    if (!too_old) ++evicted_by_size_;
    bytes_ -= front.data.size();
    samples_.pop_front();
  }
}

SnapshotResult SnapshotRing::write(const std::filesystem::path& path, mcap::Timestamp trigger_time,
                                   const std::vector<mcap::Metadata>& metadata,
                                   const mcap::WriterOptions& writer_options) {
  std::lock_guard lock(mutex_);
  const auto window = static_cast<mcap::Timestamp>(options_.window.count());
  const mcap::Timestamp from = trigger_time > window ? trigger_time - window : 0;
  std::vector<const RecordedSample*> selected;
  for (const auto& s : samples_) {
    if (s.log_time >= from) selected.push_back(&s);
  }
  // Listener threads of different topics deliver slightly out of order; the file is in order.
  std::stable_sort(selected.begin(), selected.end(),
                   [](const auto* a, const auto* b) { return a->log_time < b->log_time; });

  mcap::McapWriter writer(path, writer_options);
  std::vector<std::uint16_t> channel_of_topic;
  for (const auto& t : topics_) {
    std::uint16_t schema_id = 0;
    if (!t.schema_text.empty()) schema_id = writer.add_schema(t.type_name, "omgidl", t.schema_text);
    channel_of_topic.push_back(writer.add_channel(t.topic, "cdr", schema_id, t.metadata));
  }
  SnapshotResult result;
  result.path = path;
  for (const RecordedSample* s : selected) {
    mcap::Message m;
    m.channel_id = channel_of_topic.at(s->topic_key);
    m.sequence = s->sequence;
    m.log_time = s->log_time;
    m.publish_time = s->publish_time;
    m.data = s->data;
    writer.write(m);
    if (result.messages == 0) result.first_log_time = s->log_time;
    result.last_log_time = s->log_time;
    ++result.messages;
  }
  for (const auto& m : metadata) writer.add_metadata(m);
  writer.close();
  return result;
}

std::size_t SnapshotRing::size() const {
  std::lock_guard lock(mutex_);
  return samples_.size();
}

std::uint64_t SnapshotRing::bytes() const {
  std::lock_guard lock(mutex_);
  return bytes_;
}

std::uint64_t SnapshotRing::evicted_by_size() const {
  std::lock_guard lock(mutex_);
  return evicted_by_size_;
}

}  // namespace vigor::recorder
