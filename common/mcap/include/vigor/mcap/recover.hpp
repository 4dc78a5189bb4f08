#pragma once
// recover(): rebuilds a valid, indexed MCAP file (with summary) from a truncated or damaged one.
// Every message of every intact chunk (and any message outside chunks) is copied, in file
// order, with its schema and channel ids; chunks failing their CRC are skipped and reported.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>
#include <vigor/mcap/writer.hpp>

namespace vigor::mcap {

struct RecoverOptions {
  // Compression of the output; default: that of the input's first chunk (zstd if it has none).
  std::optional<Compression> compression;
  WriterOptions writer;  // chunking of the output (profile/library are taken from the input)
};

struct RecoverReport {
  std::uint64_t messages = 0;
  std::uint64_t channels = 0;
  std::uint64_t input_chunks = 0;
  bool input_was_truncated = false;
  bool input_had_summary = false;
  std::uint64_t input_readable_bytes = 0;
  std::uint64_t input_size = 0;
  std::uint64_t output_size = 0;
  std::vector<std::string> problems;
};

// Throws std::invalid_argument if `in` and `out` are the same file, McapError if `in` is not
// MCAP, WriteError if `out` cannot be written.
RecoverReport recover(const std::filesystem::path& in, const std::filesystem::path& out,
                      const RecoverOptions& options = {});

}  // namespace vigor::mcap
