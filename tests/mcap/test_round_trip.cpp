// Round trip through McapWriter and McapReader: many messages over many chunks, for each
// compression, read back through the summary and by a linear scan.

#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <thread>
#include <vigor/mcap/errors.hpp>
#include <vigor/mcap/reader.hpp>
#include <vigor/mcap/writer.hpp>

#include "test_support.hpp"

namespace vigor::mcap::test {
namespace {

constexpr std::uint32_t kMessagesPerChannel = 1500;

std::vector<Written> write_sample_file(const std::filesystem::path& path, Compression compression,
                                       std::uint64_t chunk_size) {
  WriterOptions options;
  options.compression = compression;
  options.chunk_size = chunk_size;
  options.sync_on_chunk_close = false;
  McapWriter writer(path, options);
  const std::uint16_t schema = writer.add_schema("vigor::test::Sample", "omgidl", kSampleIdl);
  const std::uint16_t a =
      writer.add_channel("/camera/image", "cdr", schema, {{"reliability", "best_effort"}});
  const std::uint16_t b = writer.add_channel("/robot/screw", "cdr", schema);
  std::vector<Written> written;
  for (std::uint32_t i = 0; i < kMessagesPerChannel; ++i) {
    for (const std::uint16_t channel : {a, b}) {
      // Channel b runs at 2.5x the rate of a: interleaved, increasing log times.
      const Timestamp t =
          channel == a ? 1'000'000'000ull + i * 10'000'000ull : 1'000'000'000ull + i * 4'000'000ull;
      Written w{channel, i, t, t - 1000, payload(channel, i)};
      writer.write(Message{w.channel_id, w.sequence, w.log_time, w.publish_time, w.data});
      written.push_back(std::move(w));
    }
  }
  writer.close();
  std::stable_sort(written.begin(), written.end(),
                   [](const Written& x, const Written& y) { return x.log_time < y.log_time; });
  return written;
}

class RoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(RoundTrip, EveryMessageComesBackInLogTimeOrder) {
  ScratchDir dir;
  const auto path = dir / "round_trip.mcap";
  const auto written = write_sample_file(path, GetParam(), 64 * 1024);

