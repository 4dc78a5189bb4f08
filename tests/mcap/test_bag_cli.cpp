// `vigor bag info` / `vigor bag recover` through run_bag_command(), as the vigor_bag executable
// runs them.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <vigor/recorder/bag.hpp>

#include "test_support.hpp"

namespace vigor::mcap::test {
namespace {

struct Output {
  int code;
  std::string out;
  std::string err;
};

Output bag(std::vector<std::string> args) {
  args.insert(args.begin(), "vigor_bag");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out;
  std::ostringstream err;
  const int code = recorder::run_bag_command(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

// 2 s of /camera/image at 20 Hz and /robot/screw at 100 Hz; with close == false the writing
// process dies before close(), as after kill -9.
std::filesystem::path write_recording(const ScratchDir& dir, bool close) {
  const auto path = dir / (close ? "closed.mcap" : "killed.mcap");
  const auto write = [&path, close] {
    WriterOptions options;
    options.chunk_size = 16 * 1024;
    options.sync_on_chunk_close = false;
    McapWriter writer(path, options);
    const auto image = writer.add_schema("vigor::msg::Image", "omgidl", "module vigor { };");
    const auto screw = writer.add_schema("vigor::msg::Screw", "omgidl", "module vigor { };");
    const auto image_channel =
        writer.add_channel("/camera/image", "cdr", image, {{"reliability", "best_effort"}});
    const auto screw_channel = writer.add_channel("/robot/screw", "cdr", screw);
    const Timestamp t0 = 1'700'000'000'000'000'000ull;
    for (std::uint32_t i = 0; i < 200; ++i) {
      const auto data = payload(screw_channel, i);
      writer.write(Message{screw_channel, i, t0 + i * 10'000'000ull, t0, data});
      if (i % 5 == 0) {
        const std::vector<std::uint8_t> frame(3000, static_cast<std::uint8_t>(i));
        writer.write(Message{image_channel, i / 5, t0 + i * 10'000'000ull, t0, frame});
      }
    }
    if (close) {
      writer.close();
    } else {
      writer.flush();
      ::_exit(0);  // no destructor: no summary, no Footer
    }
  };
  if (close) {
    write();
  } else {
    // A bare fork, not a ChildProcess: the writer runs in this test's code and must die with
    // its buffers unwritten.
    const pid_t child = ::fork();
    if (child == 0) write();
    int status = 0;
    ::waitpid(child, &status, 0);
  }
  return path;
}

TEST(BagCli, InfoListsTopicsCountsRatesAndCompression) {
  ScratchDir dir;
  const auto path = write_recording(dir, true);
  const Output r = bag({"info", path.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Files:             " + path.string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Duration:          1.990s"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Start:             Nov 14 2023 22:13:20.000000000 UTC"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("Messages:          240"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Index:             summary present"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Compression:       zstd:"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Topic: /camera/image | Type: vigor::msg::Image | Count: 40 | "
                       "Frequency: 20.0 Hz"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("Topic: /robot/screw | Type: vigor::msg::Screw | Count: 200 | "
                       "Frequency: 100.0 Hz"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("Serialization Format: cdr"), std::string::npos);

  const Output v = bag({"info", "-v", "--verify", path.string()});
  EXPECT_EQ(v.code, 0) << v.out;
  EXPECT_NE(v.out.find("reliability: best_effort"), std::string::npos) << v.out;
  EXPECT_NE(v.out.find("Verify:            OK"), std::string::npos) << v.out;

  const Output j = bag({"info", "--json", path.string()});
  ASSERT_EQ(j.code, 0);
  const auto json = nlohmann::json::parse(j.out);
  EXPECT_EQ(json.at("message_count"), 240);
  EXPECT_EQ(json.at("topics").at(0).at("topic"), "/camera/image");
  EXPECT_EQ(json.at("topics").at(0).at("count"), 40);
  EXPECT_EQ(json.at("compression").at(0).at("compression"), "zstd");
}

TEST(BagCli, TruncatedRecordingIsShownAndRecovered) {
  ScratchDir dir;
  const auto path = write_recording(dir, false);
  const Output r = bag({"info", path.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("recording not closed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("vigor bag recover"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Messages:          240"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("Problems:"), std::string::npos) << r.out;

  const auto fixed = dir / "fixed.mcap";
  const Output rec = bag({"recover", path.string(), fixed.string(), "--compression", "lz4"});
  ASSERT_EQ(rec.code, 0) << rec.err;
  EXPECT_NE(rec.out.find("Recovered 240 messages on 2 channels"), std::string::npos) << rec.out;
  const Output again = bag({"recover", path.string(), fixed.string()});
  EXPECT_EQ(again.code, 1);
  EXPECT_NE(again.err.find("exists"), std::string::npos);

  const Output info = bag({"info", "--verify", fixed.string()});
  EXPECT_EQ(info.code, 0) << info.out;
  EXPECT_NE(info.out.find("summary present"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("lz4:"), std::string::npos) << info.out;
  EXPECT_EQ(info.out.find("Problems:"), std::string::npos) << info.out;
}

TEST(BagCli, UsageErrorsAndHelp) {
  EXPECT_EQ(bag({"--help"}).code, 0);
  EXPECT_NE(bag({"--help"}).out.find("recover"), std::string::npos);
  EXPECT_EQ(bag({}).code, 2);
  EXPECT_EQ(bag({"info"}).code, 2);
  const Output missing = bag({"info", "/nonexistent/file.mcap"});
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.err.find("/nonexistent/file.mcap"), std::string::npos) << missing.err;
  EXPECT_EQ(bag({"recover", "a", "b", "--compression", "brotli"}).code, 2);
}

TEST(BagCli, FormatsBytesAndTimes) {
  EXPECT_EQ(recorder::format_bytes(512), "512 B");
  EXPECT_EQ(recorder::format_bytes(1536), "1.5 KiB");
  EXPECT_EQ(recorder::format_bytes(3.0 * 1024 * 1024 * 1024), "3.0 GiB");
  EXPECT_EQ(recorder::format_time(1'000'000'000ull * 86400 + 5),
            "Jan  2 1970 00:00:00.000000005 UTC (86400.000000005)");
}

}  // namespace
}  // namespace vigor::mcap::test
