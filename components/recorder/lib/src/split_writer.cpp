#include "vigor/recorder/split_writer.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>

namespace vigor::recorder {

SplitWriter::SplitWriter(std::filesystem::path path, SplitOptions split, mcap::WriterOptions writer)
    : base_(std::move(path)), split_(split), writer_options_(std::move(writer)) {
  std::lock_guard lock(mutex_);
  open_next_locked();
}

SplitWriter::~SplitWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
  }
}

void SplitWriter::open_next_locked() {
  std::filesystem::path path = base_;
  if (split_.max_bytes > 0 || split_.max_duration.count() > 0) {
    path = base_.parent_path() / (base_.stem().string() + "_" + std::to_string(files_.size()) +
                                  base_.extension().string());
  }
  writer_ = std::make_unique<mcap::McapWriter>(path, writer_options_);
  files_.push_back(path);
  opened_at_ = std::chrono::steady_clock::now();
  channel_of_topic_.clear();
  for (const auto& t : topics_) {
    std::uint16_t schema_id = 0;
    if (!t.schema_text.empty())
      schema_id = writer_->add_schema(t.type_name, "omgidl", t.schema_text);
    channel_of_topic_.push_back(writer_->add_channel(t.topic, "cdr", schema_id, t.metadata));
  }
}

std::size_t SplitWriter::add_topic(TopicSpec spec) {
  std::lock_guard lock(mutex_);
  if (!writer_) throw std::logic_error("SplitWriter::add_topic after close");
  std::uint16_t schema_id = 0;
  if (!spec.schema_text.empty()) {
    schema_id = writer_->add_schema(spec.type_name, "omgidl", spec.schema_text);
  }
  channel_of_topic_.push_back(writer_->add_channel(spec.topic, "cdr", schema_id, spec.metadata));
  topics_.push_back(std::move(spec));
  return topics_.size() - 1;
}

void SplitWriter::rotate_if_due_locked() {
  const auto stats = writer_->stats();
  const bool too_big =
      split_.max_bytes > 0 && stats.bytes_written + stats.bytes_buffered >= split_.max_bytes;
  const bool too_old = split_.max_duration.count() > 0 &&
                       std::chrono::steady_clock::now() - opened_at_ >= split_.max_duration;
  if (!too_big && !too_old) return;
  close_current_locked();
  const auto closed = writer_->stats();
  spdlog::info("closed {} ({} messages); continuing in the next file", files_.back().string(),
               closed.committed_message_count);
  open_next_locked();
}

void SplitWriter::write(std::size_t topic_key, mcap::Timestamp log_time,
                        mcap::Timestamp publish_time, std::uint32_t sequence, mcap::ByteView data) {
  std::lock_guard lock(mutex_);
  if (!writer_) throw std::logic_error("SplitWriter::write after close");
  rotate_if_due_locked();
  mcap::Message m;
  m.channel_id = channel_of_topic_.at(topic_key);
  m.sequence = sequence;
  m.log_time = log_time;
  m.publish_time = publish_time;
  m.data = data;
  writer_->write(m);
}

void SplitWriter::tick(std::chrono::nanoseconds max_age) {
  std::lock_guard lock(mutex_);
  if (!writer_) return;
  rotate_if_due_locked();
  writer_->flush_if_older_than(max_age);
}

void SplitWriter::set_close_metadata(std::function<std::vector<mcap::Metadata>()> provider) {
  std::lock_guard lock(mutex_);
  close_metadata_ = std::move(provider);
}

void SplitWriter::close_current_locked() {
  // After a write error the writer is already closed (valid up to its last chunk): no metadata.
  if (close_metadata_ && writer_->is_open()) {
    for (const auto& m : close_metadata_()) writer_->add_metadata(m);
  }
  writer_->close();
  const auto closed = writer_->stats();
  bytes_in_closed_files_ += closed.bytes_written;
  messages_in_closed_files_ += closed.committed_message_count;
}

void SplitWriter::close() {
  std::lock_guard lock(mutex_);
  if (!writer_) return;
  close_current_locked();
  writer_.reset();
}

std::vector<std::filesystem::path> SplitWriter::files() const {
  std::lock_guard lock(mutex_);
  return files_;
}

std::uint64_t SplitWriter::bytes_written() const {
  std::lock_guard lock(mutex_);
  return bytes_in_closed_files_ + (writer_ ? writer_->bytes_written() : 0);
}

std::uint64_t SplitWriter::messages_written() const {
  std::lock_guard lock(mutex_);
  return messages_in_closed_files_ + (writer_ ? writer_->stats().committed_message_count : 0);
}

}  // namespace vigor::recorder
