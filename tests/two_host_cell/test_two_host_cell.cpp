// Issue 16: the eye-in-hand cell on two hosts, for real: the vision PC (camera, tracker, servo)
// and the control PC (controller simulator, gateway) in two network namespaces joined through a
// routing namespace, each with its own /dev/shm, each started with its shipped profile and
// launch file. Packets cross the veth (nft counters), the loop converges across it with one
// host's wall clock half a second off, and with the link down nothing arrives and the arm stops.
#include <gtest/gtest.h>

#include <cmath>
#include <regex>
#include <thread>

#include "fault_analysis.hpp"
#include "two_host_cell.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/test/test_env.hpp"

namespace vigor::test {
namespace {

using namespace std::chrono_literals;
constexpr int kArmed = 2, kStopping = 3, kDisarmed = 1, kFault = 6;

std::string unique_prefix(const char* what) {
  return std::string("v16") + what + std::to_string(::getpid() % 10000);
}

TwoHostNetworkOptions network_options(const char* what) {
  TwoHostNetworkOptions o;
  o.prefix = unique_prefix(what);
  o.subnet_octet = 10;  // 10.10.1.2 and 10.10.2.2: the addresses deploy/dds/*-pc.xml name
  o.delay_tool = bin("vigor_link_delay");
  return o;
}

std::string run_dir(const char* what) {
  return std::filesystem::temp_directory_path() / (unique_prefix(what) + "_run");
}

// The demo's JSON line, as the vision launcher printed it.
std::optional<nlohmann::json> demo_result(const std::string& output) {
  const std::regex line(R"(\[eye_in_hand_demo\] (\{.*\}))");
  std::optional<nlohmann::json> out;
  for (std::sregex_iterator it(output.begin(), output.end(), line), end; it != end; ++it) {
    try {
      out = nlohmann::json::parse((*it)[1].str());
    } catch (const std::exception&) {
    }
  }
  return out;
}

// Runs the paper's experiment (eye_in_hand_demo, deploy/demo-eye-in-hand.yaml) on the vision
// PC, the control PC being up, and checks that it converged; `result` is its JSON line.
void run_demo(TwoHostCell& cell, nlohmann::json& result) {
  cell.start(Host::kVision, {source_dir() + "/deploy/demo-eye-in-hand.yaml"});
  const auto exit = cell.wait_exit(Host::kVision, 180s);
  const std::string output = cell.launcher_output(Host::kVision);
  ASSERT_TRUE(exit.has_value()) << output;
  EXPECT_TRUE(exit->success()) << exit->describe() << "\n" << output;
  const auto line = demo_result(output);
  ASSERT_TRUE(line.has_value()) << output;
  result = *line;
  EXPECT_TRUE(result.value("converged", false)) << result.dump();
}

// A stop: a latched one (FAULT), or one ramping down with a reason (a DISARM ramps without one).
bool stopped_or_latched(const nlohmann::json& status) {
  const int m = status.value("mode", -1);
  return m == kFault || (m == kStopping && !status.value("reason", "").empty());
}

class TwoHostCellTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (const std::string why = TwoHostNetwork::unavailable(); !why.empty()) GTEST_SKIP() << why;
  }
};

// The paper's experiment (teach, move away, arm, servo home) run by eye_in_hand_demo on the
// vision PC, with the control PC's wall clock 0.5 s ahead, then 0.5 s behind. No stop and no
// staleness decision may change: the gateway times screws by their echo on its own clock, the
// tracker maps the gateway's joint stamps onto its own.
TEST_F(TwoHostCellTest, ConvergesAcrossTheLinkWithTheClocksHalfASecondApart) {
  for (const std::string offset : {"+0.5s", "-0.5s"}) {
    SCOPED_TRACE("control PC's clock " + offset);
    TwoHostNetwork net(network_options("c"));
    TwoHostCellOptions o;
    o.domain = domain_id();
    o.run_dir = run_dir("c");
    o.clock_offset[Host::kControl] = offset;
    TwoHostCell cell(net, o);
    cell.start(Host::kControl);
    ASSERT_TRUE(HostProbe::wait([&] { return cell.probe(Host::kVision).mode() == kDisarmed; }, 30s))
        << "the vision PC never heard the gateway\n"
        << cell.launcher_output(Host::kControl);
    const auto before = net.counters();
    nlohmann::json result;
    ASSERT_NO_FATAL_FAILURE(run_demo(cell, result));
    EXPECT_EQ(result.value("lost_frames", -1.0), 0.0) << result.dump();

    // The gateway saw no stale screw, and its round trips were a LAN's, not half a second.
    HostProbe& control = cell.probe(Host::kControl);
    EXPECT_EQ(control.stat("robot_gateway", "screws_stale"), 0.0);
    for (const auto& s : control.events("status")) {
      EXPECT_FALSE(stopped_or_latched(s)) << s.dump();
    }
    // The gateway refused no screw as stale (above): every one answered a joint state it had
    // published less than 200 ms before. The probe's own check only shows the echoes are real
    // stamps (its reader of 250 Hz joint states misses some under load, so a few screws echo a
    // state it never saw). The tracker predicted the last frames from the joints across the
    // hosts (2: joints; without mapping the gateway's stamps onto its own clock it finds no
    // joints at its image's stamp and falls back to 1, constant velocity).
    const auto screws = control.screws();
    ASSERT_GT(screws.size(), 100u);
    EXPECT_GT(static_cast<double>(valid_screws(screws, control.joints(), {}).size()),
              0.5 * static_cast<double>(screws.size()));
    EXPECT_EQ(cell.probe(Host::kVision).stat("edge_tracker", "prediction"), 2.0);
    const auto after = net.counters();
    for (const char* c : {"discovery_to_control", "discovery_from_control", "data_to_control",
                          "data_from_control"}) {
      EXPECT_GT(after.at(c).packets, before.at(c).packets) << c;
    }
  }
}

