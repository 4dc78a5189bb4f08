// vigor_record and vigor_play against publishers in other processes: what is recorded has the
// right topics, types, counts and field values; kill -9 leaves the closed chunks readable and
// recoverable; a replay reaches a typed subscriber with the recorded content; robot commands
// are not replayed without --allow-commands, nor onto a domain with a live robot_gateway.
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <thread>
#include <vigor/mcap/reader.hpp>
#include <vigor/mcap/writer.hpp>
#include <vigor_msgs/idl_schemas.hpp>

#include "recorder_test_support.hpp"
#include "roundtrip_types.hpp"
#include "vigor/idl_reflect/decode.hpp"
#include "vigor/idl_reflect/schema.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/test/test_env.hpp"

using namespace vigor::recorder::test;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

class RecordPlay : public RecorderTest {
 protected:
  RecordPlay() : RecorderTest("rec_test_publisher") {}

  ExitStatus run_tool(std::vector<std::string> args, Lines& out,
                      std::chrono::seconds timeout = 60s) {
    ChildProcess tool(ProcessSpec{args, {}, out.sink(), {}});
    if (auto status = tool.wait_for(timeout)) return *status;
    ADD_FAILURE() << args[0] << " did not finish within " << timeout.count() << " s:\n"
                  << out.dump();
    return tool.stop();
  }
};

struct Recorded {
  std::string type;
  std::vector<vigor::idl_reflect::Json> values;
  std::vector<vigor::mcap::Message> meta;  // data not kept
};

// Every message of the file decoded with the schema stored in the file.
std::map<std::string, Recorded> decode_all(const fs::path& file) {
  vigor::mcap::McapReader reader(file);
  const auto parsed = parse_schemas(reader);
  std::map<std::string, Recorded> out;
  auto cursor = reader.messages();
  while (auto v = cursor.next()) {
    Recorded& r = out[v->channel->topic];
    r.type = v->schema->name;
    r.values.push_back(
        vigor::idl_reflect::decode(parsed.at(v->schema->id), v->schema->name, v->message.data));
    auto m = v->message;
    m.data = {};
    r.meta.push_back(m);
  }
  return out;
}

}  // namespace

