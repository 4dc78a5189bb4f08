// Independent check: files written by McapWriter (and one rebuilt by recover()) are read by
// Foxglove's @mcap/core readers and decoded by @foxglove/omgidl-serialization from the schema in
// the file, which must give back the field values serialized here by hand in CDR.
// Skips only when node is not installed.

#include <gtest/gtest.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <vigor/mcap/reader.hpp>
#include <vigor/mcap/recover.hpp>
#include <vigor/mcap/writer.hpp>

#include "test_support.hpp"
#include "vigor/test/run_command.hpp"

#ifndef VIGOR_MCAP_NPM_DIR
#error "VIGOR_MCAP_NPM_DIR must name the folder the npm packages go to"
#endif

namespace vigor::mcap::test {
namespace {

const std::string kTestDir = VIGOR_MCAP_TEST_SOURCE_DIR;
const std::string kNpmDir = VIGOR_MCAP_NPM_DIR;

struct CommandResult {
  int status;
  std::string output;
};

CommandResult run(const std::string& command) {
  const auto result = ::vigor::test::run_shell(command);
  return {result.exit_code(), result.output};
}

std::string quoted(const std::string& s) { return "'" + s + "'"; }

SampleValues sample(std::uint32_t i) {
  SampleValues s;
  s.seq = i;
  s.label = std::string(i % 5, 'x') + "frame" + std::to_string(i);  // varying length: alignment
  s.value = 0.5 * i - 3.25;
  s.x = 1.0 + i;
  s.y = -2.0 * i;
  s.z = 1e-3 * i;
  s.payload.assign(i % 7, static_cast<std::uint8_t>(200 + i));
  s.small = static_cast<std::int16_t>(-100 - static_cast<int>(i));
  return s;
}

constexpr std::uint32_t kSamples = 60;
constexpr std::uint32_t kPoints = 25;

void write_file_for_check(const std::filesystem::path& path, Compression compression) {
  WriterOptions options;
  options.compression = compression;
  options.chunk_size = 1024;  // several chunks
  McapWriter writer(path, options);
  const auto schema = writer.add_schema("vigor::test::Sample", "omgidl", kSampleIdl);
  const auto point_schema = writer.add_schema("vigor::test::Point", "omgidl", kSampleIdl);
  const auto samples =
      writer.add_channel("/sample", "cdr", schema, {{"qos", "reliable,keep_last(10)"}});
  const auto points = writer.add_channel("/point", "cdr", point_schema);
  for (std::uint32_t i = 0; i < kSamples; ++i) {
    const auto data = serialize_sample(sample(i));
    writer.write(Message{samples, i, 1'000'000'000ull + i * 10'000'000ull,
                         999'000'000ull + i * 10'000'000ull, data});
    if (i < kPoints) {
      CdrWriter w;
      w.f64(i * 0.25);
      w.f64(-1.0 * i);
      w.f64(42.0);
      writer.write(Message{points, i, 1'000'000'000ull + i * 10'000'000ull + 5,
                           1'000'000'000ull + i * 10'000'000ull + 5, w.bytes()});
    }
  }
  writer.close();
}

class NodeCheck : public ::testing::Test {
 protected:
  void SetUp() override {
    if (run("command -v node >/dev/null 2>&1").status != 0) {
      GTEST_SKIP() << "node is not installed: independent MCAP check skipped";
    }
    const CommandResult install =
        run(quoted(kTestDir + "/install_npm_deps.sh") + " " + quoted(kNpmDir) + " 2>&1");
    ASSERT_EQ(install.status, 0) << "npm install failed:\n" << install.output;
  }

  nlohmann::json check(const std::filesystem::path& file, const std::string& flags = "") {
    const CommandResult result =
        run("node " + quoted(kTestDir + "/check_mcap.mjs") + " --deps " + quoted(kNpmDir) +
            " --dump " + flags + " " + quoted(file.string()));
    EXPECT_EQ(result.status, 0) << result.output;
    return nlohmann::json::parse(result.output);
  }

  void expect_decoded_values(const nlohmann::json& result, std::uint32_t samples) {
    ASSERT_TRUE(result.at("ok").get<bool>()) << result.dump();
    EXPECT_EQ(result.at("topics").at("/sample").at("count"), samples);
    EXPECT_EQ(result.at("topics").at("/sample").at("schema"), "vigor::test::Sample");
    const auto& decoded = result.at("decoded").at("/sample");
    ASSERT_EQ(decoded.size(), samples);
    for (std::uint32_t i = 0; i < samples; ++i) {
      SCOPED_TRACE("sample " + std::to_string(i));
      const SampleValues s = sample(i);
      const auto& v = decoded[i].at("value");
      EXPECT_EQ(decoded[i].at("sequence"), i);
      EXPECT_EQ(decoded[i].at("log_time"), std::to_string(1'000'000'000ull + i * 10'000'000ull));
      EXPECT_EQ(v.at("seq"), s.seq);
      EXPECT_EQ(v.at("label"), s.label);
      EXPECT_DOUBLE_EQ(v.at("value").get<double>(), s.value);
      EXPECT_DOUBLE_EQ(v.at("position").at("x").get<double>(), s.x);
      EXPECT_DOUBLE_EQ(v.at("position").at("y").get<double>(), s.y);
      EXPECT_DOUBLE_EQ(v.at("position").at("z").get<double>(), s.z);
      EXPECT_EQ(v.at("payload").get<std::vector<int>>(),
                std::vector<int>(s.payload.begin(), s.payload.end()));
      EXPECT_EQ(v.at("small").get<int>(), s.small);
    }
  }
};

TEST_F(NodeCheck, FoxgloveReadersDecodeEveryCompression) {
  ScratchDir dir;
  for (const Compression compression :
       {Compression::kZstd, Compression::kLz4, Compression::kNone}) {
    SCOPED_TRACE(std::string("compression '") + std::string(compression_name(compression)) + "'");
    const auto path = dir / "check.mcap";
    write_file_for_check(path, compression);
    const nlohmann::json result = check(path);
    expect_decoded_values(result, kSamples);
    EXPECT_EQ(result.at("data_section_crc"), "ok");
    EXPECT_EQ(result.at("topics").at("/sample").at("indexed_count"), kSamples);
    EXPECT_EQ(result.at("topics").at("/point").at("count"), kPoints);
    EXPECT_GT(result.at("chunks").get<int>(), 3);
    const auto& point = result.at("decoded").at("/point").at(3).at("value");
    EXPECT_DOUBLE_EQ(point.at("x").get<double>(), 0.75);
    EXPECT_DOUBLE_EQ(point.at("y").get<double>(), -3.0);
    EXPECT_DOUBLE_EQ(point.at("z").get<double>(), 42.0);
  }
}

TEST_F(NodeCheck, RecoveredFileIsValidForFoxgloveReaders) {
  ScratchDir dir;
  write_file_for_check(dir / "full.mcap", Compression::kZstd);
  std::vector<ChunkIndex> chunks;
  {
    McapReader reader(dir / "full.mcap");
    chunks = reader.chunk_indexes();
  }
  ASSERT_GT(chunks.size(), 4u);
  const auto bytes = read_file(dir / "full.mcap");
  const ChunkIndex& cut_chunk = chunks[chunks.size() / 2];
  write_file(dir / "cut.mcap", bytes.data(), cut_chunk.chunk_start_offset + 10);

  // The cut file itself is rejected (no Footer) ...
  const CommandResult cut = run("node " + quoted(kTestDir + "/check_mcap.mjs") + " --deps " +
                                quoted(kNpmDir) + " " + quoted((dir / "cut.mcap").string()));
  EXPECT_NE(cut.status, 0) << cut.output;
  // ... and the recovered one is valid and decodes.
  const RecoverReport report = recover(dir / "cut.mcap", dir / "fixed.mcap");
  ASSERT_GT(report.messages, 0u);
  const nlohmann::json result = check(dir / "fixed.mcap");
  const auto samples = result.at("topics").at("/sample").at("count").get<std::uint32_t>();
  EXPECT_EQ(samples + result.at("topics").at("/point").at("count").get<std::uint32_t>(),
            report.messages);
  expect_decoded_values(result, samples);
}

}  // namespace
}  // namespace vigor::mcap::test
