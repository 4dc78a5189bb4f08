// Issue 16 part 4: a program of another vendor's DDS joins the cell. The eye-in-hand cell runs
// (vigor launch deploy/cell-eye-in-hand.yaml, Fast DDS under deploy/dds/one-host.xml) and
// vigor_cyclone_echo (Eclipse Cyclone DDS, idlc's types, no project code) reads its topics. Each
// value it decodes is checked against what a Fast DDS reader in this process received for the
// same sample (cycle_index, seq), so a layout or representation mismatch cannot pass as
// "received". The test runs in a network namespace of its own (root, else skipped): loopback
// multicast on, nothing can leave, and a domain id of its own.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "vigor/dds_raw/topic_graph.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/test/loopback_namespace.hpp"
#include "vigor/test/output_lines.hpp"
#include "vigor/test/run_command.hpp"
#include "vigor/test/test_env.hpp"

using namespace vigor;
using namespace std::chrono_literals;
using nlohmann::json;

namespace {

// What docs/topics.md tells a Cyclone user to set: lo, with multicast, as the cell's Fast DDS
// participants (interface whitelist 127.0.0.1, discovery on 239.255.0.1 joined on lo).
const std::string kLoopbackMulticast =
    "<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/></Interfaces>"
    "</General>";
// The alternative without multicast: unicast discovery to 127.0.0.1.
const std::string kLoopbackPeers =
    "<General><AllowMulticast>false</AllowMulticast><Interfaces><NetworkInterface name=\"lo\"/>"
    "</Interfaces></General><Discovery><Peers><Peer address=\"127.0.0.1\"/></Peers></Discovery>";

// The full serialized size of an ImageFrame (CDR header, fixed fields, the whole 10 MB array),
// whatever part of the array a frame uses.
constexpr std::size_t kImageFrameSerialized = 4 + 132 + 10027008;

std::string fnv1a(const std::vector<uint8_t>& data) {
  uint64_t h = 0xcbf29ce484222325ull;
  for (uint8_t b : data) {
    h ^= b;
    h *= 0x100000001b3ull;
  }
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

struct Echo {
  int exit_code = -1;
  std::vector<json> samples;  // stdout's JSON objects
  std::string output;         // everything, for failure messages
};

Echo parse_echo(const std::string& output, int exit_code) {
  Echo e;
  e.exit_code = exit_code;
  e.output = output;
  std::istringstream lines(output);
  for (std::string line; std::getline(lines, line);) {
    if (!line.empty() && line.front() == '{') e.samples.push_back(json::parse(line));
  }
  return e;
}

std::vector<std::string> echo_argv(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {test::bin("vigor_cyclone_echo"), "--domain",
                                   std::to_string(test::domain_id())};
  argv.insert(argv.end(), args.begin(), args.end());
  return argv;
}

// Runs vigor_cyclone_echo to its end. `uri` empty: the program's own default.
Echo cyclone_echo(const std::vector<std::string>& args,
                  const std::string& uri = kLoopbackMulticast) {
  test::RunOptions o;
  o.timeout = 90s;
  o.env["CYCLONEDDS_URI"] = uri;
  const auto r = test::run_command(echo_argv(args), o);
  return parse_echo(r.output, r.exit_code());
}

// The Fast DDS side: what a reader built on the project's own types received, by sample.
struct FastDdsView {
  std::mutex mutex;
  std::map<uint64_t, std::vector<double>> joint_positions;  // by cycle_index
  std::map<uint64_t, msg::TrackedPose> poses;               // by header.seq
  std::map<uint64_t, std::string> image_checksums;          // by header.seq

  template <class Map>
  static void keep_recent(Map& m, std::size_t n) {
    while (m.size() > n) m.erase(m.begin());
  }
};

// Where each thread of a process waits (once, the launcher printed its first line and nothing
// more for 90 s while another cell ran on the machine; not reproduced since).
std::string where_is(pid_t pid) {
  std::string out = "--- threads of pid " + std::to_string(pid) + " ---\n";
  std::error_code ec;
  for (const auto& task :
       std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/task", ec)) {
    std::string wchan, stat;
    std::getline(std::ifstream(task.path() / "wchan"), wchan);
    std::getline(std::ifstream(task.path() / "stat"), stat);
    out += task.path().filename().string() + " wchan=" + wchan + " stat=" + stat + "\n";
  }
  return out;
}

// The running cell and this process's Fast DDS participant, shared by every case (the cell takes
// seconds to come up; each case reads it as another program would, from outside).
struct Cell {
  std::filesystem::path run_dir;
  dds_raw::TopicGraph graph;
  FastDdsView view;
  runtime::Subscriber<msg::JointState> joints;
  runtime::Subscriber<msg::TrackedPose> poses;
  test::OutputLines launch_log;
  std::unique_ptr<runtime::ChildProcess> launch;

  Cell()
      : run_dir(std::filesystem::temp_directory_path() /
                ("vigor_cyclone_interop_" + std::to_string(::getpid()))),
        graph(runtime::ParticipantOptions{"test_cyclone_interop", test::domain_id(), "",
                                          "vigor_participant"}),
        joints(graph.participant(), "robot/joint_state", runtime::QosKind::kState,
               [this](const msg::JointState& m, const runtime::SampleMeta&) {
                 std::lock_guard lock(view.mutex);
                 view.joint_positions[m.cycle_index()] = m.position();
                 FastDdsView::keep_recent(view.joint_positions, 20000);
               }),
        poses(graph.participant(), "tracker/pose", runtime::QosKind::kState,
              [this](const msg::TrackedPose& m, const runtime::SampleMeta&) {
                std::lock_guard lock(view.mutex);
                view.poses[m.header().seq()] = m;
                FastDdsView::keep_recent(view.poses, 5000);
              }) {
    std::filesystem::create_directories(run_dir);
    // The controller's default TCP port is free: this namespace has nothing else on it.
    launch = std::make_unique<runtime::ChildProcess>(runtime::ProcessSpec{
        {test::bin("vigor"), "launch", test::source_dir() + "/deploy/cell-eye-in-hand.yaml",
         "--domain", std::to_string(test::domain_id())},
        {{"VIGOR_RUN_DIR", run_dir.string()}},
        launch_log.sink(),
        {}});
    if (!test::eventually([&] { return launch_log.contains("all processes ready"); }, 90s)) {
      const std::string why =
          "the cell did not come up\n" + launch_log.dump() + where_is(launch->pid());
      stop();  // no destructor runs for a constructor that throws
      throw std::runtime_error(why);
    }
  }
  ~Cell() { stop(); }
  // SIGTERM, so that the launcher stops its processes (SIGKILL would leave that to PDEATHSIG).
  void stop() {
    if (launch) {
      const auto status = launch->stop(20s);
      if (!status.success()) std::cerr << "vigor launch: " << status.describe() << "\n";
      launch.reset();
    }
    std::error_code ec;
    std::filesystem::remove_all(run_dir, ec);
  }
};

class CycloneInterop : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // First, while this process has one thread: every thread made later is in the namespace.
    skip_reason() = test::enter_loopback_namespace({});
    if (!skip_reason().empty()) return;
    try {
      cell() = std::make_unique<Cell>();
    } catch (const std::exception& e) {
      setup_error() = e.what();
    }
  }
  static void TearDownTestSuite() { cell().reset(); }
  void SetUp() override {
    if (!skip_reason().empty()) GTEST_SKIP() << skip_reason();
    ASSERT_TRUE(cell()) << setup_error();
  }
  void TearDown() override {
    if (HasFailure() && cell()) std::cerr << "--- vigor launch ---\n" << cell()->launch_log.dump();
  }