TEST_F(RecordPlay, RecordsTopicsTypesAndDecodableSamples) {
  start_publisher("rec/a/pose", "pose", 50);
  start_publisher("rec/a/image", "image", 20);
  start_publisher("camera/rec_a/frame", "pose", 20);  // a name --all leaves out
  const fs::path file = dir_ / "a.mcap";
  Lines out;
  auto recorder = start_recorder({"-o", file.string()}, out, {"rec/a/pose", "rec/a/image"});
  std::this_thread::sleep_for(3s);
  recorder->send_signal(SIGINT);
  const auto status = recorder->wait_for(30s);
  ASSERT_TRUE(status && status->success()) << out.dump();
  EXPECT_TRUE(out.contains("recorded ")) << out.dump();
  EXPECT_TRUE(out.contains("lost ")) << "the final report names the losses:\n" << out.dump();
  EXPECT_TRUE(out.contains("not recording camera/rec_a/frame")) << out.dump();

  Lines info;
  ASSERT_TRUE(
      run_tool({vigor::test::bin("vigor_bag"), "info", "--json", file.string()}, info).success())
      << info.dump();
  const auto j = nlohmann::json::parse(info.dump());
  std::map<std::string, nlohmann::json> by_topic;
  for (const auto& t : j["topics"]) by_topic[t["topic"]] = t;
  ASSERT_TRUE(by_topic.count("rec/a/pose")) << info.dump();
  ASSERT_TRUE(by_topic.count("rec/a/image")) << info.dump();
  EXPECT_FALSE(by_topic.count("camera/rec_a/frame")) << info.dump();
  EXPECT_EQ(by_topic["rec/a/pose"]["type"], "vigor::msg::TrackedPose") << info.dump();
  EXPECT_EQ(by_topic["rec/a/image"]["type"], "vigor::msg::Image");
  EXPECT_GT(by_topic["rec/a/pose"]["count"].get<int>(), 20) << info.dump();
  EXPECT_GT(by_topic["rec/a/image"]["count"].get<int>(), 10);

  vigor::mcap::McapReader reader(file);
  EXPECT_TRUE(reader.indexed());
  EXPECT_TRUE(reader.verify().empty());
  for (const auto& [id, c] : reader.channels()) {
    EXPECT_EQ(c.message_encoding, "cdr");
    EXPECT_EQ(reader.schemas().at(c.schema_id).encoding, "omgidl");
    if (c.topic == "rec/a/pose") {
      EXPECT_EQ(c.metadata.at("reliability"), "reliable");
    }
    if (c.topic == "rec/a/image") {
      EXPECT_EQ(c.metadata.at("reliability"), "best_effort");
    }
  }

  const auto recorded = decode_all(file);
  const Recorded& poses = recorded.at("rec/a/pose");
  ASSERT_FALSE(poses.values.empty());
  for (std::size_t i = 0; i < poses.values.size(); ++i) {
    const auto& v = poses.values[i];
    EXPECT_EQ(v["child_frame_id"], "ship_part");
    EXPECT_EQ(v["translation"][2], 0.3);
    EXPECT_EQ(v["nodes_matched"], 380);
    // publish time = the writer's source stamp, taken after the publisher set header.stamp_ns;
    // log time = reception, later still (one host, one clock).
    const auto stamp = v["header"]["stamp_ns"].get<std::int64_t>();
    EXPECT_GE(static_cast<std::int64_t>(poses.meta[i].publish_time), stamp);
    EXPECT_GE(poses.meta[i].log_time, poses.meta[i].publish_time);
    if (i > 0) {
      EXPECT_GT(v["header"]["seq"], poses.values[i - 1]["header"]["seq"]);
    }
  }
  const auto& image = recorded.at("rec/a/image").values.front();
  EXPECT_EQ(image["encoding"], "mono8");
  EXPECT_EQ(image["data"]["length"], 64 * 48);
}

TEST_F(RecordPlay, KillNineKeepsClosedChunksAndRecoverIndexesThem) {
  start_publisher("rec/k/pose", "pose", 100);
  const fs::path file = dir_ / "k.mcap";
  Lines out;
  auto recorder = start_recorder({"-o", file.string()}, out, {"rec/k/pose"});
  std::this_thread::sleep_for(3500ms);
  recorder->send_signal(SIGKILL);
  const auto status = recorder->wait_for(10s);
  ASSERT_TRUE(status && !status->exited && status->signal == SIGKILL);

  std::uint64_t scanned = 0;
  {
    vigor::mcap::McapReader reader(file);
    EXPECT_FALSE(reader.indexed()) << "no summary after kill -9";
    EXPECT_GE(reader.chunk_count(), 2u) << "a chunk closes at least once a second";
    auto cursor = reader.messages();
    while (cursor.next()) ++scanned;
  }
  EXPECT_GT(scanned, 100u) << "over 2 s at 100 Hz were in closed chunks";

  const fs::path fixed = dir_ / "k_fixed.mcap";
  Lines rec;
  ASSERT_TRUE(
      run_tool({vigor::test::bin("vigor_bag"), "recover", file.string(), fixed.string()}, rec)
          .success())
      << rec.dump();
  vigor::mcap::McapReader reader(fixed);
  EXPECT_TRUE(reader.indexed());
  EXPECT_TRUE(reader.verify().empty());
  EXPECT_EQ(reader.info().message_count, scanned);
  const auto recorded = decode_all(fixed);
  EXPECT_EQ(recorded.at("rec/k/pose").values.back()["reason"], "too few inliers");
}

