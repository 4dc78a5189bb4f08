// The parts of record/play without DDS entities: which topics are recorded, the QoS kept in
// channel metadata, which channels are played (commands refused), split files.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <vigor/mcap/reader.hpp>

#include "vigor/recorder/command_policy.hpp"
#include "vigor/recorder/player.hpp"
#include "vigor/recorder/qos_metadata.hpp"
#include "vigor/recorder/split_writer.hpp"
#include "vigor/recorder/topic_filter.hpp"

using namespace vigor::recorder;
namespace fs = std::filesystem;

TEST(TopicFilter, AllLeavesOutPlainFramesOnly) {
  TopicFilter all;
  EXPECT_TRUE(all.wanted("camera/left/image"));
  EXPECT_TRUE(all.wanted("robot/status"));
  EXPECT_FALSE(all.wanted("camera/left/frame"));
  all.include_plain_frames = true;
  EXPECT_TRUE(all.wanted("camera/left/frame"));
}

TEST(TopicFilter, TopicsAndExcludesAreGlobs) {
  TopicFilter f;
  f.topics = {"camera/*", "robot/status"};
  f.exclude = {"camera/*/info"};
  EXPECT_TRUE(f.wanted("camera/left/frame")) << "asked for by pattern";
  EXPECT_TRUE(f.wanted("camera/left/image"));
  EXPECT_FALSE(f.wanted("camera/left/info"));
  EXPECT_TRUE(f.wanted("robot/status"));
  EXPECT_FALSE(f.wanted("robot/cmd_screw"));
}

TEST(QosMetadata, RoundTripsThroughChannelMetadata) {
  vigor::dds_raw::TopicInfo topic;
  topic.name = "robot/status";
  topic.type_name = "vigor::msg::RobotStatus";
  vigor::dds_raw::EndpointInfo w;
  w.reliable = false;
  w.durability = vigor::dds_raw::Durability::kVolatile;
  w.deadline_ns = 20'000'000;
  topic.writers.push_back(w);
  w.reliable = true;
  w.durability = vigor::dds_raw::Durability::kTransientLocal;
  w.deadline_ns = 10'000'000;
  topic.writers.push_back(w);
  const auto md = qos_metadata(topic);
  EXPECT_EQ(md.at("reliability"), "reliable");
  EXPECT_EQ(md.at("durability"), "transient_local");
  EXPECT_EQ(md.at("deadline_ns"), "10000000");
  EXPECT_EQ(md.at("dds_type"), "vigor::msg::RobotStatus");
  const auto e = endpoint_from_metadata(md, "x", "T", "f.mcap");
  EXPECT_TRUE(e.reliable);
  EXPECT_EQ(e.durability, vigor::dds_raw::Durability::kTransientLocal);
  EXPECT_EQ(e.deadline_ns, 10'000'000);
  EXPECT_FALSE(e.keyed);
  try {
    endpoint_from_metadata({{"reliability", "sometimes"}}, "x", "T", "f.mcap");
    FAIL() << "bad reliability accepted";
  } catch (const std::runtime_error& err) {
    EXPECT_NE(std::string(err.what()).find("f.mcap"), std::string::npos);
    EXPECT_NE(std::string(err.what()).find("reliability"), std::string::npos);
  }
}

namespace {

std::map<std::uint16_t, vigor::mcap::Channel> channels() {
  std::map<std::uint16_t, vigor::mcap::Channel> c;
  c[1] = {1, 1, "robot/cmd_screw", "cdr", {}};
  c[2] = {2, 2, "tracker/pose", "cdr", {{"reliability", "reliable"}}};
  c[3] = {3, 3, "sim/screw", "cdr", {}};
  return c;
}
std::map<std::uint16_t, vigor::mcap::Schema> schemas() {
  std::map<std::uint16_t, vigor::mcap::Schema> s;
  s[1] = {1, "vigor::msg::VelocityScrew", "omgidl", {}};
  s[2] = {2, "vigor::msg::TrackedPose", "omgidl", {}};
  s[3] = {3, "vigor::msg::VelocityScrew", "omgidl", {}};
  return s;
}

}  // namespace