// The discovery-server variant of docs/deployment.md: `fastdds discovery` on the control PC and
// ROS_DISCOVERY_SERVER for every process on both hosts.
TEST_F(TwoHostCellTest, ConvergesWithDiscoveryThroughAServerOnTheControlPC) {
  TwoHostNetwork net(network_options("d"));
  TwoHostCellOptions o;
  o.domain = domain_id();
  o.run_dir = run_dir("d");
  o.discovery_server = true;
  TwoHostCell cell(net, o);
  cell.start(Host::kControl);
  ASSERT_TRUE(HostProbe::wait([&] { return cell.probe(Host::kVision).mode() == kDisarmed; }, 30s))
      << cell.launcher_output(Host::kControl);
  nlohmann::json result;
  run_demo(cell, result);
}

TEST_F(TwoHostCellTest, WithTheLinkDownNothingArrivesAndTheArmStopsUntilRearmed) {
  TwoHostNetwork net(network_options("l"));
  TwoHostCellOptions o;
  o.domain = domain_id();
  o.run_dir = run_dir("l");
  TwoHostCell cell(net, o);
  HostProbe& vision = cell.probe(Host::kVision);
  HostProbe& control = cell.probe(Host::kControl);
  cell.start(Host::kControl);
  cell.start(Host::kVision);
  ASSERT_TRUE(HostProbe::wait([&] { return vision.stat("edge_tracker", "tracking") == 1; }, 60s))
      << cell.launcher_output(Host::kVision);
  // As the demo does: the tracker settles over its first frames before the pose is taught.
  std::this_thread::sleep_for(2s);
  vision.send("teach");
  ASSERT_TRUE(HostProbe::wait([&] { return vision.stat("pose_servo", "has_target") == 1; }, 20s))
      << cell.launcher_output(Host::kVision);
  const auto q = control.last_joints();
  ASSERT_TRUE(q.has_value());
  std::string move = "move-to";
  const double offset_deg[6] = {5, 4, -5, 6, 7, 9};
  for (int i = 0; i < 6; ++i) {
    move += ' ';  // (not " " + std::to_string(...): a false -Wrestrict of GCC 12)
    move += std::to_string(q->q[static_cast<std::size_t>(i)] + offset_deg[i] * M_PI / 180);
  }
  vision.send(move);
  ASSERT_TRUE(HostProbe::wait([&] { return control.mode() == 5; }, 10s)) << "move-to started";
  ASSERT_TRUE(HostProbe::wait([&] { return control.mode() == kDisarmed; }, 90s)) << "move-to done";
  ASSERT_TRUE(HostProbe::wait([&] { return vision.stat("edge_tracker", "tracking") == 1; }, 20s));
  vision.send("arm");
  ASSERT_TRUE(HostProbe::wait([&] { return control.mode() == kArmed; }, 10s));
  std::this_thread::sleep_for(1s);  // the servo is moving the arm
  ASSERT_GT(control.last_joints()->commanded, 1e-3) << "the servo does not move the arm";

  const int64_t cutting = runtime::monotonic_ns();
  net.set_link_up(false);
  // Counted from the moment the link is down (set_link_up has returned) and what was on the
  // wire has landed.
  std::this_thread::sleep_for(20ms);
  const int64_t cut = runtime::monotonic_ns();
  const auto before = net.counters();
  std::this_thread::sleep_for(2s);
  const auto during = net.counters();
  // Nothing from the control PC arrives at the vision PC, and no screw at the gateway's host.
  for (const char* c : {"discovery_from_control", "data_from_control"}) {
    EXPECT_EQ(during.at(c).packets, before.at(c).packets) << c;
  }
  const auto screws = control.screws(cut);
  EXPECT_TRUE(screws.empty()) << screws.size() << " screws crossed a cut link";
  // The gateway stopped the arm within its deadline (100 ms) plus a cycle of the last screw.
  const auto last_screw = control.screws(cutting - 1'000'000'000);
  ASSERT_FALSE(last_screw.empty());
  const auto statuses = control.events("status", cutting);
  const auto stop = std::find_if(statuses.begin(), statuses.end(), stopped_or_latched);
  ASSERT_NE(stop, statuses.end());
  const double onset_ms =
      static_cast<double>((*stop)["t"].get<int64_t>() - last_screw.back().t) * 1e-6;
  EXPECT_LT(onset_ms, 100 + 4 + 10) << "deadline + one cycle + the status's delivery";
  EXPECT_NE((*stop)["reason"].get<std::string>().find("deadline"), std::string::npos);
  EXPECT_EQ(control.last_joints()->commanded, 0.0);

  // Back up: discovery recovers by itself, screws reach the gateway again, and the arm stays
  // stopped until the operator clears and re-arms.
  const int64_t up = runtime::monotonic_ns();
  net.set_link_up(true);
  ASSERT_TRUE(HostProbe::wait([&] { return !control.screws(up).empty(); }, 15s));
  std::this_thread::sleep_for(1s);
  EXPECT_EQ(control.mode(), kFault) << control.stop_reason();
  EXPECT_EQ(control.last_joints()->commanded, 0.0);
  vision.send("clear");
  ASSERT_TRUE(HostProbe::wait([&] { return control.mode() == kDisarmed; }, 10s));
  vision.send("arm");
  ASSERT_TRUE(HostProbe::wait([&] { return vision.stat("pose_servo", "converged") == 1; }, 60s))
      << "the servo does not converge after the re-arm";
}

}  // namespace
}  // namespace vigor::test
