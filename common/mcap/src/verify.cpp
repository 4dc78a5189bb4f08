// McapReader::verify(): every CRC, and every MessageIndex against the chunk it indexes.
#include <algorithm>
#include <vigor/mcap/crc32.hpp>
#include <vigor/mcap/errors.hpp>
#include <vigor/mcap/reader.hpp>

#include "loaded_chunk.hpp"
#include "mapped_file.hpp"
#include "record_codec.hpp"

namespace vigor::mcap {

using detail::hex32;
using detail::kFooterRecordSize;
using detail::record_at;

// ---------------------------------------------------------------------------------------------
// Verification

void McapReader::verify_message_indexes(
    const Source& source,
    const std::map<std::uint64_t, std::pair<std::uint16_t, Timestamp>>& messages) {
  const ByteView bytes = file_->bytes();
  const std::string chunk =
      path_.string() + ": chunk at offset " + std::to_string(source.index.chunk_start_offset);
  std::uint64_t indexed = 0;
  for (const auto& [channel_id, offset] : source.index.message_index_offsets) {
    if (offset == 0) continue;  // indexed from content: the file has no MessageIndex for it
    const auto record = record_at(bytes, offset);
    if (!record || record->opcode != static_cast<std::uint8_t>(Opcode::kMessageIndex)) {
      problem(chunk + ": no MessageIndex record at offset " + std::to_string(offset) +
              " for channel " + std::to_string(channel_id));
      continue;
    }
    MessageIndex index;
    try {
      index = detail::parse_message_index(record->content, offset + kRecordPrefixSize);
    } catch (const McapError& e) {
      problem(chunk + ": " + e.what());
      continue;
    }
    for (const MessageIndexEntry& e : index.records) {
      const auto it = messages.find(e.offset);
      if (index.channel_id != channel_id || it == messages.end() ||
          it->second.first != channel_id || it->second.second != e.log_time) {
        problem(chunk + ": MessageIndex of channel " + std::to_string(channel_id) +
                " has an entry (log time " + std::to_string(e.log_time) + ", offset " +
                std::to_string(e.offset) + ") that matches no message of that channel");
        break;
      }
    }
    indexed += index.records.size();
  }
  const bool has_indexes =
      std::any_of(source.index.message_index_offsets.begin(),
                  source.index.message_index_offsets.end(), [](const auto& e) { return e.second; });
  if (has_indexes && indexed != messages.size()) {
    problem(chunk + ": its MessageIndex records list " + std::to_string(indexed) +
            " messages, the chunk holds " + std::to_string(messages.size()));
  }
}

std::vector<std::string> McapReader::verify() {
  const ByteView bytes = file_->bytes();
  if (data_end_ && data_end_->data_section_crc != 0) {
    const std::uint32_t computed = crc32(bytes.first(data_end_offset_));
    if (computed != data_end_->data_section_crc) {
      problem(path_.string() + ": data section CRC mismatch (DataEnd says " +
              hex32(data_end_->data_section_crc) + ", bytes 0.." +
              std::to_string(data_end_offset_) + " give " + hex32(computed) + ")");
    }
  }
  if (footer_ && footer_->summary_crc != 0 && footer_->summary_start != 0 && !indexed_) {
    // In indexed mode the summary CRC was checked on open.
    const std::uint64_t footer_offset = bytes.size() - kMagic.size() - kFooterRecordSize;
    if (footer_->summary_start <= footer_offset) {
      Crc32 crc;
      crc.update(bytes.subspan(footer_->summary_start, footer_offset - footer_->summary_start));
      crc.update(bytes.subspan(footer_offset, kRecordPrefixSize + 16));
      if (crc.value() != footer_->summary_crc) {
        problem(path_.string() + ": summary CRC mismatch (Footer says " +
                hex32(footer_->summary_crc) + ", computed " + hex32(crc.value()) + ")");
      }
    }
  }
  const bool validate = options_.validate_crcs;
  options_.validate_crcs = true;
  for (const Source& source : sources_) {
    const auto loaded = load(source, CorruptChunkPolicy::kSkip);
    if (!loaded) continue;
    // Message log time and channel by record offset, to check the MessageIndex records.
    std::map<std::uint64_t, std::pair<std::uint16_t, Timestamp>> messages;
    for_each_record(*loaded, [&](std::uint8_t opcode, std::uint64_t position, ByteView content) {
      if (opcode == static_cast<std::uint8_t>(Opcode::kMessage) &&
          content.size() >= detail::kMessageHeaderSize) {
        const Message m = detail::parse_message(content, position);
        messages[position] = {m.channel_id, m.log_time};
      }
    });
    if (source.is_chunk) verify_message_indexes(source, messages);
  }
  options_.validate_crcs = validate;
  return problems_;
}

}  // namespace vigor::mcap