TEST(PlayPlan, CommandsAreLeftOutUnlessAllowed) {
  PlayOptions o;
  const auto plan = plan_playback(channels(), schemas(), o);
  ASSERT_EQ(plan.channels.size(), 1u);
  EXPECT_EQ(plan.channels[0].recorded_topic, "tracker/pose");
  EXPECT_EQ(plan.skipped.size(), 2u) << "cmd_screw by name, sim/screw by its type";

  o.topics = {"robot/cmd_screw"};
  EXPECT_THROW(plan_playback(channels(), schemas(), o), PlayRefused);

  o.allow_commands = true;
  o.topics = {};
  o.remap = {{"tracker/pose", "replay/pose"}};
  const auto allowed = plan_playback(channels(), schemas(), o);
  ASSERT_EQ(allowed.channels.size(), 3u);
  int commands = 0;
  for (const auto& c : allowed.channels) {
    commands += c.command;
    if (c.recorded_topic == "tracker/pose") {
      EXPECT_EQ(c.topic, "replay/pose");
    }
  }
  EXPECT_EQ(commands, 2);
}

TEST(PlayPlan, RemapSyntax) {
  EXPECT_EQ(parse_remap("a/b:=c"), (std::pair<std::string, std::string>{"a/b", "c"}));
  EXPECT_THROW(parse_remap("a/b=c"), std::invalid_argument);
  EXPECT_THROW(parse_remap(":=c"), std::invalid_argument);
}

TEST(CommandPolicy, GatewayIsSeenByParticipantName) {
  vigor::dds_raw::TopicInfo t;
  t.name = "robot/cmd_screw";
  t.type_name = "vigor::msg::VelocityScrew";
  vigor::dds_raw::EndpointInfo r;
  r.participant_name = "pose_servo_monitor";
  r.topic_name = t.name;
  t.readers.push_back(r);
  EXPECT_TRUE(live_gateway_readers({t}).empty());
  t.readers[0].participant_name = "robot_gateway";
  EXPECT_EQ(live_gateway_readers({t}).size(), 1u);
  EXPECT_TRUE(is_robot_command("operator/command", "x"));
  EXPECT_FALSE(is_robot_command("tracker/pose", "vigor::msg::TrackedPose"));
}

TEST(SplitWriter, SplitsBySizeAndEveryFileIsSelfContained) {
  const fs::path dir = fs::temp_directory_path() / ("vigor_split_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  // Incompressible, so that the file grows by what is written (the split counts file bytes).
  std::vector<std::uint8_t> payload(100'000);
  std::uint32_t x = 12345;
  for (auto& b : payload) b = static_cast<std::uint8_t>((x = x * 1664525u + 1013904223u) >> 24);
  {
    vigor::mcap::WriterOptions w;
    w.chunk_size = 200'000;
    w.sync_on_chunk_close = false;
    SplitWriter files(dir / "rec.mcap", SplitOptions{500'000, {}}, w);
    const auto key = files.add_topic({"camera/a/image", "vigor::msg::Image", "struct X {};", {}});
    for (int i = 0; i < 20; ++i) files.write(key, 1000 + i, 1000 + i, i, payload);
    files.close();
    EXPECT_GE(files.files().size(), 3u);
    EXPECT_EQ(files.files().front(), dir / "rec_0.mcap");
  }
  std::uint64_t total = 0;
  for (int i = 0; fs::exists(dir / ("rec_" + std::to_string(i) + ".mcap")); ++i) {
    vigor::mcap::McapReader reader(dir / ("rec_" + std::to_string(i) + ".mcap"));
    EXPECT_TRUE(reader.indexed());
    ASSERT_EQ(reader.channels().size(), 1u);
    EXPECT_EQ(reader.schemas().begin()->second.name, "vigor::msg::Image");
    total += reader.info().message_count;
  }
  EXPECT_EQ(total, 20u);
  fs::remove_all(dir);
}