TEST_F(RecordPlay, PlayReachesATypedSubscriberWithTheRecordedContent) {
  start_publisher("rec/p/pose", "pose", 50);
  const fs::path file = dir_ / "p.mcap";
  Lines out;
  auto recorder = start_recorder({"-o", file.string(), "--topics", "rec/p/*"}, out, {"rec/p/pose"});
  std::this_thread::sleep_for(2s);
  recorder->send_signal(SIGINT);
  ASSERT_TRUE(recorder->wait_for(30s).value_or(ExitStatus{}).success()) << out.dump();
  publishers_.clear();  // only the replay from now on

  const auto recorded = decode_all(file).at("rec/p/pose");
  std::map<std::int64_t, std::uint64_t> publish_time_of_seq;
  for (std::size_t i = 0; i < recorded.values.size(); ++i) {
    publish_time_of_seq[recorded.values[i]["header"]["seq"].get<std::int64_t>()] =
        recorded.meta[i].publish_time;
  }

  vigor::runtime::Participant participant(vigor::runtime::ParticipantOptions{
      "rec_test_listener", vigor::test::domain_id(), "", "vigor_participant"});
  std::mutex mutex;
  std::vector<std::pair<vigor::msg::TrackedPose, std::int64_t>> received;
  vigor::runtime::Subscriber<vigor::msg::TrackedPose> sub(
      participant, "rec/p/replayed", vigor::runtime::QosKind::kState,
      [&](const vigor::msg::TrackedPose& m, const vigor::runtime::SampleMeta& meta) {
        std::lock_guard lock(mutex);
        received.emplace_back(m, meta.source_timestamp_ns);
      });

  Lines play;
  ASSERT_TRUE(
      run_tool({vigor::test::bin("vigor_play"), file.string(), "--domain", domain(), "--remap",
                "rec/p/pose:=rec/p/replayed", "--wait-for-readers", "20", "--rate", "2"},
               play)
          .success())
      << play.dump();
  std::this_thread::sleep_for(300ms);
  std::lock_guard lock(mutex);
  ASSERT_FALSE(received.empty()) << play.dump();
  const auto expected = vigor::test::sample_tracked_pose();
  for (const auto& [m, source_stamp] : received) {
    EXPECT_EQ(m.child_frame_id(), expected.child_frame_id());
    EXPECT_EQ(m.translation(), expected.translation());
    EXPECT_EQ(m.rotation(), expected.rotation());
    EXPECT_EQ(m.covariance(), expected.covariance());
    EXPECT_EQ(m.reason(), expected.reason());
    ASSERT_TRUE(publish_time_of_seq.count(static_cast<std::int64_t>(m.header().seq())));
    EXPECT_EQ(static_cast<std::uint64_t>(source_stamp),
              publish_time_of_seq[static_cast<std::int64_t>(m.header().seq())])
        << "the recorded source stamp is replayed";
  }
}

namespace {

// A recording of one robot/cmd_screw sample, written as vigor_record would.
void write_screw_recording(const fs::path& file) {
  vigor::msg::VelocityScrew screw = vigor::test::sample_velocity_screw();
  vigor::msg::VelocityScrewPubSubType support;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(
      support.getSerializedSizeProvider(&screw)());
  ASSERT_TRUE(support.serialize(&screw, &payload));
  vigor::mcap::McapWriter writer(file);
  const std::string type = "vigor::msg::VelocityScrew";
  const auto schema = writer.add_schema(type, "omgidl", vigor::msg::idl_schemas().at(type));
  const auto channel = writer.add_channel("robot/cmd_screw", "cdr", schema,
                                          {{"reliability", "reliable"}, {"dds_type", type}});
  vigor::mcap::Message m;
  m.channel_id = channel;
  m.log_time = 1'000'000'000;
  m.publish_time = 1'000'000'000;
  m.data = {payload.data, payload.length};
  writer.write(m);
  writer.close();
}

}  // namespace

