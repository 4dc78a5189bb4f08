#pragma once
// Chunk compression: "" (none), "lz4" (LZ4 frame format) or "zstd", per the MCAP registry.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>
#include <vigor/mcap/records.hpp>

namespace vigor::mcap {

enum class Compression { kNone, kLz4, kZstd };

// The name stored in the Chunk record: "", "lz4" or "zstd".
std::string_view compression_name(Compression compression);
// Parses a command-line or file name: "none"/"" , "lz4", "zstd"; throws std::invalid_argument.
Compression parse_compression(std::string_view name);

// Compresses `input` into `output` (replaced). `level`: zstd level, or lz4 frame level
// (0 = fast default); ignored for kNone.
void compress(Compression compression, int level, ByteView input, Bytes& output);

// Decompresses `input` into `output` (replaced), which must come out exactly `uncompressed_size`
// bytes long. Throws McapError naming `compression_name_in_file` on failure or unknown names.
void decompress(std::string_view compression_name_in_file, ByteView input,
                std::uint64_t uncompressed_size, Bytes& output);

}  // namespace vigor::mcap
