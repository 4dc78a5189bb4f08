// The gateway core and its controller client against a real robot_sim over loopback TCP:
// it answers every cycle, a screw stream moves the arm, the command deadline stops it (judged
// on robot_sim's own cycle timestamps), a restarted controller and a silently cut link both
// leave the gateway disarmed until the operator clears and re-arms.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "sim_fixture.hpp"
#include "vigor/test/tcp_relay.hpp"
#include "vigor/robot_gateway/controller_client.hpp"

namespace vigor::robot_gateway {
namespace {

using namespace std::chrono_literals;
using controller_link::ControllerStatus;
using robot_sim::testing::quiet_parameters;
using robot_sim::testing::SimThread;

GatewayParameters gateway_parameters(uint16_t port) {
  GatewayParameters g;
  runtime::Parameters p("robot_gateway_test");
  g.declare(p);
  p.set_override("controller.port=" + std::to_string(port));
  p.set_override("controller.backoff_initial_ms=20");
  p.set_override("controller.backoff_max_ms=100");
  p.set_override("screw.max_round_trip_ms=0");  // these screws echo no joint state
  g.validate();
  return g;
}

template <typename Pred>
bool wait_until(Pred pred, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return pred();
}

int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// A servo stand-in: sends the same camera screw at 25 Hz until stopped.
class ScrewStream {
 public:
  ScrewStream(GatewayCore& core, const Twist& twist) : core_(core), twist_(twist) {
    thread_ = std::thread([this] {
      while (!stop_) {
        ScrewInput s;
        s.frame_id = "camera";
        s.twist = twist_;
        core_.submit_screw(s);
        last_ns_ = monotonic_ns();
        std::this_thread::sleep_for(40ms);
      }
    });
  }
  ~ScrewStream() { stop(); }
  void stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  int64_t last_sent_ns() const { return last_ns_; }

