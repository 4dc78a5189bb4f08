// MessageCursor: merges the reader's chunks (and loose messages) in log-time or file order.
#include <algorithm>
#include <vigor/mcap/reader.hpp>

#include "loaded_chunk.hpp"
#include "record_codec.hpp"

namespace vigor::mcap {

bool MessageCursor::Entry::operator>(const Entry& other) const {
  if (log_time != other.log_time) return log_time > other.log_time;
  if (source != other.source) return source > other.source;
  return position > other.position;
}

// ---------------------------------------------------------------------------------------------
// Messages

MessageCursor McapReader::messages(MessageFilter filter) {
  return MessageCursor(*this, std::move(filter));
}

MessageCursor::MessageCursor(McapReader& reader, MessageFilter filter)
    : reader_(&reader), filter_(std::move(filter)) {
  if (!filter_.topics.empty()) wanted_channels_.assign(65536, -1);
  const auto& sources = reader_->sources_;
  for (std::size_t i = 0; i < sources.size(); ++i) {
    const ChunkIndex& index = sources[i].index;
    if (index.message_end_time < filter_.start_time ||
        index.message_start_time > filter_.end_time) {
      continue;
    }
    if (!filter_.topics.empty() && !index.message_index_offsets.empty()) {
      const bool any =
          std::any_of(index.message_index_offsets.begin(), index.message_index_offsets.end(),
                      [this](const auto& entry) {
                        return !reader_->channels_.contains(entry.first) || wanted(entry.first);
                      });
      if (!any) continue;
    }
    source_order_.push_back(i);
  }
  if (filter_.order == ReadOrder::kLogTime) {
    std::stable_sort(
        source_order_.begin(), source_order_.end(), [&sources](std::size_t a, std::size_t b) {
          return sources[a].index.message_start_time < sources[b].index.message_start_time;
        });
  }
}

bool MessageCursor::wanted(std::uint16_t channel_id) {
  if (filter_.topics.empty()) return true;
  std::int8_t& cached = wanted_channels_[channel_id];
  if (cached < 0) {
    const auto it = reader_->channels_.find(channel_id);
    if (it == reader_->channels_.end()) return false;  // not known yet: do not cache
    cached = std::find(filter_.topics.begin(), filter_.topics.end(), it->second.topic) !=
                     filter_.topics.end()
                 ? 1
                 : 0;
  }
  return cached == 1;
}

void MessageCursor::load_source(std::size_t order_index) {
  const std::size_t source_index = source_order_[order_index];
  const auto loaded =
      reader_->load(reader_->sources_[source_index], reader_->options_.on_corrupt_chunk);
  if (!loaded) return;
  std::uint64_t position_in_source = 0;
  reader_->for_each_record(*loaded, [&](std::uint8_t opcode, std::uint64_t position,
                                        ByteView content) {
    switch (static_cast<Opcode>(opcode)) {
      case Opcode::kSchema:
        reader_->register_schema(detail::parse_schema(content, position));
        return;
      case Opcode::kChannel:
        reader_->register_channel(detail::parse_channel(content, position));
        return;
      case Opcode::kMessage:
        break;
      default:
        return;
    }
    if (content.size() < detail::kMessageHeaderSize) {
      reader_->problem(reader_->path_.string() + ": Message record shorter than its header in " +
                       "the chunk at offset " + std::to_string(loaded->file_offset));
      return;
    }
    const std::uint16_t channel_id = static_cast<std::uint16_t>(content[0] | (content[1] << 8));
    std::uint64_t log_time = 0;
    for (int i = 0; i < 8; ++i) log_time |= static_cast<std::uint64_t>(content[6 + i]) << (8 * i);
    if (log_time < filter_.start_time || log_time > filter_.end_time) return;
    if (!reader_->channels_.contains(channel_id)) {
      reader_->problem(reader_->path_.string() + ": message on unknown channel id " +
                       std::to_string(channel_id) + " in the chunk at offset " +
                       std::to_string(loaded->file_offset) + "; skipped");
      return;
    }
    if (!wanted(channel_id)) return;
    Entry entry{
        log_time,      order_index, position_in_source++, loaded, position + kRecordPrefixSize,
        content.size()};
    if (filter_.order == ReadOrder::kLogTime) {
      heap_.push(std::move(entry));
    } else {
      fifo_.push_back(std::move(entry));
    }
  });
}

std::optional<MessageView> MessageCursor::next() {
  Entry entry;
  if (filter_.order == ReadOrder::kFile) {
    while (fifo_.empty() && next_source_ < source_order_.size()) load_source(next_source_++);
    if (fifo_.empty()) return std::nullopt;
    entry = std::move(fifo_.front());
    fifo_.pop_front();
  } else {
    // Load every source that may hold a message earlier than the earliest one buffered.
    const auto& sources = reader_->sources_;
    while (next_source_ < source_order_.size() &&
           (heap_.empty() || sources[source_order_[next_source_]].index.message_start_time <=
                                 heap_.top().log_time)) {
      load_source(next_source_++);
    }
    if (heap_.empty()) return std::nullopt;
    entry = heap_.top();
    heap_.pop();
  }
  current_ = entry.chunk;
  MessageView view;
  view.message = detail::parse_message(
      current_->records.subspan(entry.record_offset, entry.record_length), entry.record_offset);
  view.channel = &reader_->channels_.at(view.message.channel_id);
  const auto schema = reader_->schemas_.find(view.channel->schema_id);
  view.schema = schema == reader_->schemas_.end() ? nullptr : &schema->second;
  return view;
}

}  // namespace vigor::mcap
