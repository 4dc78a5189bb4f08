// Independent check: a file vigor_record made from a live publisher is read by Foxglove's
// @mcap/core (stream and indexed readers, CRCs) and every message decoded by
// @foxglove/omgidl-serialization from the schema in the file (tests/mcap/check_mcap.mjs).
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "vigor/runtime/process.hpp"
#include "vigor/test/run_command.hpp"
#include "vigor/test/test_env.hpp"

using vigor::runtime::ChildProcess;
using vigor::runtime::ProcessSpec;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

std::string run(const std::string& command, int& status) {
  const vigor::test::CommandResult result = vigor::test::run_shell(command);
  status = result.exit_code();
  return result.output;
}

}  // namespace

TEST(RecordNodeCheck, FoxgloveReadersDecodeARecording) {
  int status = 0;
  run("node --version > /dev/null 2>&1", status);
  if (status != 0) GTEST_SKIP() << "node is not installed";
  const std::string npm_dir = VIGOR_RECORD_NPM_DIR;
  const std::string tests = VIGOR_MCAP_TEST_SOURCE_DIR;
  const std::string install = run(tests + "/install_npm_deps.sh '" + npm_dir + "' 2>&1", status);
  ASSERT_EQ(status, 0) << "npm install failed:\n" << install;

  const std::string domain = std::to_string(vigor::test::domain_id());
  const fs::path file = fs::temp_directory_path() / ("vigor_rec_node_" + std::to_string(::getpid()) + ".mcap");
  std::mutex mutex;
  std::string log;
  const auto sink = [&](const std::string& line) {
    std::lock_guard lock(mutex);
    log += line + "\n";
  };
  ChildProcess pose(ProcessSpec{{vigor::test::bin("vigor_test_topic_publisher"), "--domain", domain,
                                 "--topic", "rec/n/pose", "--type", "pose", "--rate", "50"},
                                {}, sink, {}});
  ChildProcess image(ProcessSpec{{vigor::test::bin("vigor_test_topic_publisher"), "--domain",
                                  domain, "--topic", "rec/n/image", "--type", "image", "--rate",
                                  "20"},
                                 {}, sink, {}});
  ChildProcess recorder(ProcessSpec{
      {vigor::test::bin("vigor_record"), "--domain", domain, "-o", file.string(), "--compression",
       "lz4"},
      {}, sink, {}});
  ASSERT_TRUE(vigor::test::eventually(
      [&] {
        std::lock_guard lock(mutex);
        return log.find("recording rec/n/pose (") != std::string::npos &&
               log.find("recording rec/n/image (") != std::string::npos;
      },
      30s))
      << log;
  std::this_thread::sleep_for(2s);
  recorder.send_signal(SIGINT);
  ASSERT_TRUE(recorder.wait_for(30s).value_or(vigor::runtime::ExitStatus{}).success()) << log;

  const std::string out =
      run("node '" + tests + "/check_mcap.mjs' --deps '" + npm_dir + "' --dump '" + file.string() + "' 2>&1",
          status);
  ASSERT_EQ(status, 0) << out;
  const auto j = nlohmann::json::parse(out);
  EXPECT_TRUE(j["ok"].get<bool>());
  EXPECT_EQ(j["data_section_crc"], "ok");
  EXPECT_EQ(j["topics"]["rec/n/pose"]["schema"], "vigor::msg::TrackedPose");
  EXPECT_EQ(j["topics"]["rec/n/image"]["schema"], "vigor::msg::Image");
  EXPECT_GT(j["topics"]["rec/n/pose"]["count"].get<int>(), 20);
  EXPECT_EQ(j["topics"]["rec/n/pose"]["count"], j["topics"]["rec/n/pose"]["indexed_count"]);
  for (const auto& m : j["decoded"]["rec/n/pose"]) {
    EXPECT_EQ(m["value"]["child_frame_id"], "ship_part");
    EXPECT_EQ(m["value"]["translation"][2], 0.3);
    EXPECT_EQ(m["value"]["reason"], "too few inliers");
  }
  EXPECT_EQ(j["decoded"]["rec/n/image"][0]["value"]["encoding"], "mono8");
  fs::remove(file);
}
