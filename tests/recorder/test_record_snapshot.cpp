// vigor_record against publishers in other processes: a normal recording ends with its loss
// report in MCAP Metadata, shown by `vigor bag info`; in snapshot mode (--snapshot N) nothing is
// written until SIGUSR1 or a new stop reason on robot/status, and then the file holds the last
// N seconds (and nothing older), with schemas, readable and verified.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>
#include <vigor/mcap/reader.hpp>

#include "recorder_test_support.hpp"
#include "vigor/recorder/record_metadata.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/test/test_env.hpp"

using namespace vigor::recorder::test;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

std::string written_line(const std::filesystem::path& file) {
  return "snapshot written: " + file.string() + " (";
}

class RecordSnapshot : public RecorderTest {
 protected:
  RecordSnapshot() : RecorderTest("snap_test_publisher") {}
};

// Log times per topic, and the file's Metadata.
struct Content {
  std::map<std::string, std::vector<std::uint64_t>> log_times;
  std::vector<vigor::mcap::Metadata> metadata;
};

Content read_file(const fs::path& file) {
  vigor::mcap::McapReader reader(file);
  EXPECT_TRUE(reader.indexed()) << file;
  EXPECT_TRUE(reader.verify().empty()) << file;
  Content c;
  for (const auto& [id, channel] : reader.channels()) {
    EXPECT_NE(channel.schema_id, 0) << channel.topic << ": a snapshot carries the schemas";
    if (channel.schema_id != 0) {
      EXPECT_EQ(reader.schemas().at(channel.schema_id).encoding, "omgidl");
    }
    c.log_times[channel.topic];
  }
  auto cursor = reader.messages();
  while (auto v = cursor.next()) c.log_times[v->channel->topic].push_back(v->message.log_time);
  c.metadata = reader.metadata();
  return c;
}

std::string metadata_value(const Content& c, const std::string& name, const std::string& key) {
  for (const auto& m : c.metadata) {
    if (m.name == name && m.metadata.count(key)) return m.metadata.at(key);
  }
  return "";
}

}  // namespace

TEST_F(RecordSnapshot, FileEndsWithTheLossReportThatBagInfoShows) {
  start_publisher("snap/l/pose", "pose", 50);
  const fs::path file = dir_ / "l.mcap";
  Lines out;
  auto recorder = start_recorder({"-o", file.string()}, out, {"snap/l/pose"});
  std::this_thread::sleep_for(2s);
  recorder->send_signal(SIGINT);
  ASSERT_TRUE(recorder->wait_for(30s).value_or(ExitStatus{}).success()) << out.dump();

  const Content c = read_file(file);
  const auto lost = vigor::recorder::counts_from_metadata(c.metadata, "lost_samples");
  ASSERT_TRUE(lost) << "a lost_samples Metadata record";
  ASSERT_TRUE(lost->count("snap/l/pose"));
  // The recorder's final log line and the file agree.
  const std::regex line(R"(snap/l/pose \(vigor::msg::TrackedPose\): received \d+, lost (\d+))");
  std::smatch match;
  const std::string log = out.dump();
  ASSERT_TRUE(std::regex_search(log, match, line)) << log;
  EXPECT_EQ(lost->at("snap/l/pose"), std::stoull(match[1])) << log;
  const auto dropped = vigor::recorder::counts_from_metadata(c.metadata, "dropped_samples");
  ASSERT_TRUE(dropped && dropped->count("snap/l/pose"));

  Lines info;
  ChildProcess bag(ProcessSpec{
      {vigor::test::bin("vigor_bag"), "info", "--json", file.string()}, {}, info.sink(), {}});
  ASSERT_TRUE(bag.wait_for(30s).value_or(ExitStatus{}).success()) << info.dump();
  const auto j = nlohmann::json::parse(info.dump());
  EXPECT_EQ(j["lost_samples"]["snap/l/pose"].get<std::uint64_t>(), lost->at("snap/l/pose"));
  Lines text;
  ChildProcess bag_text(
      ProcessSpec{{vigor::test::bin("vigor_bag"), "info", file.string()}, {}, text.sink(), {}});
  ASSERT_TRUE(bag_text.wait_for(30s).value_or(ExitStatus{}).success()) << text.dump();
  EXPECT_TRUE(text.contains("Lost samples:")) << text.dump();
  EXPECT_FALSE(text.contains("no loss report")) << text.dump();
}

