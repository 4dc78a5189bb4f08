// Crash safety: a file cut at any byte (kill -9, power loss) yields every message of every chunk
// completed before the cut, and recover() turns it back into a valid indexed file.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <vigor/mcap/errors.hpp>
#include <vigor/mcap/reader.hpp>
#include <vigor/mcap/recover.hpp>
#include <vigor/mcap/writer.hpp>

#include "test_support.hpp"

namespace vigor::mcap::test {
namespace {

constexpr std::uint32_t kMessagesPerChunk = 12;
constexpr std::uint32_t kChunks = 40;

// Writes kChunks chunks of kMessagesPerChunk messages each (two channels) and returns the
// messages in file order.
std::vector<Written> write_chunked(const std::filesystem::path& path, Compression compression) {
  WriterOptions options;
  options.compression = compression;
  options.chunk_size = 1 << 30;
  options.sync_on_chunk_close = false;
  McapWriter writer(path, options);
  const auto schema = writer.add_schema("vigor::test::Sample", "omgidl", kSampleIdl);
  const auto a = writer.add_channel("/a", "cdr", schema);
  const auto b = writer.add_channel("/b", "cdr", schema);
  std::vector<Written> written;
  std::uint32_t n = 0;
  for (std::uint32_t chunk = 0; chunk < kChunks; ++chunk) {
    for (std::uint32_t k = 0; k < kMessagesPerChunk; ++k, ++n) {
      const std::uint16_t channel = (n % 3 == 0) ? b : a;
      Written w{channel, n, 5000u + n * 1000u, 4000u + n * 1000u, payload(channel, n)};
      writer.write(Message{w.channel_id, w.sequence, w.log_time, w.publish_time, w.data});
      written.push_back(std::move(w));
    }
    writer.flush();
  }
  writer.close();
  return written;
}

class Truncation : public ::testing::TestWithParam<Compression> {};

TEST_P(Truncation, EveryCompleteChunkSurvivesACutAtAnyOffset) {
  ScratchDir dir;
  const auto full_path = dir / "full.mcap";
  const auto written = write_chunked(full_path, GetParam());
  const auto bytes = read_file(full_path);
  std::vector<ChunkIndex> chunks;
  {
    McapReader reader(full_path);
    chunks = reader.chunk_indexes();
  }
  ASSERT_EQ(chunks.size(), kChunks);

  const auto cut_path = dir / "cut.mcap";
  int cuts = 0;
  for (std::size_t cut = 0; cut < bytes.size(); cut += 997, ++cuts) {
    SCOPED_TRACE("cut at byte " + std::to_string(cut));
    write_file(cut_path, bytes.data(), cut);
    std::size_t complete = 0;
    while (complete < chunks.size() &&
           chunks[complete].chunk_start_offset + chunks[complete].chunk_length <= cut) {
      ++complete;
    }
    if (cut < kMagic.size()) {
      EXPECT_THROW(McapReader reader(cut_path), McapError);
      continue;
    }
    std::vector<Written> read;
    ASSERT_NO_THROW({
      McapReader reader(cut_path);
      EXPECT_TRUE(reader.truncated());
      EXPECT_FALSE(reader.problems().empty());
      read = read_all(reader);
      const FileInfo info = reader.info();
      EXPECT_EQ(info.message_count, complete * kMessagesPerChunk);
    });
    ASSERT_EQ(read.size(), complete * kMessagesPerChunk);
    for (std::size_t i = 0; i < read.size(); ++i) {
      ASSERT_TRUE(same(read[i], written[i])) << "message " << i;
    }
  }
  EXPECT_GT(cuts, 30);
}

TEST_P(Truncation, RecoverRebuildsAnIndexedFile) {
  ScratchDir dir;
  const auto full_path = dir / "full.mcap";
  const auto written = write_chunked(full_path, GetParam());
  const auto bytes = read_file(full_path);
  std::vector<ChunkIndex> chunks;
  {
    McapReader reader(full_path);
    chunks = reader.chunk_indexes();
  }
  // Cut in the middle of chunk 25: chunks 0..24 must come back.
  const std::size_t cut = chunks[25].chunk_start_offset + chunks[25].chunk_length / 2;
  write_file(dir / "cut.mcap", bytes.data(), cut);

  const RecoverReport report = recover(dir / "cut.mcap", dir / "fixed.mcap");
  EXPECT_TRUE(report.input_was_truncated);
  EXPECT_FALSE(report.input_had_summary);
  EXPECT_EQ(report.messages, 25u * kMessagesPerChunk);
  EXPECT_EQ(report.input_readable_bytes, chunks[25].chunk_start_offset);
  EXPECT_FALSE(report.problems.empty());

  McapReader fixed(dir / "fixed.mcap");
  EXPECT_TRUE(fixed.indexed());
  EXPECT_FALSE(fixed.truncated());
  ASSERT_TRUE(fixed.statistics().has_value());
  EXPECT_EQ(fixed.statistics()->message_count, 25u * kMessagesPerChunk);
  EXPECT_EQ(fixed.channels().size(), 2u);
  EXPECT_EQ(fixed.schemas().size(), 1u);
  EXPECT_EQ(fixed.channels().at(1).topic, "/a");  // ids kept
  EXPECT_NE(fixed.header().library.find("recovered"), std::string::npos);
  EXPECT_TRUE(fixed.verify().empty());
  const auto read = read_all(fixed);
  ASSERT_EQ(read.size(), 25u * kMessagesPerChunk);
  for (std::size_t i = 0; i < read.size(); ++i) ASSERT_TRUE(same(read[i], written[i]));
  const FileInfo info = fixed.info();
  ASSERT_EQ(info.compression.size(), 1u);
  EXPECT_EQ(info.compression[0].compression, compression_name(GetParam()));
}

INSTANTIATE_TEST_SUITE_P(Compressions, Truncation,
                         ::testing::Values(Compression::kNone, Compression::kLz4,
                                           Compression::kZstd),
                         [](const auto& info) {
                           return info.param == Compression::kNone
                                      ? std::string("none")
                                      : std::string(compression_name(info.param));
                         });

TEST(Recover, RefusesToOverwriteItsInput) {
  ScratchDir dir;
  write_chunked(dir / "a.mcap", Compression::kZstd);
  EXPECT_THROW(recover(dir / "a.mcap", dir / "a.mcap"), std::invalid_argument);
}

TEST(Recover, CompleteFileComesBackIdenticalInContent) {
  ScratchDir dir;
  const auto written = write_chunked(dir / "a.mcap", Compression::kZstd);
  RecoverOptions options;
  options.compression = Compression::kLz4;
  const RecoverReport report = recover(dir / "a.mcap", dir / "b.mcap", options);
  EXPECT_FALSE(report.input_was_truncated);
  EXPECT_TRUE(report.input_had_summary);
  EXPECT_TRUE(report.problems.empty());
  McapReader reader(dir / "b.mcap");
  EXPECT_EQ(reader.info().compression.at(0).compression, "lz4");
  const auto read = read_all(reader);
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) ASSERT_TRUE(same(read[i], written[i]));
}

TEST(Truncation, KilledWriterLeavesEveryClosedChunkReadable) {
  // The writer process dies without close(): nothing after the last closed chunk is written.
  ScratchDir dir;
  const auto path = dir / "killed.mcap";
  // A bare fork, not a ChildProcess: the writer runs in this test's code and must die with its
  // buffers unwritten.
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    WriterOptions options;
    options.chunk_size = 1 << 30;
    McapWriter writer(path, options);
    const auto channel = writer.add_channel("/a", "cdr", 0);
    for (std::uint32_t i = 0; i < 50; ++i) {
      const auto data = payload(channel, i);
      writer.write(Message{channel, i, i, i, data});
      if (i % 10 == 9) writer.flush();
    }
    const auto data = payload(channel, 50);
    writer.write(Message{channel, 50, 50, 50, data});  // stays in the open chunk
    ::_exit(0);                                        // no destructor, no close: as after kill -9
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  McapReader reader(path);
  EXPECT_FALSE(reader.indexed());
  EXPECT_TRUE(reader.truncated());
  const auto read = read_all(reader);
  ASSERT_EQ(read.size(), 50u);
  for (std::uint32_t i = 0; i < 50; ++i) {
    EXPECT_EQ(read[i].sequence, i);
    EXPECT_EQ(read[i].data, payload(1, i));
  }
}

}  // namespace
}  // namespace vigor::mcap::test
