#pragma once
// What the recorder tests share: the lines child processes print, a fresh directory per test,
// publishers and vigor_record started on the test's domain (and waited for until they record),
// the schemas a file stores, parsed for decoding, and payloads serialized as a DataWriter does.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <utility>
#include <vector>
#include <vigor/mcap/reader.hpp>

#include "vigor/idl_reflect/schema.hpp"
#include "vigor/runtime/msg_types.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/test/output_lines.hpp"
#include "vigor/test/test_env.hpp"

namespace vigor::recorder::test {

// The process types every recorder test uses: `using namespace vigor::recorder::test` brings
// them in with the rest.
using runtime::ChildProcess;
using runtime::ExitStatus;
using runtime::ProcessSpec;

inline constexpr std::uint64_t kSecond = 1'000'000'000ull;

using Lines = ::vigor::test::OutputLines;

// This test's DDS domain as a command-line argument.
inline std::string domain() { return std::to_string(::vigor::test::domain_id()); }

inline std::unique_ptr<ChildProcess> start(std::vector<std::string> argv, Lines& out) {
  return std::make_unique<ChildProcess>(ProcessSpec{std::move(argv), {}, out.sink(), {}});
}

// Whether the vigor_record printing into `out` subscribed to every one of `topics` (it says
// "recording T (type)" for each) within `timeout`.
inline bool wait_recording(Lines& out, const std::vector<std::string>& topics,
                           std::chrono::seconds timeout) {
  return ::vigor::test::eventually(
      [&] {
        for (const auto& t : topics) {
          if (!out.contains("recording " + t + " (")) return false;
        }
        return true;
      },
      timeout);
}

// A fresh, empty directory `dir_` per test, named after the test and this process so that test
// programs running in parallel never share one; kept when the test failed, to look at the files.
class TempDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("vigor_" + std::string(test->test_suite_name()) + "_" + test->name() + "_" +
            std::to_string(::getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }

  std::filesystem::path dir_;
};

// vigor_test_topic_publisher processes (stopped when the test ends) and vigor_record, all on
// this test's domain.
class RecorderTest : public TempDirTest {
 protected:
  // `publisher_name`: the DDS participant name of every publisher the test starts.
  explicit RecorderTest(std::string publisher_name) : publisher_name_(std::move(publisher_name)) {}

  void TearDown() override {
    for (auto& p : publishers_) p->stop();
    publishers_.clear();
    TempDirTest::TearDown();
  }

  void start_publisher(const std::string& topic, const std::string& type, double rate_hz) {
    publishers_.push_back(
        start({::vigor::test::bin("vigor_test_topic_publisher"), "--domain", domain(), "--topic",
               topic, "--type", type, "--rate", std::to_string(rate_hz), "--name", publisher_name_},
              publisher_output_));
  }

  // Starts vigor_record with `args` on this test's domain and waits (up to 30 s) until it
  // subscribed to every topic in `expect`.
  std::unique_ptr<ChildProcess> start_recorder(std::vector<std::string> args, Lines& out,
                                               const std::vector<std::string>& expect) {
    args.insert(args.begin(), ::vigor::test::bin("vigor_record"));
    args.insert(args.end(), {"--domain", domain()});
    auto recorder = start(std::move(args), out);
    EXPECT_TRUE(wait_recording(out, expect, std::chrono::seconds(30))) << out.dump();
    return recorder;
  }

  Lines publisher_output_;
  std::vector<std::unique_ptr<ChildProcess>> publishers_;

 private:
  std::string publisher_name_;
};

// The schemas stored in the file, by schema id, parsed for vigor::idl_reflect::decode.
inline std::map<std::uint16_t, idl_reflect::Schema> parse_schemas(const mcap::McapReader& reader) {
  std::map<std::uint16_t, idl_reflect::Schema> parsed;
  for (const auto& [id, s] : reader.schemas()) {
    parsed.emplace(id, idl_reflect::Schema::parse(std::string(s.data.begin(), s.data.end()), s.name));
  }
  return parsed;
}

// The bytes a DataWriter sends for `msg`: serialized by the type's generated PubSubType.
template <class Msg>
std::vector<std::uint8_t> serialize(const Msg& msg) {
  typename runtime::TypeSupportOf<Msg>::type support;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      support.getSerializedSizeProvider(const_cast<Msg*>(&msg))());
  EXPECT_TRUE(support.serialize(const_cast<Msg*>(&msg), &payload));
  return {payload.data, payload.data + payload.length};
}

}  // namespace vigor::recorder::test