  static std::string& skip_reason() {
    static std::string s;
    return s;
  }
  static std::string& setup_error() {
    static std::string s;
    return s;
  }
  static std::unique_ptr<Cell>& cell() {
    static std::unique_ptr<Cell> c;
    return c;
  }
  FastDdsView& fast_dds() { return cell()->view; }
};

// A Fast DDS reader of the compact images, for the cases that compare bytes.
std::unique_ptr<runtime::Subscriber<msg::Image>> fast_dds_image_reader(Cell& cell) {
  return std::make_unique<runtime::Subscriber<msg::Image>>(
      cell.graph.participant(), "camera/eye/image", runtime::QosKind::kImage,
      [&cell](const msg::Image& m, const runtime::SampleMeta&) {
        const std::string sum = fnv1a(m.data());
        std::lock_guard lock(cell.view.mutex);
        cell.view.image_checksums[m.header().seq()] = sum;
        FastDdsView::keep_recent(cell.view.image_checksums, 2000);
      });
}

TEST_F(CycloneInterop, SeesEveryWriterUnderTheTypeNameFastDdsRegistered) {
  struct Expected {
    std::string topic, type, reliability, durability;
    int writers;
  };
  const std::vector<Expected> expected = {
      {"tracker/pose", "vigor::msg::TrackedPose", "reliable", "volatile", 1},
      {"robot/joint_state", "vigor::msg::JointState", "reliable", "volatile", 1},
      {"camera/eye/image", "vigor::msg::Image", "best_effort", "volatile", 1},
      {"camera/eye/frame", "vigor::msg::ImageFrame", "best_effort", "volatile", 1},
      {"camera/eye/info", "vigor::msg::CameraInfo", "reliable", "transient_local", 1},
      {"robot/status", "vigor::msg::RobotStatus", "reliable", "transient_local", 1},
      {"robot/cmd_screw", "vigor::msg::VelocityScrew", "reliable", "volatile", 1},
      {"health", "vigor::msg::Health", "reliable", "transient_local", 4},
  };
  for (const auto& x : expected) {
    const Echo e = cyclone_echo({"--discover", "--topic", x.topic, "--count",
                                 std::to_string(x.writers), "--timeout-s", "10"});
    ASSERT_EQ(e.exit_code, 0) << e.output;
    ASSERT_EQ(e.samples.size(), static_cast<std::size_t>(x.writers)) << e.output;
    // Fast DDS's own discovery of the same writers: the name it registered.
    const auto fast = cell()->graph.topic(x.topic);
    ASSERT_TRUE(fast.has_value()) << x.topic;
    ASSERT_FALSE(fast->writers.empty()) << x.topic;
    for (const auto& w : e.samples) {
      EXPECT_EQ(w["type_name"], x.type) << x.topic;
      EXPECT_EQ(w["type_name"], fast->writers.front().type_name) << x.topic;
      EXPECT_EQ(w["qos"]["reliability"], x.reliability) << x.topic;
      EXPECT_EQ(w["qos"]["durability"], x.durability) << x.topic;
      EXPECT_TRUE(w["qos"]["partition"].empty()) << x.topic;
      // Fast DDS 2.9 (fastddsgen without -typeobject) announces no XTypes type information, so
      // Cyclone matches on the name alone, and no data representation, which means XCDR1.
      EXPECT_EQ(w["type_information"], false) << x.topic;
      EXPECT_EQ(w["qos"]["data_representation"], json::array({"XCDR1"})) << x.topic;
      if (x.topic == "robot/cmd_screw") {
        // The servo offers a deadline; a reader must request one no shorter, or none.
        ASSERT_TRUE(w["qos"]["deadline_ms"].is_number()) << w.dump();
        std::cout << "measured: robot/cmd_screw's writer offers a deadline of "
                  << w["qos"]["deadline_ms"] << " ms\n";
        EXPECT_GT(w["qos"]["deadline_ms"].get<double>(), 0);
      } else {
        EXPECT_TRUE(w["qos"]["deadline_ms"].is_null()) << w.dump();
      }
    }
  }
}

