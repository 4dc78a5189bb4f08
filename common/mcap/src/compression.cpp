#include <lz4frame.h>
#include <zstd.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vigor/mcap/compression.hpp>
#include <vigor/mcap/errors.hpp>

namespace vigor::mcap {

std::string_view compression_name(Compression compression) {
  switch (compression) {
    case Compression::kNone:
      return "";
    case Compression::kLz4:
      return "lz4";
    case Compression::kZstd:
      return "zstd";
  }
  return "";
}

Compression parse_compression(std::string_view name) {
  if (name.empty() || name == "none") return Compression::kNone;
  if (name == "lz4") return Compression::kLz4;
  if (name == "zstd") return Compression::kZstd;
  throw std::invalid_argument("unknown compression '" + std::string(name) +
                              "': expected zstd, lz4 or none");
}

namespace {

void compress_zstd(int level, ByteView input, Bytes& output) {
  // One context per thread: creating a ZSTD_CCtx costs more than compressing a small chunk.
  thread_local std::unique_ptr<ZSTD_CCtx, decltype(&ZSTD_freeCCtx)> context(ZSTD_createCCtx(),
                                                                            &ZSTD_freeCCtx);
  output.resize(ZSTD_compressBound(input.size()));
  const std::size_t n = ZSTD_compressCCtx(context.get(), output.data(), output.size(), input.data(),
                                          input.size(), level);
  if (ZSTD_isError(n)) {
    throw McapError(std::string("zstd compression failed: ") + ZSTD_getErrorName(n));
  }
  output.resize(n);
}

void compress_lz4(int level, ByteView input, Bytes& output) {
  LZ4F_preferences_t preferences{};
  preferences.frameInfo.blockSizeID = LZ4F_max4MB;
  preferences.frameInfo.contentSize = input.size();  // lets readers size their buffer
  preferences.compressionLevel = level;
  output.resize(LZ4F_compressFrameBound(input.size(), &preferences));
  const std::size_t n =
      LZ4F_compressFrame(output.data(), output.size(), input.data(), input.size(), &preferences);
  if (LZ4F_isError(n)) {
    throw McapError(std::string("lz4 compression failed: ") + LZ4F_getErrorName(n));
  }
  output.resize(n);
}

void decompress_zstd(ByteView input, std::uint64_t uncompressed_size, Bytes& output) {
  thread_local std::unique_ptr<ZSTD_DCtx, decltype(&ZSTD_freeDCtx)> context(ZSTD_createDCtx(),
                                                                            &ZSTD_freeDCtx);
  output.resize(uncompressed_size);
  const std::size_t n =
      ZSTD_decompressDCtx(context.get(), output.data(), output.size(), input.data(), input.size());
  if (ZSTD_isError(n)) {
    throw McapError(std::string("zstd decompression failed: ") + ZSTD_getErrorName(n));
  }
  if (n != uncompressed_size) {
    throw McapError("zstd decompression gave " + std::to_string(n) + " bytes, chunk says " +
                    std::to_string(uncompressed_size));
  }
}

void decompress_lz4(ByteView input, std::uint64_t uncompressed_size, Bytes& output) {
  LZ4F_dctx* raw = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION))) {
    throw McapError("lz4: cannot create a decompression context");
  }
  std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> context(
      raw, &LZ4F_freeDecompressionContext);
  output.resize(uncompressed_size);
  std::size_t in_done = 0;
  std::size_t out_done = 0;
  std::size_t hint = 1;
  while (hint != 0 && in_done < input.size()) {
    std::size_t in_size = input.size() - in_done;
    std::size_t out_size = output.size() - out_done;
    hint = LZ4F_decompress(context.get(), output.data() + out_done, &out_size,
                           input.data() + in_done, &in_size, nullptr);
    if (LZ4F_isError(hint)) {
      throw McapError(std::string("lz4 decompression failed: ") + LZ4F_getErrorName(hint));
    }
    in_done += in_size;
    out_done += out_size;
    if (in_size == 0 && out_size == 0) break;  // no progress: output full or input exhausted
  }
  if (hint != 0) throw McapError("lz4 decompression: frame is incomplete");
  if (out_done != uncompressed_size) {
    throw McapError("lz4 decompression gave " + std::to_string(out_done) + " bytes, chunk says " +
                    std::to_string(uncompressed_size));
  }
}

}  // namespace

void compress(Compression compression, int level, ByteView input, Bytes& output) {
  switch (compression) {
    case Compression::kNone:
      output.assign(input.begin(), input.end());
      return;
    case Compression::kLz4:
      compress_lz4(level, input, output);
      return;
    case Compression::kZstd:
      compress_zstd(level, input, output);
      return;
  }
}

void decompress(std::string_view name, ByteView input, std::uint64_t uncompressed_size,
                Bytes& output) {
  if (name.empty()) {
    if (input.size() != uncompressed_size) {
      throw McapError("uncompressed chunk holds " + std::to_string(input.size()) +
                      " bytes, chunk says " + std::to_string(uncompressed_size));
    }
    output.assign(input.begin(), input.end());
  } else if (name == "zstd") {
    decompress_zstd(input, uncompressed_size, output);
  } else if (name == "lz4") {
    decompress_lz4(input, uncompressed_size, output);
  } else {
    throw McapError("unsupported chunk compression '" + std::string(name) +
                    "' (supported: zstd, lz4, none)");
  }
}

}  // namespace vigor::mcap