  for (const bool scan : {false, true}) {
    SCOPED_TRACE(scan ? "linear scan" : "indexed");
    ReaderOptions options;
    options.force_scan = scan;
    McapReader reader(path, options);
    EXPECT_EQ(reader.indexed(), !scan);
    EXPECT_FALSE(reader.truncated());
    EXPECT_TRUE(reader.problems().empty());
    EXPECT_GT(reader.chunk_count(), 10u);
    EXPECT_EQ(reader.header().library, "vigor-dds");
    EXPECT_EQ(reader.header().profile, "");

    const auto read = read_all(reader);
    ASSERT_EQ(read.size(), written.size());
    for (std::size_t i = 0; i < read.size(); ++i) {
      ASSERT_EQ(read[i].log_time, written[i].log_time) << "at " << i;
      ASSERT_TRUE(same(read[i], written[i])) << "message " << i << " differs";
    }
    ASSERT_EQ(reader.schemas().size(), 1u);
    const Schema& schema = reader.schemas().begin()->second;
    EXPECT_EQ(schema.name, "vigor::test::Sample");
    EXPECT_EQ(schema.encoding, "omgidl");
    EXPECT_EQ(std::string(schema.data.begin(), schema.data.end()), kSampleIdl);
    ASSERT_EQ(reader.channels().size(), 2u);
    EXPECT_EQ(reader.channels().at(1).metadata.at("reliability"), "best_effort");
    EXPECT_EQ(reader.channels().at(1).message_encoding, "cdr");
    EXPECT_TRUE(reader.verify().empty());
  }
}

TEST_P(RoundTrip, InfoReportsCountsRatesAndCompression) {
  ScratchDir dir;
  const auto path = dir / "info.mcap";
  write_sample_file(path, GetParam(), 64 * 1024);
  for (const bool scan : {false, true}) {
    ReaderOptions options;
    options.force_scan = scan;
    McapReader reader(path, options);
    const FileInfo info = reader.info();
    EXPECT_EQ(info.message_count, 2 * kMessagesPerChannel);
    EXPECT_EQ(info.start_time, 1'000'000'000ull);
    EXPECT_EQ(info.end_time, 1'000'000'000ull + (kMessagesPerChannel - 1) * 10'000'000ull);
    EXPECT_EQ(info.file_size, std::filesystem::file_size(path));
    ASSERT_EQ(info.channels.size(), 2u);
    EXPECT_EQ(info.channels[0].topic, "/camera/image");
    EXPECT_EQ(info.channels[0].schema_name, "vigor::test::Sample");
    EXPECT_EQ(info.channels[0].message_count, kMessagesPerChannel);
    EXPECT_NEAR(info.channels[0].frequency_hz, 100.0, 1e-9);
    EXPECT_NEAR(info.channels[1].frequency_hz, 250.0, 1e-9);
    std::uint64_t payload_bytes = 0;
    for (std::uint32_t i = 0; i < kMessagesPerChannel; ++i) {
      payload_bytes += kRecordPrefixSize + 22 + payload(1, i).size();
    }
    EXPECT_EQ(info.channels[0].uncompressed_bytes, payload_bytes);
    ASSERT_EQ(info.compression.size(), 1u);
    EXPECT_EQ(info.compression[0].compression, compression_name(GetParam()));
    EXPECT_EQ(info.compression[0].chunk_count, info.chunk_count);
    if (GetParam() == Compression::kNone) {
      EXPECT_EQ(info.compression[0].compressed_bytes, info.compression[0].uncompressed_bytes);
    } else {
      // The payloads are periodic ramps: any real compressor shrinks them.
      EXPECT_LT(info.compression[0].compressed_bytes, info.compression[0].uncompressed_bytes);
    }
    EXPECT_NEAR(info.channels[0].compressed_bytes + info.channels[1].compressed_bytes,
                static_cast<double>(info.compression[0].compressed_bytes), 1.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Compressions, RoundTrip,
                         ::testing::Values(Compression::kNone, Compression::kLz4,
                                           Compression::kZstd),
                         [](const auto& info) {
                           return info.param == Compression::kNone
                                      ? std::string("none")
                                      : std::string(compression_name(info.param));
                         });

TEST(Writer, ChunksCloseOnAgeFromWritesAndFromTheTimerCall) {
  ScratchDir dir;
  auto now = std::chrono::steady_clock::time_point{};
  WriterOptions options;
  options.chunk_size = 1 << 30;  // never by size
  options.chunk_max_age = std::chrono::seconds(1);
  options.sync_on_chunk_close = false;
  options.clock = [&now] { return now; };
  McapWriter writer(dir / "age.mcap", options);
  const auto channel = writer.add_channel("/t", "cdr", 0);
  const std::vector<std::uint8_t> data(100, 1);
  const auto header_bytes = writer.bytes_written();

  writer.write(Message{channel, 0, 1, 1, data});
  now += std::chrono::milliseconds(500);
  writer.write(Message{channel, 1, 2, 2, data});
  EXPECT_EQ(writer.stats().chunk_count, 0u);
  EXPECT_FALSE(writer.flush_if_older_than(std::chrono::seconds(1)));
  now += std::chrono::milliseconds(600);  // the chunk is now 1.1 s old
  EXPECT_TRUE(writer.flush_if_older_than(std::chrono::seconds(1)));
  EXPECT_EQ(writer.stats().chunk_count, 1u);
  EXPECT_GT(writer.bytes_written(), header_bytes);
  EXPECT_FALSE(writer.flush_if_older_than(std::chrono::seconds(0)));  // nothing buffered

  writer.write(Message{channel, 2, 3, 3, data});
  now += std::chrono::seconds(2);
  writer.write(Message{channel, 3, 4, 4, data});  // closes the 2 s old chunk itself
  EXPECT_EQ(writer.stats().chunk_count, 2u);
  EXPECT_EQ(writer.stats().bytes_buffered, 0u);
  writer.close();

  McapReader reader(dir / "age.mcap");
  EXPECT_EQ(reader.chunk_count(), 2u);
  EXPECT_EQ(read_all(reader).size(), 4u);
}

TEST(Writer, ChunkClosesAtSizeThresholdAndReportsStats) {
  ScratchDir dir;
  WriterOptions options;
  options.compression = Compression::kNone;
  options.chunk_size = 10'000;
  options.sync_on_chunk_close = false;
  McapWriter writer(dir / "size.mcap", options);
  const auto channel = writer.add_channel("/t", "cdr", 0);
  const std::vector<std::uint8_t> data(1000, 7);
  for (int i = 0; i < 25; ++i) {
    writer.write(Message{channel, static_cast<std::uint32_t>(i), 100u + i, 100u + i, data});
  }
  // 1031 bytes per record: the 10th record crosses 10,000 bytes, twice in 25 messages.
  const WriterStats stats = writer.stats();
  EXPECT_EQ(stats.chunk_count, 2u);
  EXPECT_EQ(stats.message_count, 25u);
  EXPECT_EQ(stats.bytes_buffered, 5u * 1031u);
  EXPECT_EQ(*stats.first_log_time, 100u);
  EXPECT_EQ(*stats.last_log_time, 124u);
  writer.close();
  EXPECT_FALSE(writer.is_open());
  EXPECT_NO_THROW(writer.close());
  EXPECT_THROW(writer.write(Message{channel, 0, 0, 0, data}), std::logic_error);
  McapReader reader(dir / "size.mcap");
  EXPECT_EQ(reader.chunk_count(), 3u);
  EXPECT_EQ(reader.statistics()->message_count, 25u);
  EXPECT_EQ(reader.statistics()->channel_message_counts.at(channel), 25u);
}

TEST(Writer, RejectsUnknownChannelsAndConflictingIds) {
  ScratchDir dir;
  McapWriter writer(dir / "ids.mcap");
  const std::vector<std::uint8_t> data(4, 0);
  EXPECT_THROW(writer.write(Message{9, 0, 0, 0, data}), std::invalid_argument);
  EXPECT_THROW(writer.add_channel("/t", "cdr", 5), std::invalid_argument);
  const auto s = writer.add_schema("a::B", "omgidl", "struct B { int32 x; };");
  EXPECT_EQ(writer.add_schema("a::B", "omgidl", "struct B { int32 x; };"), s);
  Schema other{s, "a::C", "omgidl", {}};
  EXPECT_THROW(writer.add_schema(other), std::invalid_argument);
  const auto c = writer.add_channel("/t", "cdr", s);
  EXPECT_EQ(writer.add_channel("/t", "cdr", s), c);
  EXPECT_NE(writer.add_channel("/u", "cdr", s), c);
}

TEST(Writer, ConcurrentWritersAndTimerFlushLoseNothing) {
  // DDS listener threads write while the recorder's timer thread closes old chunks.
  ScratchDir dir;
  const auto path = dir / "threads.mcap";
  constexpr int kThreads = 4;
  constexpr std::uint32_t kEach = 500;
  {
    WriterOptions options;
    options.chunk_size = 32 * 1024;
    options.sync_on_chunk_close = false;
    McapWriter writer(path, options);
    std::vector<std::uint16_t> channels;
    for (int t = 0; t < kThreads; ++t) {
      channels.push_back(writer.add_channel("/t" + std::to_string(t), "cdr", 0));
    }
    std::atomic<bool> stop{false};
    std::thread timer([&] {
      while (!stop) writer.flush_if_older_than(std::chrono::nanoseconds(0));
    });
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t) {
      threads.emplace_back([&, t] {
        for (std::uint32_t i = 0; i < kEach; ++i) {
          const auto data = payload(channels[t], i);
          writer.write(Message{channels[t], i, i * 1000ull + t, i * 1000ull, data});
        }
      });
    }
    for (auto& thread : threads) thread.join();
    stop = true;
    timer.join();
    writer.close();
  }
  McapReader reader(path);
  EXPECT_TRUE(reader.verify().empty());
  std::map<std::uint16_t, std::uint32_t> next_sequence;
  for (const Written& w : read_all(reader)) {
    EXPECT_EQ(w.sequence, next_sequence[w.channel_id]++) << "channel " << w.channel_id;
    EXPECT_EQ(w.data, payload(w.channel_id, w.sequence));
  }
  for (const auto& [channel, count] : next_sequence) EXPECT_EQ(count, kEach) << channel;
  EXPECT_EQ(next_sequence.size(), static_cast<std::size_t>(kThreads));
}

TEST(Writer, EmptyFileIsValid) {
  ScratchDir dir;
  { McapWriter writer(dir / "empty.mcap"); }
  McapReader reader(dir / "empty.mcap");
  EXPECT_TRUE(reader.indexed());
  EXPECT_TRUE(reader.problems().empty());
  EXPECT_EQ(reader.info().message_count, 0u);
  EXPECT_TRUE(read_all(reader).empty());
}

TEST(Reader, RejectsFilesThatAreNotMcap) {
  ScratchDir dir;
  const std::string text = "this is not an mcap file at all";
  write_file(dir / "text.mcap", reinterpret_cast<const std::uint8_t*>(text.data()), text.size());
  try {
    McapReader reader(dir / "text.mcap");
    FAIL() << "expected McapError";
  } catch (const McapError& e) {
    EXPECT_NE(std::string(e.what()).find("text.mcap"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("magic"), std::string::npos) << e.what();
  }
  EXPECT_THROW(McapReader(dir / "missing.mcap"), McapError);
}

}  // namespace
}  // namespace vigor::mcap::test