TEST_F(RecordPlay, PlayRefusesRobotCommands) {
  const fs::path file = dir_ / "screw.mcap";
  write_screw_recording(file);
  const auto play = [&](std::vector<std::string> extra, Lines& out) {
    std::vector<std::string> args{
        vigor::test::bin("vigor_play"), file.string(), "--domain", domain(),
        "--wait-for-readers",           "10"};
    args.insert(args.end(), extra.begin(), extra.end());
    return run_tool(args, out);
  };

  std::atomic<int> screws{0};
  auto listener = std::make_unique<vigor::runtime::Participant>(vigor::runtime::ParticipantOptions{
      "rec_test_listener", vigor::test::domain_id(), "", "vigor_participant"});
  vigor::runtime::Subscriber<vigor::msg::VelocityScrew> sub(
      *listener, "robot/cmd_screw", vigor::runtime::QosKind::kCommand,
      [&](const vigor::msg::VelocityScrew&, const vigor::runtime::SampleMeta&) { ++screws; });

  Lines named;
  const auto refused = play({"--topics", "robot/cmd_screw"}, named);
  EXPECT_TRUE(refused.exited && refused.code == 2) << refused.describe() << named.dump();
  EXPECT_TRUE(named.contains("--allow-commands")) << named.dump();

  Lines all;
  EXPECT_TRUE(play({}, all).success()) << all.dump();
  EXPECT_TRUE(all.contains("not republished without --allow-commands")) << all.dump();
  EXPECT_TRUE(all.contains("published 0 messages")) << all.dump();

  Lines allowed;
  EXPECT_TRUE(play({"--allow-commands"}, allowed).success()) << allowed.dump();
  EXPECT_TRUE(vigor::test::eventually([&] { return screws.load() == 1; }, 5s))
      << "with --allow-commands and no gateway the screw is played:\n"
      << allowed.dump();

  // A participant named robot_gateway that reads robot/cmd_screw: refused even when allowed.
  vigor::runtime::Participant gateway(vigor::runtime::ParticipantOptions{
      "robot_gateway", vigor::test::domain_id(), "", "vigor_participant"});
  vigor::runtime::Subscriber<vigor::msg::VelocityScrew> gateway_sub(
      gateway, "robot/cmd_screw", vigor::runtime::QosKind::kCommand,
      [&](const vigor::msg::VelocityScrew&, const vigor::runtime::SampleMeta&) { ++screws; });
  Lines live;
  const auto blocked = play({"--allow-commands"}, live);
  EXPECT_TRUE(blocked.exited && blocked.code == 3) << blocked.describe() << live.dump();
  EXPECT_TRUE(live.contains("robot_gateway")) << live.dump();
  std::this_thread::sleep_for(500ms);
  EXPECT_EQ(screws.load(), 1) << "nothing more was played";
}

// A file size limit (ulimit -f) makes write() fail with EFBIG as a full disk fails with ENOSPC:
// the recorder stops with a clear error and leaves a valid, indexed file.
TEST_F(RecordPlay, WriteErrorStopsCleanlyWithAValidFile) {
  start_publisher("rec/f/image", "image", 100);
  const fs::path file = dir_ / "f.mcap";
  Lines out;
  // 3000 KiB: a few 1 s chunks of uncompressed 3 KB images, then the limit.
  const std::string command = "ulimit -f 3000; exec " + vigor::test::bin("vigor_record") +
                              " --domain " + domain() + " -o " + file.string() +
                              " --compression none --duration 60";
  const auto status = run_tool({"/bin/sh", "-c", command}, out, 90s);
  EXPECT_TRUE(status.exited && status.code == 1) << status.describe() << out.dump();
  EXPECT_TRUE(out.contains("recording stopped: ")) << out.dump();
  EXPECT_TRUE(out.contains("File too large")) << out.dump();
  vigor::mcap::McapReader reader(file);
  EXPECT_TRUE(reader.indexed()) << "summary written after the failed chunk was cut off";
  EXPECT_GT(reader.info().message_count, 100u);
  EXPECT_LE(fs::file_size(file), 3000u * 1024u);
}
