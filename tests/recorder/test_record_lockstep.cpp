// The diagnosis claim of issue 6: replaying a recording's images into a fresh edge_tracker in
// lockstep (`vigor play --lockstep`) reproduces the recorded poses for every image the live
// tracker processed, given the same initial pose and a live run that dropped no image.
//
// Live: sim_camera (5 Hz, slow enough that the tracker never drops an image) renders the cell
// for joint states this test publishes (the RX90 ready pose, wrist turning slowly), edge_tracker
// tracks, vigor_record records everything. Replay: the live tracker is gone; a fresh
// edge_tracker with the same parameters gets the recorded images from `vigor play --lockstep`,
// a second vigor_record keeps its poses. Every replayed pose must equal the live one, field by
// field (exact double equality).
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <map>
#include <thread>
#include <vigor/mcap/reader.hpp>

#include "recorder_test_support.hpp"
#include "vigor/kinematics/rx90.hpp"
#include "vigor/dds_raw/topic_graph.hpp"
#include "vigor/idl_reflect/decode.hpp"
#include "vigor/idl_reflect/schema.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/test/test_env.hpp"

using namespace vigor::recorder::test;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

std::string deploy(const std::string& file) {
  return vigor::test::source_dir() + "/deploy/" + file;
}

// As deploy/cell-eye-in-hand.yaml: the commissioning pose, 5 mm and 2 degrees off the truth.
const char* kInitialPose =
    "initial_pose=[0.00397627, -0.003, 0.36464, 0.0155833, 3.11631, -0.0389583]";
constexpr double kCameraRateHz = 5;
constexpr auto kLiveRun = 8s;
constexpr double kWristRadPerS = 0.03;  // about 2 px of image motion per frame at 5 Hz

std::vector<std::string> tracker_command(const std::string& name) {
  return {vigor::test::bin("edge_tracker"),
          "--name",
          name,
          "--domain",
          domain(),
          "--set",
          "model_file=" + deploy("models/ship_part.obj"),
          "--set",
          "camera_info_file=" + deploy("config/eye_camera.yaml"),
          "--set",
          "camera_id=eye",
          "--set",
          "image_source=image",
          "--set",
          kInitialPose};
}

vigor::msg::JointState joint_state(double t_s) {
  auto q = vigor::kinematics::rx90_ready_joints();
  q(5) += kWristRadPerS * t_s;
  vigor::msg::JointState m;
  m.header().stamp_ns(vigor::runtime::now_ns());
  m.header().frame_id("base");
  m.name({"joint_1", "joint_2", "joint_3", "joint_4", "joint_5", "joint_6"});
  m.position({q(0), q(1), q(2), q(3), q(4), q(5)});
  m.velocity(std::vector<double>(6, 0.0));
  return m;
}

// Decoded with the schema stored in the file, keyed by a sequence field.
struct Decoded {
  std::map<std::uint64_t, vigor::idl_reflect::Json> by_seq;
  std::map<std::uint64_t, std::vector<std::uint8_t>> payload;
};

Decoded read_topic(const fs::path& file, const std::string& topic, const std::string& seq_field) {
  vigor::mcap::McapReader reader(file);
  const auto parsed = parse_schemas(reader);
  Decoded out;
  vigor::mcap::MessageFilter filter;
  filter.topics = {topic};
  auto cursor = reader.messages(filter);
  while (auto v = cursor.next()) {
    auto j = vigor::idl_reflect::decode(parsed.at(v->schema->id), v->schema->name, v->message.data);
    const std::uint64_t seq = seq_field == "header.seq" ? j["header"]["seq"].get<std::uint64_t>()
                                                        : j[seq_field].get<std::uint64_t>();
    EXPECT_FALSE(out.by_seq.count(seq)) << topic << ": " << seq_field << " " << seq << " twice";
    out.by_seq[seq] = std::move(j);
    out.payload[seq].assign(v->message.data.begin(), v->message.data.end());
  }
  return out;
}

using RecordLockstep = TempDirTest;

}  // namespace

