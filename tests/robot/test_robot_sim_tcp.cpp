// robot_sim over real TCP on loopback: it streams States at its cycle, commands move the arm,
// and it stops by itself when the commands stop, when the client stalls silently, or when the
// client goes away. Judged on the controller's own cycle timestamps and indices.
#include <gtest/gtest.h>

#include <algorithm>

#include "sim_fixture.hpp"

namespace vigor::robot_sim {
namespace {

using namespace std::chrono_literals;
using controller_link::ControllerStatus;
using testing::joint1;
using testing::quiet_parameters;
using testing::SimThread;
using testing::TestClient;

TEST(RobotSimTcp, SendsHelloThenStatesAtItsCycle) {
  SimThread sim(quiet_parameters());
  TestClient client(sim.port());
  std::vector<controller_link::Message> first;
  for (int i = 0; i < 50 && first.empty(); ++i) first = client.connection().receive(20ms);
  ASSERT_FALSE(first.empty());
  const auto* hello = std::get_if<controller_link::Hello>(&first[0].payload);
  ASSERT_NE(hello, nullptr);
  EXPECT_EQ(hello->role, controller_link::Role::kController);
  EXPECT_EQ(hello->cycle_period_ns, 4'000'000u);
  EXPECT_EQ(hello->watchdog_cycles, 5);

  std::vector<uint64_t> times, indices, sequences;
  while (times.size() < 200) {
    auto s = client.next_state();
    ASSERT_TRUE(s.has_value());
    times.push_back(s->second.cycle_time_ns);
    indices.push_back(s->second.cycle_index);
    sequences.push_back(s->first);
    EXPECT_EQ(s->second.status, ControllerStatus::kWaiting);  // nobody commanded anything
  }
  std::vector<double> periods;
  for (size_t i = 1; i < times.size(); ++i) {
    EXPECT_EQ(sequences[i], sequences[i - 1] + 1);  // no State lost
    EXPECT_GT(indices[i], indices[i - 1]);
    // Cycle index and timestamp agree: each index step is one 4 ms slot.
    periods.push_back(static_cast<double>(times[i] - times[i - 1]) * 1e-6 /
                      static_cast<double>(indices[i] - indices[i - 1]));
  }
  std::nth_element(periods.begin(), periods.begin() + periods.size() / 2, periods.end());
  EXPECT_NEAR(periods[periods.size() / 2], 4.0, 0.5);
}

TEST(RobotSimTcp, CommandsMoveTheArm) {
  SimThread sim(quiet_parameters());
  TestClient client(sim.port());
  auto s = client.next_state();
  ASSERT_TRUE(s);
  const double q0 = s->second.position[0];
  const uint64_t t0 = s->second.cycle_time_ns;
  uint64_t echoed = 0;
  for (int i = 0; i < 150; ++i) {
    client.answer(s->first, joint1(0.2));
    s = client.latest_state();
    ASSERT_TRUE(s);
    if (s->second.command_echo != 0) ++echoed;
    EXPECT_NE(s->second.status, ControllerStatus::kStopping);
  }
  EXPECT_EQ(s->second.status, ControllerStatus::kRunning);
  EXPECT_GT(echoed, 120u);  // nearly every cycle applied a fresh, echoed command (loaded host)
  EXPECT_NEAR(s->second.velocity[0], 0.2, 1e-9);
  // Position follows the integral of the velocity over the controller's own time (the 20 ms
  // acceleration ramp at 15 rad/s^2 costs under 2 mrad).
  const double elapsed = static_cast<double>(s->second.cycle_time_ns - t0) * 1e-9;
  EXPECT_NEAR(s->second.position[0] - q0, 0.2 * elapsed, 0.2 * 0.012 + 2e-3);
  EXPECT_GT(s->second.position[0] - q0, 0.05);
}

TEST(RobotSimTcp, StopsWithinNCyclesWhenCommandsStopAndDecelerates) {
  SimThread sim(quiet_parameters());
  TestClient client(sim.port());
  auto s = client.next_state();
  ASSERT_TRUE(s);
  uint64_t last_answered_index = 0;
  for (int i = 0; i < 100; ++i) {
    client.answer(s->first, joint1(0.5));
    last_answered_index = s->second.cycle_index;
    s = client.latest_state();
    ASSERT_TRUE(s);
  }
  ASSERT_EQ(s->second.status, ControllerStatus::kRunning);
  // Keep reading, answer nothing.
  std::optional<controller_link::State> first_stopping;
  std::vector<controller_link::State> after;
  while (after.size() < 400) {
    s = client.next_state();
    ASSERT_TRUE(s);
    after.push_back(s->second);
    if (!first_stopping && s->second.status == ControllerStatus::kStopping) {
      first_stopping = s->second;
    }
    if (s->second.status == ControllerStatus::kFaulted) break;
  }
  ASSERT_TRUE(first_stopping.has_value());
  EXPECT_TRUE(first_stopping->faults & controller_link::fault::kWatchdog);
  // The answer to State k is due before cycle k+1; cycles k+1 .. k+5 each miss one: the stop is
  // decided in cycle k+5 at the latest (plus one for the State already in flight).
  EXPECT_LE(first_stopping->cycle_index, last_answered_index + 1 + 5 + 1);
  EXPECT_LT(first_stopping->velocity[0], 0.5);
  // Monotone deceleration at <= 10 rad/s^2 (the default stop deceleration) to rest.
  for (size_t i = 1; i < after.size(); ++i) {
    EXPECT_LE(after[i].velocity[0], after[i - 1].velocity[0] + 1e-12);
    const double dt = static_cast<double>(after[i].cycle_index - after[i - 1].cycle_index) * 4e-3;
    EXPECT_LE(after[i - 1].velocity[0] - after[i].velocity[0], 10.0 * dt + 1e-9);
  }
  EXPECT_EQ(after.back().status, ControllerStatus::kFaulted);
  EXPECT_EQ(after.back().velocity[0], 0.0);
  // 0.5 rad/s at 10 rad/s^2 needs 50 ms = 12.5 cycles.
  EXPECT_LE(after.back().cycle_index - first_stopping->cycle_index, 13u);
}

TEST(RobotSimTcp, SilentlyStalledClientStopsTheArm) {
  SimThread sim(quiet_parameters());
  TestClient client(sim.port());
  auto s = client.next_state();
  ASSERT_TRUE(s);
  for (int i = 0; i < 100; ++i) {
    client.answer(s->first, joint1(0.3));
    s = client.latest_state();
    ASSERT_TRUE(s);
  }
  // The client neither sends nor reads from now on; the connection stays open.
  std::this_thread::sleep_for(300ms);
  const auto snap = sim.server().snapshot();
  EXPECT_TRUE(snap.client_connected);
  EXPECT_EQ(snap.status, ControllerStatus::kFaulted);
  EXPECT_TRUE(snap.faults & controller_link::fault::kWatchdog);
  EXPECT_EQ(snap.velocity, kinematics::JointVector::Zero());
}

TEST(RobotSimTcp, LateCommandsCountAsMissed) {
  SimThread sim(quiet_parameters());
  TestClient client(sim.port());
  auto s = client.next_state();
  ASSERT_TRUE(s);
  for (int i = 0; i < 50; ++i) {
    client.answer(s->first, joint1(0.2));
    s = client.latest_state();
    ASSERT_TRUE(s);
  }
  // Answer every State, but always echoing a sequence 3 behind: every command is late.
  bool stopped = false;
  for (int i = 0; i < 100 && !stopped; ++i) {
    client.answer(s->first - 3, joint1(0.2));
    s = client.latest_state();
    ASSERT_TRUE(s);
    stopped = s->second.status == ControllerStatus::kStopping ||
              s->second.status == ControllerStatus::kFaulted;
  }
  EXPECT_TRUE(stopped);
  EXPECT_GT(sim.server().snapshot().late_commands, 0u);
}

TEST(RobotSimTcp, DisconnectStopsAtOnceAndReconnectStaysFaultedUntilRearmed) {
  SimThread sim(quiet_parameters());
  {
    TestClient client(sim.port());
    auto s = client.next_state();
    ASSERT_TRUE(s);
    for (int i = 0; i < 80; ++i) {
      client.answer(s->first, joint1(0.3));
      s = client.latest_state();
      ASSERT_TRUE(s);
    }
  }  // closes the connection
  TestClient again(sim.port());
  auto s = again.next_state();
  ASSERT_TRUE(s);
  while (s->second.status == ControllerStatus::kStopping) {
    s = again.next_state();
    ASSERT_TRUE(s);
  }
  EXPECT_EQ(s->second.status, ControllerStatus::kFaulted);
  EXPECT_TRUE(s->second.faults & controller_link::fault::kClientLost);
  // A fresh stream of moving commands does not move a faulted arm.
  const double parked = s->second.position[0];
  for (int i = 0; i < 30; ++i) {
    again.answer(s->first, joint1(0.3));
    s = again.latest_state();
    ASSERT_TRUE(s);
  }
  EXPECT_EQ(s->second.status, ControllerStatus::kFaulted);
  EXPECT_EQ(s->second.position[0], parked);
  // A re-arm with non-zero velocities is refused; with zeros, after a fresh stream, honoured.
  for (int i = 0; i < 10; ++i) {
    again.answer(s->first, joint1(0.3), controller_link::command_flag::kRearm);
    s = again.latest_state();
    ASSERT_TRUE(s);
  }
  EXPECT_EQ(s->second.status, ControllerStatus::kFaulted);
  for (int i = 0; i < 10 && s->second.status != ControllerStatus::kRunning; ++i) {
    again.answer(s->first, joint1(0.0), controller_link::command_flag::kRearm);
    s = again.latest_state();
    ASSERT_TRUE(s);
  }
  EXPECT_EQ(s->second.status, ControllerStatus::kRunning);
  EXPECT_EQ(s->second.faults & (controller_link::fault::kClientLost | controller_link::fault::kWatchdog), 0u);
  for (int i = 0; i < 50; ++i) {
    again.answer(s->first, joint1(0.3));
    s = again.latest_state();
    ASSERT_TRUE(s);
  }
  EXPECT_GT(s->second.position[0], parked + 0.01);
}

TEST(RobotSimTcp, CommandLatencyDelaysTheMotion) {
  auto p = quiet_parameters();
  p.command_latency_ms = 40;
  SimThread sim(p);
  TestClient client(sim.port());
  auto s = client.next_state();
  ASSERT_TRUE(s);
  uint64_t first_command_time = 0, first_motion_time = 0;
  for (int i = 0; i < 60; ++i) {
    client.answer(s->first, joint1(0.2));
    if (!first_command_time) first_command_time = s->second.cycle_time_ns;
    s = client.latest_state();
    ASSERT_TRUE(s);
    if (!first_motion_time && s->second.velocity[0] > 0)
      first_motion_time = s->second.cycle_time_ns;
  }
  ASSERT_GT(first_motion_time, 0u);
  const double delay_ms = static_cast<double>(first_motion_time - first_command_time) * 1e-6;
  EXPECT_GE(delay_ms, 40.0);
  EXPECT_LE(delay_ms, 40.0 + 3 * 4.0 + 20.0);  // a few cycles of slack for a loaded host
}

TEST(RobotSimTcp, TurntableStepsOnRequest) {
  auto p = quiet_parameters();
  p.cell.turntable_present = true;
  SimThread sim(p);
  TestClient client(sim.port());
  ASSERT_TRUE(client.next_state());
  client.connection().send(controller_link::TurntableRequest{0.0174533});
  bool turned = false;
  for (int i = 0; i < 100 && !turned; ++i) {
    auto s = client.next_state();
    ASSERT_TRUE(s);
    turned = std::abs(s->second.turntable_angle - 0.0174533) < 1e-12;
  }
  EXPECT_TRUE(turned);
}

}  // namespace
}  // namespace vigor::robot_sim