TEST_F(CycloneInterop, JointStatesAreTheValuesAFastDdsReaderSaw) {
  const Echo e = cyclone_echo({"--topic", "robot/joint_state", "--type", "JointState", "--count",
                               "100", "--timeout-s", "20"});
  ASSERT_EQ(e.exit_code, 0) << e.output;
  ASSERT_EQ(e.samples.size(), 100u);
  std::this_thread::sleep_for(200ms);  // the Fast DDS reader's last ones
  const std::vector<std::string> names = {"j1", "j2", "j3", "j4", "j5", "j6", "turntable"};
  std::size_t compared = 0;
  uint64_t previous = 0;
  for (const auto& s : e.samples) {
    EXPECT_EQ(s["type"], "vigor::msg::JointState");
    EXPECT_EQ(s["encapsulation"], "CDR_LE");  // XCDR1, little endian
    EXPECT_EQ(s["header"]["frame_id"], "base");
    EXPECT_EQ(s["name"].get<std::vector<std::string>>(), names);
    const auto q = s["position"].get<std::vector<double>>();
    ASSERT_EQ(q.size(), names.size()) << s.dump();
    for (double v : q)
      EXPECT_TRUE(std::isfinite(v) && std::abs(v) < 2 * std::numbers::pi) << s.dump();
    EXPECT_EQ(s["velocity"].size(), names.size());
    const uint64_t cycle = s["cycle_index"];
    EXPECT_GT(cycle, previous);
    previous = cycle;
    std::lock_guard lock(fast_dds().mutex);
    const auto it = fast_dds().joint_positions.find(cycle);
    if (it == fast_dds().joint_positions.end()) continue;
    ++compared;
    EXPECT_EQ(q, it->second) << "cycle " << cycle;  // bit for bit
  }
  std::cout << "measured: " << compared << " of 100 joint states compared with Fast DDS's\n";
  EXPECT_GE(compared, 50u) << "too few of the same cycles in both readers";
  // A best-effort reader of the reliable writer matches too (it requests less).
  const Echo best_effort = cyclone_echo({"--topic", "robot/joint_state", "--type", "JointState",
                                         "--qos", "image", "--count", "5", "--timeout-s", "20"});
  ASSERT_EQ(best_effort.exit_code, 0) << best_effort.output;
  EXPECT_EQ(best_effort.samples.back()["name"].get<std::vector<std::string>>(), names);
}

