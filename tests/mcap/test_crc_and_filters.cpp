// Corruption is detected and reported clearly; topic and time filters select the right messages.

#include <gtest/gtest.h>

#include <random>
#include <vigor/mcap/crc32.hpp>
#include <vigor/mcap/errors.hpp>
#include <vigor/mcap/reader.hpp>
#include <vigor/mcap/recover.hpp>
#include <vigor/mcap/writer.hpp>

#include "test_support.hpp"

namespace vigor::mcap::test {
namespace {

// Three channels, 10 chunks of 30 messages; returns messages in log-time order.
std::vector<Written> write_three_topics(const std::filesystem::path& path,
                                        Compression compression) {
  WriterOptions options;
  options.compression = compression;
  options.chunk_size = 1 << 30;
  options.sync_on_chunk_close = false;
  McapWriter writer(path, options);
  const auto schema = writer.add_schema("vigor::test::Sample", "omgidl", kSampleIdl);
  const std::uint16_t channels[3] = {writer.add_channel("/a", "cdr", schema),
                                     writer.add_channel("/b", "cdr", schema),
                                     writer.add_channel("/c", "cdr", schema)};
  std::vector<Written> written;
  for (std::uint32_t n = 0; n < 300; ++n) {
    const std::uint16_t channel = channels[n % 3];
    // Channel /c lags by 25 ms (a slow subscriber): log times are not monotonic in the file,
    // so chunks overlap in time and the reader has to merge them.
    const Timestamp t = 1'000'000ull * n + (channel == channels[2] ? 25'000'000ull : 0);
    Written w{channel, n, t, t, payload(channel, n)};
    writer.write(Message{w.channel_id, w.sequence, w.log_time, w.publish_time, w.data});
    written.push_back(std::move(w));
    if (n % 30 == 29) writer.flush();
  }
  writer.close();
  std::stable_sort(written.begin(), written.end(),
                   [](const Written& x, const Written& y) { return x.log_time < y.log_time; });
  return written;
}

TEST(Filters, LogTimeOrderAcrossOverlappingChunks) {
  ScratchDir dir;
  const auto written = write_three_topics(dir / "f.mcap", Compression::kZstd);
  McapReader reader(dir / "f.mcap");
  const auto read = read_all(reader);
  ASSERT_EQ(read.size(), written.size());
  for (std::size_t i = 0; i < read.size(); ++i) {
    ASSERT_EQ(read[i].log_time, written[i].log_time) << i;
    if (i > 0) {
      ASSERT_LE(read[i - 1].log_time, read[i].log_time);
    }
  }
  MessageFilter file_order;
  file_order.order = ReadOrder::kFile;
  const auto in_file = read_all(reader, file_order);
  ASSERT_EQ(in_file.size(), 300u);
  for (std::uint32_t n = 0; n < 300; ++n) ASSERT_EQ(in_file[n].sequence, n);
}

TEST(Filters, TopicAndTimeRange) {
  ScratchDir dir;
  const auto written = write_three_topics(dir / "f.mcap", Compression::kLz4);
  for (const bool scan : {false, true}) {
    ReaderOptions options;
    options.force_scan = scan;
    McapReader reader(dir / "f.mcap", options);
    MessageFilter filter;
    filter.topics = {"/b", "/c"};
    filter.start_time = 100'000'000;
    filter.end_time = 200'000'000;  // inclusive
    const auto read = read_all(reader, filter);
    std::vector<Written> expected;
    for (const Written& w : written) {
      if (w.channel_id != 1 && w.log_time >= filter.start_time && w.log_time <= filter.end_time) {
        expected.push_back(w);
      }
    }
    ASSERT_FALSE(expected.empty());
    ASSERT_EQ(read.size(), expected.size());
    for (std::size_t i = 0; i < read.size(); ++i) ASSERT_TRUE(same(read[i], expected[i])) << i;

    MessageFilter nothing;
    nothing.topics = {"/does/not/exist"};
    EXPECT_TRUE(read_all(reader, nothing).empty());
    MessageFilter late;
    late.start_time = 10'000'000'000ull;
    EXPECT_TRUE(read_all(reader, late).empty());
  }
}

// Offset of a byte in the middle of chunk `k`'s compressed records.
std::uint64_t inside_chunk(const std::filesystem::path& path, std::size_t k) {
  McapReader reader(path);
  const ChunkIndex chunk = reader.chunk_indexes().at(k);
  return chunk.chunk_start_offset + chunk.chunk_length - chunk.compressed_size / 2;
}

TEST(Crc, CorruptChunkIsReportedOrSkipped) {
  for (const Compression compression : {Compression::kNone, Compression::kZstd}) {
    SCOPED_TRACE(std::string(compression_name(compression)));
    ScratchDir dir;
    const auto path = dir / "c.mcap";
    write_three_topics(path, compression);
    const std::uint64_t offset = inside_chunk(path, 4);
    auto bytes = read_file(path);
    bytes[offset] ^= 0x5A;
    write_file(path, bytes.data(), bytes.size());

    {
      McapReader reader(path);  // the summary is intact: opening works
      try {
        read_all(reader);
        FAIL() << "corruption not detected";
      } catch (const McapError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("c.mcap"), std::string::npos) << what;
        EXPECT_NE(what.find("chunk at offset"), std::string::npos) << what;
        if (compression == Compression::kNone) {
          EXPECT_NE(dynamic_cast<const CrcError*>(&e), nullptr) << what;
          EXPECT_NE(what.find("CRC mismatch"), std::string::npos) << what;
        }
      }
    }
    {
      ReaderOptions options;
      options.on_corrupt_chunk = CorruptChunkPolicy::kSkip;
      McapReader reader(path, options);
      EXPECT_EQ(read_all(reader).size(), 270u);  // all but the 30 of chunk 4
      ASSERT_EQ(reader.problems().size(), 1u);
      EXPECT_NE(reader.problems()[0].find("skipped"), std::string::npos);
    }
    {
      McapReader reader(path);
      const auto problems = reader.verify();
      EXPECT_GE(problems.size(), 2u);  // the chunk and the data-section CRC
      bool data_crc = false;
      for (const auto& p : problems) data_crc |= p.find("data section CRC") != std::string::npos;
      EXPECT_TRUE(data_crc);
    }
    // recover keeps everything else.
    const RecoverReport report = recover(path, dir / "fixed.mcap");
    EXPECT_EQ(report.messages, 270u);
    McapReader fixed(dir / "fixed.mcap");
    EXPECT_TRUE(fixed.verify().empty());
  }
}

TEST(Crc, CorruptSummaryFallsBackToScanOrThrows) {
  ScratchDir dir;
  const auto path = dir / "s.mcap";
  write_three_topics(path, Compression::kZstd);
  auto bytes = read_file(path);
  // Change one byte of the summary (a letter of the first Schema name).
  std::uint64_t summary_start = 0;
  std::memcpy(&summary_start, bytes.data() + bytes.size() - 8 - 20, 8);
  bytes[summary_start + 20] ^= 0x01;
  write_file(path, bytes.data(), bytes.size());
  try {
    McapReader reader(path);
    FAIL() << "summary corruption not detected";
  } catch (const CrcError& e) {
    EXPECT_NE(std::string(e.what()).find("summary CRC mismatch"), std::string::npos) << e.what();
  }
  ReaderOptions options;
  options.on_corrupt_chunk = CorruptChunkPolicy::kSkip;
  McapReader reader(path, options);
  EXPECT_FALSE(reader.indexed());
  EXPECT_EQ(read_all(reader).size(), 300u);
}

TEST(Crc, DataSectionCorruptionOutsideChunksIsFoundByVerify) {
  ScratchDir dir;
  const auto path = dir / "d.mcap";
  write_three_topics(path, Compression::kZstd);
  auto bytes = read_file(path);
  bytes[8 + 9 + 4 + 4 + 2] ^= 0x20;  // a letter of the Header's library string
  write_file(path, bytes.data(), bytes.size());
  McapReader reader(path);
  EXPECT_EQ(read_all(reader).size(), 300u);
  const auto problems = reader.verify();
  ASSERT_EQ(problems.size(), 1u);
  EXPECT_NE(problems[0].find("data section CRC mismatch"), std::string::npos) << problems[0];
}

TEST(Crc, WrongMessageIndexIsFoundByVerify) {
  // Message indexes carry no CRC; verify() checks them against the chunk content.
  ScratchDir dir;
  const auto path = dir / "i.mcap";
  write_three_topics(path, Compression::kZstd);
  std::uint64_t index_offset = 0;
  {
    McapReader reader(path);
    index_offset = reader.chunk_indexes().at(2).message_index_offsets.at(2);
  }
  auto bytes = read_file(path);
  bytes[index_offset + kRecordPrefixSize + 2 + 4] ^= 0x01;  // first entry's log time
  write_file(path, bytes.data(), bytes.size());
  McapReader reader(path);
  EXPECT_EQ(read_all(reader).size(), 300u);  // reading does not depend on message indexes
  const auto problems = reader.verify();
  ASSERT_FALSE(problems.empty());
  bool found = false;
  for (const auto& p : problems) found |= p.find("MessageIndex of channel 2") != std::string::npos;
  EXPECT_TRUE(found) << problems.front();
}

// Bit-at-a-time CRC-32, the definition itself.
std::uint32_t reference_crc32(std::span<const std::uint8_t> bytes) {
  std::uint32_t crc = 0xFFFFFFFFu;
  for (const std::uint8_t b : bytes) {
    crc ^= b;
    for (int bit = 0; bit < 8; ++bit) crc = (crc >> 1) ^ ((crc & 1u) ? 0xEDB88320u : 0u);
  }
  return ~crc;
}

TEST(Crc, AgreesWithTheDefinitionForAllLengthsAndAlignments) {
  // Covers the table path and the carry-less-multiplication path (>= 64 bytes) and their seams.
  std::mt19937 rng(7);
  std::vector<std::uint8_t> data(5000);
  for (auto& b : data) b = static_cast<std::uint8_t>(rng());
  for (std::size_t offset = 0; offset < 16; ++offset) {
    for (std::size_t length = 0; length + offset <= data.size();
         length += (length < 300 ? 1 : 611)) {
      const auto bytes = std::span(data).subspan(offset, length);
      ASSERT_EQ(crc32(bytes), reference_crc32(bytes)) << offset << " " << length;
    }
  }
}

TEST(Crc, MatchesTheStandardCheckValue) {
  const std::string text = "123456789";
  EXPECT_EQ(crc32({reinterpret_cast<const std::uint8_t*>(text.data()), text.size()}), 0xCBF43926u);
  Crc32 incremental;  // split at every length: same result as in one go
  std::vector<std::uint8_t> data(1000);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i * 31 + 7);
  const std::uint32_t whole = crc32(data);
  for (std::size_t split : {0u, 1u, 7u, 8u, 9u, 500u, 999u}) {
    Crc32 c;
    c.update(std::span(data).first(split));
    c.update(std::span(data).subspan(split));
    EXPECT_EQ(c.value(), whole) << split;
  }
}

}  // namespace
}  // namespace vigor::mcap::test