TEST_F(RecordLockstep, ReplayReproducesEveryLivePose) {
  const fs::path live_file = dir_ / "live.mcap";
  const fs::path replay_file = dir_ / "replay.mcap";

  // ---- Live run ------------------------------------------------------------------------------
  Lines tracker_out, camera_out, recorder_out;
  auto tracker = start(tracker_command("edge_tracker"), tracker_out);
  auto camera =
      start({vigor::test::bin("sim_camera"), "--name", "sim_camera", "--domain", domain(), "--set",
             "model_file=" + deploy("models/ship_part.obj"), "--set",
             "camera_info_file=" + deploy("config/eye_camera.yaml"), "--set", "camera_id=eye",
             "--set", "rate_hz=" + std::to_string(kCameraRateHz), "--set", "latency_ms=20"},
            camera_out);
  auto recorder =
      start({vigor::test::bin("vigor_record"), "--domain", domain(), "-o", live_file.string()},
            recorder_out);
  ASSERT_TRUE(wait_recording(recorder_out, {"camera/eye/image", "tracker/pose"}, 60s))
      << recorder_out.dump();

  // The images must reach the tracker and the recorder from the first one on: no joint state
  // (hence no image) until both read camera/eye/image.
  {
    vigor::dds_raw::TopicGraph graph(vigor::runtime::ParticipantOptions{
        "lockstep_test_graph", vigor::test::domain_id(), "", "vigor_participant"});
    ASSERT_TRUE(vigor::test::eventually(
        [&] {
          const auto topic = graph.topic("camera/eye/image");
          return topic && topic->writers.size() == 1 && topic->readers.size() >= 2;
        },
        30s))
        << "camera/eye/image needs the tracker's and the recorder's readers";
  }
  std::this_thread::sleep_for(1s);  // the camera's writer matches them too

  vigor::runtime::Participant participant(vigor::runtime::ParticipantOptions{
      "lockstep_test_robot", vigor::test::domain_id(), "", "vigor_participant"});
  vigor::runtime::Publisher<vigor::msg::JointState> joints(participant, "robot/joint_state",
                                                           vigor::runtime::QosKind::kState);
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < kLiveRun) {
    joints.publish(
        joint_state(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()));
    std::this_thread::sleep_for(20ms);
  }
  // Camera first, then a moment for the tracker to answer the last image and the recorder to
  // get it.
  EXPECT_TRUE(camera->stop().success()) << camera_out.dump();
  std::this_thread::sleep_for(1500ms);
  recorder->send_signal(SIGINT);
  ASSERT_TRUE(recorder->wait_for(30s).value_or(ExitStatus{}).success()) << recorder_out.dump();
  EXPECT_TRUE(tracker->stop().success()) << tracker_out.dump();

  const Decoded images = read_topic(live_file, "camera/eye/image", "header.seq");
  const Decoded live = read_topic(live_file, "tracker/pose", "image_seq");
  ASSERT_GE(images.by_seq.size(), 20u) << recorder_out.dump() << camera_out.dump();

  // What the claim needs of the live run: the tracker processed every image, and the file has
  // every image it processed. Compared: the images up to the first that breaks this (after it the
  // replayed tracker would see a different sequence of images than the live one).
  std::vector<std::uint64_t> compared;
  std::string broken;
  std::uint64_t expected_seq = images.by_seq.begin()->first;
  for (const auto& [seq, image] : images.by_seq) {
    if (seq != expected_seq) {
      broken = "image " + std::to_string(expected_seq) + " is missing from the recording";
      break;
    }
    if (!live.by_seq.count(seq)) {
      broken = "the live tracker did not answer image " + std::to_string(seq);
      break;
    }
    compared.push_back(seq);
    ++expected_seq;
  }
  if (broken.empty() && !live.by_seq.empty() && live.by_seq.begin()->first < compared.front()) {
    broken = "the live tracker processed an image before the recording's first";
    compared.clear();
  }
  // The live run is slow enough to drop nothing; if a loaded machine still made it drop, the
  // claim is checked on the images before the drop, and there must be enough of them.
  EXPECT_TRUE(broken.empty()) << broken << " (every image should have been recorded and tracked)";
  ASSERT_GE(compared.size(), 15u) << broken;

  // ---- Replay into a fresh tracker ----------------------------------------------------------
  Lines fresh_out, replay_recorder_out, play_out;
  auto fresh = start(tracker_command("edge_tracker"), fresh_out);
  auto replay_recorder = start({vigor::test::bin("vigor_record"), "--domain", domain(), "-o",
                                replay_file.string(), "--topics", "tracker/pose"},
                               replay_recorder_out);
  ASSERT_TRUE(wait_recording(replay_recorder_out, {"tracker/pose"}, 60s))
      << replay_recorder_out.dump();
  ChildProcess play(ProcessSpec{{vigor::test::bin("vigor_play"), live_file.string(), "--domain",
                                 domain(), "--lockstep", "--wait-for-readers", "30"},
                                {},
                                play_out.sink(),
                                {}});
  const auto played = play.wait_for(120s);
  ASSERT_TRUE(played && played->success()) << play_out.dump();
  EXPECT_TRUE(play_out.contains("not playing tracker/pose: the answer topic of --lockstep"))
      << play_out.dump();
  EXPECT_TRUE(play_out.contains("lockstep: " + std::to_string(images.by_seq.size()) +
                                " images answered, 0 missed"))
      << play_out.dump();
  std::this_thread::sleep_for(500ms);
  replay_recorder->send_signal(SIGINT);
  ASSERT_TRUE(replay_recorder->wait_for(30s).value_or(ExitStatus{}).success())
      << replay_recorder_out.dump();
  EXPECT_TRUE(fresh->stop().success()) << fresh_out.dump();

  const Decoded replayed = read_topic(replay_file, "tracker/pose", "image_seq");
  std::size_t identical_bytes = 0, tracking = 0;
  for (const std::uint64_t seq : compared) {
    ASSERT_TRUE(replayed.by_seq.count(seq)) << "no replayed pose for image " << seq;
    const auto& a = live.by_seq.at(seq);
    const auto& b = replayed.by_seq.at(seq);
    // Exact: every double bit for bit (JSON keeps doubles as doubles), strings, counts, status.
    EXPECT_EQ(a, b) << "image " << seq << ":\n live   " << a.dump() << "\n replay " << b.dump();
    identical_bytes += live.payload.at(seq) == replayed.payload.at(seq) ? 1 : 0;
    tracking += a["status"] == "TRACKING_OK" ? 1 : 0;
  }
  EXPECT_GT(tracking, compared.size() / 2) << "the tracker was tracking, not just initialising";
  RecordProperty("images_compared", static_cast<int>(compared.size()));
  RecordProperty("payloads_byte_identical", static_cast<int>(identical_bytes));
  std::cout << compared.size() << " images compared, " << tracking << " TRACKING_OK, "
            << identical_bytes << " payloads byte-identical\n";
}