TEST_F(CycloneInterop, PoseIsTrackingNearThePartAsAFastDdsReaderSawIt) {
  // The tracker starts from its commissioning pose and is TRACKING within a few frames.
  ASSERT_TRUE(test::eventually(
      [&] {
        std::lock_guard lock(fast_dds().mutex);
        return !fast_dds().poses.empty() &&
               fast_dds().poses.rbegin()->second.status() == msg::TRACKING_OK;
      },
      30s))
      << "the tracker never tracked";
  const Echo e = cyclone_echo(
      {"--topic", "tracker/pose", "--type", "TrackedPose", "--count", "25", "--timeout-s", "20"});
  ASSERT_EQ(e.exit_code, 0) << e.output;
  ASSERT_EQ(e.samples.size(), 25u);
  std::this_thread::sleep_for(200ms);
  std::size_t compared = 0;
  for (const auto& s : e.samples) {
    EXPECT_EQ(s["type"], "vigor::msg::TrackedPose");
    EXPECT_EQ(s["status"], "TRACKING_OK") << s.dump();
    EXPECT_EQ(s["child_frame_id"], "object");
    const auto t = s["translation"].get<std::vector<double>>();
    const auto r = s["rotation"].get<std::vector<double>>();
    ASSERT_EQ(t.size(), 3u);
    ASSERT_EQ(r.size(), 4u);
    // The part is 0.36 m ahead of the camera (deploy/cell-eye-in-hand.yaml's initial_pose).
    EXPECT_NEAR(t[2], 0.3646, 0.02) << s.dump();
    EXPECT_LT(std::hypot(t[0], t[1]), 0.02) << s.dump();
    EXPECT_NEAR(std::sqrt(r[0] * r[0] + r[1] * r[1] + r[2] * r[2] + r[3] * r[3]), 1.0, 1e-6);
    EXPECT_GT(s["nodes_matched"].get<int>(), 0);
    std::lock_guard lock(fast_dds().mutex);
    const auto it = fast_dds().poses.find(s["header"]["seq"].get<uint64_t>());
    if (it == fast_dds().poses.end()) continue;
    ++compared;
    const auto& f = it->second;
    EXPECT_EQ(t, std::vector<double>(f.translation().begin(), f.translation().end()));
    EXPECT_EQ(r, std::vector<double>(f.rotation().begin(), f.rotation().end()));
    EXPECT_EQ(s["image_seq"].get<uint64_t>(), f.image_seq());
    EXPECT_EQ(s["residual_px"].get<double>(), f.residual_px());
  }
  std::cout << "measured: pose z " << e.samples.back()["translation"][2] << " m, " << compared
            << " of 25 poses compared with Fast DDS's\n";
  EXPECT_GE(compared, 20u);
}

