# vigor_mcap: MCAP file writer, reader and recovery (no DDS inside), written from the MCAP
# specification (foxglove/mcap website/docs/spec/index.md).
vigor_add_library(vigor_mcap
  SOURCES
    src/compression.cpp
    src/crc32.cpp
    src/file_info.cpp
    src/file_sink.cpp
    src/message_cursor.cpp
    src/mapped_file.cpp
    src/reader.cpp
    src/record_codec.cpp
    src/recover.cpp
    src/verify.cpp
    src/writer.cpp
  DEPS PkgConfig::ZSTD PkgConfig::LZ4 spdlog::spdlog
)