 private:
  GatewayCore& core_;
  Twist twist_;
  std::atomic<bool> stop_{false};
  std::atomic<int64_t> last_ns_{0};
  std::thread thread_;
};

Twist sideways(double v) {
  Twist t = Twist::Zero();
  t[1] = v;
  return t;
}

struct Gateway {
  explicit Gateway(uint16_t port)
      : core(gateway_parameters(port), clock), client(core, core.parameters()) {
    client.start();
  }
  SteadyClock clock;
  GatewayCore core;
  ControllerClient client;
};

TEST(GatewayLink, AnswersEveryControllerCycle) {
  SimThread sim(quiet_parameters());
  Gateway gw(sim.port());
  ASSERT_TRUE(wait_until([&] { return gw.core.status().mode == Mode::kDisarmed; }, 2000ms));
  const auto snap0 = sim.server().snapshot();
  std::this_thread::sleep_for(1000ms);
  const auto snap1 = sim.server().snapshot();
  const uint64_t cycles = snap1.cycles_run - snap0.cycles_run;
  const uint64_t on_time = snap1.commands_on_time - snap0.commands_on_time;
  EXPECT_GT(cycles, 200u);
  // Every State is answered; on a loaded host (load 8 on 2 cores when this was written) a few
  // percent of the answers miss their cycle, which the watchdog tolerates (4 in a row).
  EXPECT_GE(on_time, cycles * 90 / 100) << on_time << " of " << cycles;
  std::printf("{\"cycles\": %lu, \"answered_on_time\": %lu}\n", static_cast<unsigned long>(cycles),
              static_cast<unsigned long>(on_time));
  EXPECT_EQ(snap1.status, ControllerStatus::kRunning);  // zero commands on time: no watchdog
  EXPECT_EQ(snap1.faults & controller_link::fault::kWatchdog, 0u);
  EXPECT_EQ(snap1.velocity, kinematics::JointVector::Zero());
  EXPECT_EQ(gw.client.connections(), 1u);
}

struct CsvRow {
  int64_t t_ns;
  int status;
  kinematics::JointVector qdot;
};

std::vector<CsvRow> read_cycles(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  std::vector<CsvRow> rows;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::vector<double> f;
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(std::stod(cell));
    if (f.size() < 18) continue;
    CsvRow r;
    r.t_ns = static_cast<int64_t>(f[1]);
    r.status = static_cast<int>(f[2]);
    for (int i = 0; i < 6; ++i) r.qdot[i] = f[static_cast<size_t>(11 + i)];
    rows.push_back(r);
  }
  return rows;
}

TEST(GatewayLink, ScrewsMoveTheArmAndTheDeadlineStopsItOnTime) {
  auto p = quiet_parameters();
  p.csv_log = ::testing::TempDir() + "gateway_deadline_" + std::to_string(::getpid()) + ".csv";
  int64_t last_screw_ns = 0;
  {
    SimThread sim(p);
    Gateway gw(sim.port());
    ASSERT_TRUE(wait_until([&] { return gw.core.status().mode == Mode::kDisarmed; }, 2000ms));
    ASSERT_TRUE(wait_until([&] { return gw.core.arm().accepted(); }, 1000ms));
    const auto q0 = sim.server().snapshot().position;
    {
      ScrewStream servo(gw.core, sideways(0.1));
      std::this_thread::sleep_for(800ms);
      EXPECT_EQ(gw.core.status().mode, Mode::kArmed);
      EXPECT_GT((sim.server().snapshot().position - q0).norm(), 0.05);
      servo.stop();  // the servo dies mid-motion
      last_screw_ns = servo.last_sent_ns();
    }
    ASSERT_TRUE(wait_until([&] { return gw.core.status().mode == Mode::kFault; }, 2000ms));
    EXPECT_NE(gw.core.status().stop_reason.find("command deadline"), std::string::npos);
    ASSERT_TRUE(wait_until(
        [&] { return sim.server().snapshot().velocity == kinematics::JointVector::Zero(); },
        1000ms));
    // The gateway stopped the arm; the controller's own watchdog never had to.
    EXPECT_EQ(sim.server().snapshot().status, ControllerStatus::kRunning);
  }
  const auto rows = read_cycles(p.csv_log);
  ASSERT_GT(rows.size(), 100u);
  // Speed at the last screw, then the first cycle clearly slower (the ramp's first step is
  // about 8 % down) and the first cycle at rest, all on robot_sim's cycle timestamps.
  double cruise = 0;
  int64_t onset_ns = 0, rest_ns = 0;
  for (const auto& r : rows) {
    if (r.t_ns <= last_screw_ns) {
      cruise = r.qdot.norm();
    } else if (!onset_ns && r.qdot.norm() < 0.97 * cruise) {
      onset_ns = r.t_ns;
    } else if (onset_ns && !rest_ns && r.qdot.isZero(0)) {
      rest_ns = r.t_ns;
    }
  }
  ASSERT_GT(cruise, 0.0);
  ASSERT_GT(onset_ns, 0);
  ASSERT_GT(rest_ns, 0);
  const double onset_ms = static_cast<double>(onset_ns - last_screw_ns) * 1e-6;
  const double rest_ms = static_cast<double>(rest_ns - onset_ns) * 1e-6;
  // Deadline 100 ms + one cycle to notice + one cycle for the command to take effect, plus
  // 10 ms of slack for a loaded 2-core host.
  EXPECT_GE(onset_ms, 100.0 - 4.0);
  EXPECT_LE(onset_ms, 100.0 + 2 * 4.0 + 10.0);
  // The ramp: the fastest joint's speed / its stop deceleration (>= 6 rad/s^2), plus a cycle.
  EXPECT_LE(rest_ms, cruise / 6.0 * 1e3 + 2 * 4.0 + 10.0);
  std::printf("{\"deadline_onset_ms\": %.2f, \"rest_after_onset_ms\": %.2f}\n", onset_ms, rest_ms);
}

TEST(GatewayLink, RestartedControllerLeavesTheGatewayDisarmed) {
  auto p = quiet_parameters();
  auto sim = std::make_unique<SimThread>(p);
  const uint16_t port = sim->port();
  Gateway gw(port);
  ASSERT_TRUE(wait_until([&] { return gw.core.status().mode == Mode::kDisarmed; }, 2000ms));
  ASSERT_TRUE(gw.core.arm().accepted());
  ScrewStream servo(gw.core, sideways(0.05));
  std::this_thread::sleep_for(300ms);
  sim.reset();  // the controller goes away
  ASSERT_TRUE(wait_until([&] { return gw.core.status().mode == Mode::kDisconnected; }, 1000ms));
  p.port = port;
  sim = std::make_unique<SimThread>(p);  // and comes back
  ASSERT_TRUE(wait_until([&] { return gw.core.status().mode == Mode::kFault; }, 3000ms));
  EXPECT_GE(gw.client.connections(), 2u);
  EXPECT_NE(gw.core.status().stop_reason.find("controller link lost"), std::string::npos);
  // Screws keep coming: nothing moves.
  const auto parked = sim->server().snapshot().position;
  std::this_thread::sleep_for(300ms);
  EXPECT_EQ(sim->server().snapshot().position, parked);
  EXPECT_EQ(gw.core.arm().kind, Outcome::kRefused);
  ASSERT_TRUE(gw.core.clear().accepted());
  EXPECT_EQ(gw.core.status().mode, Mode::kDisarmed);
  ASSERT_TRUE(gw.core.arm().accepted());
  ASSERT_TRUE(wait_until([&] { return (sim->server().snapshot().position - parked).norm() > 0.01; },
                         2000ms));
}

TEST(GatewayLink, SilentLinkCutStopsBothEndsAndNeedsAReArm) {
  SimThread sim(quiet_parameters());
  testing::TcpRelay relay(sim.port());
  Gateway gw(relay.port());
  ASSERT_TRUE(wait_until([&] { return gw.core.status().mode == Mode::kDisarmed; }, 2000ms));
  ASSERT_TRUE(gw.core.arm().accepted());
  ScrewStream servo(gw.core, sideways(0.05));
  std::this_thread::sleep_for(300ms);
  ASSERT_GT(sim.server().snapshot().velocity.norm(), 0.0);

  relay.pause();  // no FIN, no RST: both ends just stop hearing each other
  // The controller stops by itself (watchdog), the gateway notices the silence.
  ASSERT_TRUE(wait_until(
      [&] { return sim.server().snapshot().status == ControllerStatus::kFaulted; }, 1000ms));
  EXPECT_TRUE(sim.server().snapshot().faults & controller_link::fault::kWatchdog);
  EXPECT_TRUE(sim.server().snapshot().client_connected);  // no reset reached it
  ASSERT_TRUE(wait_until([&] { return !gw.core.status().controller_connected; }, 1000ms));
  EXPECT_NE(gw.core.status().stop_reason.find("controller link lost: no State"), std::string::npos)
      << gw.core.status().stop_reason;
  std::this_thread::sleep_for(200ms);

  relay.resume();  // the link returns
  ASSERT_TRUE(wait_until(
      [&] {
        return gw.core.status().mode == Mode::kFault && gw.core.status().controller_connected;
      },
      3000ms));
  const auto parked = sim.server().snapshot().position;
  std::this_thread::sleep_for(300ms);  // screws still streaming
  EXPECT_EQ(sim.server().snapshot().position, parked);
  EXPECT_EQ(sim.server().snapshot().status, ControllerStatus::kFaulted);

  // The operator clears (the gateway re-arms the controller) and arms again.
  ASSERT_TRUE(gw.core.clear().accepted());
  ASSERT_TRUE(wait_until(
      [&] { return sim.server().snapshot().status == ControllerStatus::kRunning; }, 2000ms));
  ASSERT_TRUE(wait_until([&] { return gw.core.arm().accepted(); }, 1000ms));
  ASSERT_TRUE(wait_until([&] { return (sim.server().snapshot().position - parked).norm() > 0.005; },
                         2000ms));
}

TEST(GatewayLink, TurntableRequestsReachTheController) {
  auto p = quiet_parameters();
  p.cell.turntable_present = true;
  SimThread sim(p);
  Gateway gw(sim.port());
  ASSERT_TRUE(wait_until([&] { return gw.core.status().mode == Mode::kDisarmed; }, 2000ms));
  gw.client.request_turntable(0.25);
  ASSERT_TRUE(wait_until([&] { return gw.core.joint_state().turntable_angle == 0.25; }, 1000ms));
}

}  // namespace
}  // namespace vigor::robot_gateway