TEST_F(CycloneInterop, ACycloneReaderAloneStartsTheCompactImages) {
  // Nobody in the cell reads the compact stream, so the camera does not publish it...
  const auto before = cell()->graph.topic("camera/eye/image");
  ASSERT_TRUE(before && !before->writers.empty());
  ASSERT_TRUE(before->readers.empty()) << "a reader of camera/eye/image is already there";
  // ...until this reader matches.
  test::OutputLines lines;
  runtime::ChildProcess echo(
      runtime::ProcessSpec{echo_argv({"--topic", "camera/eye/image", "--type", "Image", "--count",
                                      "25", "--timeout-s", "20"}),
                           {{"CYCLONEDDS_URI", kLoopbackMulticast}},
                           lines.sink(),
                           {}});
  // What Fast DDS sees of the Cyclone reader while it runs.
  std::optional<dds_raw::EndpointInfo> reader;
  test::eventually(
      [&] {
        const auto t = cell()->graph.topic("camera/eye/image");
        if (t && !t->readers.empty()) reader = t->readers.front();
        return reader.has_value();
      },
      10s);
  const auto status = echo.wait_for(60s);
  ASSERT_TRUE(status && status->success()) << lines.dump();
  ASSERT_TRUE(reader.has_value()) << "Fast DDS never saw the Cyclone reader";
  EXPECT_EQ(reader->type_name, "vigor::msg::Image");
  EXPECT_FALSE(reader->reliable);
  std::cout << "measured: Fast DDS sees the Cyclone reader as '" << reader->type_name << "' "
            << reader->qos_summary() << ", participant '" << reader->participant_name << "'\n";

  const Echo e = parse_echo(lines.dump(), 0);
  ASSERT_EQ(e.samples.size(), 25u) << lines.dump();
  const std::string black = fnv1a(std::vector<uint8_t>(640 * 480, 0));
  uint64_t previous = 0;
  for (const auto& s : e.samples) {
    EXPECT_EQ(s["type"], "vigor::msg::Image");
    EXPECT_EQ(s["encapsulation"], "CDR_LE");
    EXPECT_EQ(s["width"], 640);
    EXPECT_EQ(s["height"], 480);
    EXPECT_EQ(s["encoding"], "mono8");
    EXPECT_EQ(s["step"], 640);
    EXPECT_EQ(s["data_length"].get<uint64_t>(),
              s["step"].get<uint64_t>() * s["height"].get<uint64_t>());
    EXPECT_NE(s["checksum"], black) << "an empty image";
    EXPECT_GT(s["header"]["seq"].get<uint64_t>(), previous);
    previous = s["header"]["seq"];
  }
}

TEST_F(CycloneInterop, ImagesAreTheBytesAFastDdsReaderSaw) {
  const auto fast_reader = fast_dds_image_reader(*cell());
  ASSERT_TRUE(test::eventually([&] { return fast_reader->matched() > 0; }, 10s));
  const Echo e = cyclone_echo(
      {"--topic", "camera/eye/image", "--type", "Image", "--count", "25", "--timeout-s", "20"});
  ASSERT_EQ(e.exit_code, 0) << e.output;
  std::this_thread::sleep_for(300ms);
  std::size_t compared = 0;
  for (const auto& s : e.samples) {
    std::lock_guard lock(fast_dds().mutex);
    const auto it = fast_dds().image_checksums.find(s["header"]["seq"].get<uint64_t>());
    if (it == fast_dds().image_checksums.end()) continue;
    ++compared;
    EXPECT_EQ(s["checksum"], it->second) << "seq " << s["header"]["seq"];
  }
  std::cout << "measured: " << compared << " of " << e.samples.size()
            << " images compared byte for byte (FNV-1a) with Fast DDS's\n";
  EXPECT_GE(compared, 15u);
}