TEST_F(RecordSnapshot, RequestAndFaultWriteTheLastSecondsOnly) {
  start_publisher("snap/s/pose", "pose", 50);
  vigor::runtime::Participant participant(vigor::runtime::ParticipantOptions{
      "snap_test_robot", vigor::test::domain_id(), "", "vigor_participant"});
  vigor::runtime::Publisher<vigor::msg::RobotStatus> status(participant, "robot/status",
                                                            vigor::runtime::QosKind::kLatched);
  const auto publish_status = [&](const std::string& stop_reason) {
    vigor::msg::RobotStatus m;
    m.header().stamp_ns(vigor::runtime::now_ns());
    m.mode(stop_reason.empty() ? vigor::msg::ROBOT_ARMED : vigor::msg::ROBOT_STOPPING);
    m.controller_connected(true);
    m.stop_reason(stop_reason);
    status.publish(m);
  };
  publish_status("");

  const fs::path base = dir_ / "cell.mcap";
  Lines out;
  vigor::runtime::Publisher<vigor::msg::OperatorCommand> command(participant, "operator/command",
                                                                 vigor::runtime::QosKind::kEvent);
  {
    vigor::msg::OperatorCommand hello;  // makes the topic known before the recorder starts
    hello.action(vigor::msg::OP_CLEAR);
    hello.target("nobody");
    command.publish(hello);
  }
  auto recorder = start_recorder({"-o", base.string(), "--snapshot", "2"}, out,
                                 {"snap/s/pose", "robot/status", "operator/command"});
  ASSERT_TRUE(vigor::test::eventually([&] { return out.contains("writes a snapshot"); }, 10s))
      << out.dump();
  const auto started = vigor::runtime::now_ns();
  std::this_thread::sleep_for(4500ms);  // well over the 2 s window
  EXPECT_TRUE(fs::is_empty(dir_)) << "snapshot mode writes nothing until asked";

  // 1. On request.
  recorder->send_signal(SIGUSR1);
  const fs::path requested = dir_ / "cell_snapshot_0_request.mcap";
  ASSERT_TRUE(vigor::test::eventually([&] { return out.contains(written_line(requested)); }, 20s))
      << out.dump();
  {
    const Content c = read_file(requested);
    EXPECT_EQ(metadata_value(c, "snapshot", "trigger"), "request");
    const std::uint64_t trigger = std::stoull(metadata_value(c, "snapshot", "trigger_time_ns"));
    EXPECT_GT(trigger, static_cast<std::uint64_t>(started) + 4 * kSecond);
    const auto& poses = c.log_times.at("snap/s/pose");
    ASSERT_FALSE(poses.empty());
    EXPECT_GE(poses.front(), trigger - 2 * kSecond) << "nothing older than the window";
    // The last 2 s are there: 50 Hz, minus slack for a loaded machine.
    EXPECT_LE(poses.front(), trigger - 2 * kSecond + kSecond / 2) << "the window is covered";
    EXPECT_GE(poses.size(), 50u);
    EXPECT_LE(poses.size(), 2u * 50u + 30u);
    EXPECT_TRUE(c.log_times.count("robot/status")) << "every topic has its channel";
    EXPECT_TRUE(vigor::recorder::counts_from_metadata(c.metadata, "lost_samples"));
  }

  // 2. A new stop reason on robot/status.
  std::this_thread::sleep_for(500ms);
  publish_status("emergency stop pressed");
  const fs::path fault = dir_ / "cell_snapshot_1_fault.mcap";
  ASSERT_TRUE(vigor::test::eventually([&] { return out.contains(written_line(fault)); }, 20s))
      << out.dump();
  // The same stop reason again (still latched) is no new fault.
  publish_status("emergency stop pressed");
  std::this_thread::sleep_for(500ms);
  // 3. `vigor op snapshot`: an OP_SNAPSHOT command.
  {
    vigor::msg::OperatorCommand c;
    c.header().stamp_ns(vigor::runtime::now_ns());
    c.action(vigor::msg::OP_SNAPSHOT);
    c.text("bead looked wrong");
    c.issuer("vigor op");
    command.publish(c);
  }
  const fs::path commanded = dir_ / "cell_snapshot_2_request.mcap";
  ASSERT_TRUE(vigor::test::eventually([&] { return out.contains(written_line(commanded)); }, 20s))
      << out.dump();
  EXPECT_NE(metadata_value(read_file(commanded), "snapshot", "reason").find("bead looked wrong"),
            std::string::npos);
  recorder->send_signal(SIGINT);
  ASSERT_TRUE(recorder->wait_for(30s).value_or(ExitStatus{}).success()) << out.dump();
  EXPECT_FALSE(fs::exists(dir_ / "cell_snapshot_2_fault.mcap")) << out.dump();
  {
    const Content c = read_file(fault);
    EXPECT_EQ(metadata_value(c, "snapshot", "trigger"), "fault");
    EXPECT_NE(metadata_value(c, "snapshot", "reason").find("emergency stop pressed"),
              std::string::npos);
    const std::uint64_t trigger = std::stoull(metadata_value(c, "snapshot", "trigger_time_ns"));
    const auto& statuses = c.log_times.at("robot/status");
    ASSERT_FALSE(statuses.empty()) << "the stopping status itself is in the snapshot";
    EXPECT_EQ(statuses.back(), trigger) << "the trigger time is the fault sample's reception";
    const auto& poses = c.log_times.at("snap/s/pose");
    ASSERT_FALSE(poses.empty());
    EXPECT_GE(poses.front(), trigger - 2 * kSecond);
    EXPECT_GE(poses.size(), 50u);
  }
}