TEST_F(CycloneInterop, LatchedTopicsReachALateCycloneReader) {
  // camera/eye/info is written once, when the camera starts: only durability can deliver it.
  const int64_t started_ns = runtime::now_ns();
  const Echo info = cyclone_echo(
      {"--topic", "camera/eye/info", "--type", "CameraInfo", "--count", "1", "--timeout-s", "10"});
  ASSERT_EQ(info.exit_code, 0) << info.output;
  const auto& i = info.samples.at(0);
  EXPECT_LT(i["source_timestamp_ns"].get<int64_t>(), started_ns) << "not the late-joiner copy";
  EXPECT_EQ(i["width"], 640);
  EXPECT_EQ(i["height"], 480);
  EXPECT_EQ(i["k"].get<std::vector<double>>(),
            (std::vector<double>{800, 0, 319.5, 0, 800, 239.5, 0, 0, 1}));  // eye_camera.yaml
  EXPECT_EQ(i["distortion_model"], "plumb_bob");
  // A volatile reader matches the same writer and gets nothing.
  const Echo volatile_info = cyclone_echo({"--topic", "camera/eye/info", "--type", "CameraInfo",
                                           "--qos", "state", "--count", "1", "--timeout-s", "4"});
  EXPECT_EQ(volatile_info.exit_code, 1) << volatile_info.output;
  EXPECT_TRUE(volatile_info.samples.empty());
  EXPECT_NE(volatile_info.output.find("1 writer(s) matched"), std::string::npos)
      << volatile_info.output;

  const Echo status = cyclone_echo(
      {"--topic", "robot/status", "--type", "RobotStatus", "--count", "1", "--timeout-s", "10"});
  ASSERT_EQ(status.exit_code, 0) << status.output;
  EXPECT_EQ(status.samples.at(0)["mode"], "ROBOT_DISARMED") << status.output;
  EXPECT_EQ(status.samples.at(0)["controller_connected"], true);
  EXPECT_EQ(status.samples.at(0)["fault_code"], 0);

  const Echo health =
      cyclone_echo({"--topic", "health", "--type", "Health", "--count", "8", "--timeout-s", "15"});
  ASSERT_EQ(health.exit_code, 0) << health.output;
  std::map<std::string, json> last;
  for (const auto& h : health.samples) last[h["name"]] = h;
  for (const char* name : {"robot_gateway", "sim_camera", "edge_tracker", "pose_servo"}) {
    ASSERT_TRUE(last.count(name)) << name << "\n" << health.output;
    EXPECT_EQ(last[name]["pid"].get<int>() > 0, true);
    EXPECT_GT(last[name]["uptime_s"].get<double>(), 0);
  }
  EXPECT_EQ(last["edge_tracker"]["message"], "TRACKING");
  EXPECT_GT(last["sim_camera"]["stats"]["published"].get<double>(), 0);
}

TEST_F(CycloneInterop, AMismatchedReaderIsNotMatchedAndSaysWhy) {
  struct Case {
    std::vector<std::string> args;
    std::string why;
  };
  const std::vector<Case> cases = {
      // A reliable reader of a best-effort writer.
      {{"--topic", "camera/eye/image", "--type", "Image", "--qos", "state"},
       "incompatible QoS: RELIABILITY"},
      // A transient-local reader of a volatile writer.
      {{"--topic", "tracker/pose", "--type", "TrackedPose", "--qos", "latched"},
       "incompatible QoS: DURABILITY"},
      // Fast DDS 2.9 writes XCDR1 only.
      {{"--topic", "robot/joint_state", "--type", "JointState", "--data-representation", "xcdr2"},
       "incompatible QoS: DATA_REPRESENTATION"},
      // A requested deadline that no writer of the state kind offers.
      {{"--topic", "robot/joint_state", "--type", "JointState", "--deadline-ms", "50"},
       "incompatible QoS: DEADLINE"},
      // Another type name on the topic: discovered, never matched, no QoS to blame.
      {{"--topic", "robot/joint_state", "--type", "TrackedPose"},
       "discovered (type 'vigor::msg::JointState') but none matched"},
  };
  for (auto c : cases) {
    c.args.insert(c.args.end(), {"--count", "1", "--timeout-s", "4"});
    const Echo e = cyclone_echo(c.args);
    EXPECT_EQ(e.exit_code, 1) << e.output;
    EXPECT_TRUE(e.samples.empty()) << e.output;
    EXPECT_NE(e.output.find(c.why), std::string::npos) << e.output;
  }
}

// Checks the plain frames a Cyclone reader got against the compact images of the same seq that
// the Fast DDS reader got; how many of the frames published over their span came, 0..1.
double check_frames(const Echo& e, FastDdsView& view, const std::string& label) {
  std::size_t compared = 0;
  std::lock_guard lock(view.mutex);
  for (const auto& s : e.samples) {
    // Whatever part of the array a frame uses, the whole plain type crosses the wire.
    EXPECT_EQ(s["serialized_size"].get<std::size_t>(), kImageFrameSerialized);
    EXPECT_EQ(s["type"], "vigor::msg::ImageFrame");
    EXPECT_EQ(s["encapsulation"], "CDR_LE");
    EXPECT_EQ(s["width"], 640);
    EXPECT_EQ(s["height"], 480);
    EXPECT_EQ(s["data_length"], 640 * 480);
    const auto it = view.image_checksums.find(s["header"]["seq"].get<uint64_t>());
    if (it == view.image_checksums.end()) continue;
    ++compared;
    EXPECT_EQ(s["checksum"], it->second) << "the frame and the compact image of one seq differ";
  }
  EXPECT_GE(compared, 1u) << label;
  if (e.samples.empty()) return 0;
  const uint64_t first = e.samples.front()["header"]["seq"];
  const uint64_t last = e.samples.back()["header"]["seq"];
  const double fraction =
      static_cast<double>(e.samples.size()) / static_cast<double>(last - first + 1);
  std::cout << "measured: " << label << ": " << e.samples.size() << " whole frames of the "
            << (last - first + 1) << " published (seq " << first << ".." << last << "), "
            << compared << " compared with the compact image of the same seq\n";
  return fraction;
}

// Data sharing is Fast DDS's own: a reader without it (another vendor's) is sent every plain
// frame as one 10 MB best-effort sample over UDP, ~160 fragments of which one lost loses the
// frame. How many arrive depends on the reader's socket buffer: with Cyclone's default, a few
// to a fifth (measured; not judged, it varies with the load); with 4 MiB, as Fast DDS's own
// receive buffer in deploy/dds/one-host.xml, nearly all.
TEST_F(CycloneInterop, PlainFramesReachACycloneReaderOnlyAsWholeTenMegabyteSamples) {
  const auto fast_reader = fast_dds_image_reader(*cell());
  ASSERT_TRUE(test::eventually([&] { return fast_reader->matched() > 0; }, 10s));
  std::this_thread::sleep_for(500ms);

  const Echo few = cyclone_echo(
      {"--topic", "camera/eye/frame", "--type", "ImageFrame", "--count", "2", "--timeout-s", "60"});
  std::this_thread::sleep_for(300ms);
  ASSERT_EQ(few.exit_code, 0) << few.output;
  check_frames(few, fast_dds(), "Cyclone's default socket buffer");

  uint64_t rmem_max = 0;
  std::ifstream("/proc/sys/net/core/rmem_max") >> rmem_max;
  if (rmem_max < (4u << 20)) {
    std::cout << "net.core.rmem_max " << rmem_max << " < 4 MiB: the large-buffer read is skipped\n";
    return;
  }
  const auto rate = [&] {
    std::lock_guard lock(fast_dds().mutex);
    return std::pair{std::chrono::steady_clock::now(), fast_dds().image_checksums.rbegin()->first};
  };
  const auto before = rate();
  const Echo most = cyclone_echo(
      {"--topic", "camera/eye/frame", "--type", "ImageFrame", "--count", "100", "--timeout-s",
       "20"},
      kLoopbackMulticast + "<Internal><SocketReceiveBufferSize min=\"4MiB\"/></Internal>");
  std::this_thread::sleep_for(300ms);
  const auto after = rate();
  ASSERT_EQ(most.exit_code, 0) << most.output;
  EXPECT_GT(check_frames(most, fast_dds(), "a 4 MiB socket buffer"), 0.5);
  // The camera kept its 25 Hz while a Cyclone reader was being sent its frames.
  const double hz = static_cast<double>(after.second - before.second) /
                    std::chrono::duration<double>(after.first - before.first).count();
  std::cout << "measured: the camera published " << hz << " compact images/s meanwhile\n";
  EXPECT_GT(hz, 20.0);
}

TEST_F(CycloneInterop, DiscoversWithUnicastPeersAndWithTheProgramsDefault) {
  for (const std::string& uri : {kLoopbackPeers, std::string()}) {
    const Echo e = cyclone_echo({"--topic", "robot/joint_state", "--type", "JointState", "--count",
                                 "5", "--timeout-s", "15"},
                                uri);
    ASSERT_EQ(e.exit_code, 0) << (uri.empty() ? "default" : uri) << "\n" << e.output;
    ASSERT_EQ(e.samples.size(), 5u);
    EXPECT_EQ(e.samples.back()["name"].size(), 7u);
  }
}

}  // namespace
