// The gateway's real-time thread (named "controller_link") must not allocate while it answers
// the controller's cycles (docs/architecture.md, "What the real-time thread may touch"): a
// malloc can wait on a lock of glibc's shared arena, held by a thread of lower priority. This
// binary counts every operator new made on that thread while the gateway core and its client
// answer a robot_sim controller (in a thread of the test, over loopback TCP), disarmed and then
// armed with a screw stream moving the arm, after a warm-up that lets buffers reach their size.
#include <gtest/gtest.h>
#include <sys/prctl.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <new>

#include "gateway_fixture.hpp"
#include "sim_fixture.hpp"
#include "vigor/test/test_env.hpp"
#include "vigor/robot_gateway/controller_client.hpp"
#include "vigor/runtime/latest_value.hpp"

namespace {

std::atomic<bool> g_counting{false};
std::atomic<uint64_t> g_link_allocations{0};

bool on_link_thread() {
  char name[16] = {};
  prctl(PR_GET_NAME, name);  // no allocation, unlike pthread_getname_np for another thread
  return std::strcmp(name, "controller_link") == 0;
}

void* counted_allocation(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed) && on_link_thread()) ++g_link_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

}  // namespace

void* operator new(std::size_t size) { return counted_allocation(size); }
void* operator new[](std::size_t size) { return counted_allocation(size); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace vigor::robot_gateway {
namespace {

using namespace std::chrono_literals;

uint64_t allocations_over(std::chrono::milliseconds window) {
  g_link_allocations = 0;
  g_counting = true;
  std::this_thread::sleep_for(window);
  g_counting = false;
  return g_link_allocations.load();
}

TEST(RealtimeThread, AnswersCyclesWithoutAllocatingDisarmedAndArmed) {
  robot_sim::testing::SimThread sim(robot_sim::testing::quiet_parameters());
  SteadyClock clock;
  const std::string port = "controller.port=" + std::to_string(sim.port());
  GatewayCore core(testing::parameters_with({port.c_str()}), clock);
  ControllerClient client(core, core.parameters());
  // As components/robot_gateway/main.cpp: the thread posts each cycle, another one takes.
  runtime::LatestValue<std::pair<GatewayJointState, GatewayStatus>> cycles;
  client.set_cycle_observer([&cycles](const GatewayJointState& j, const GatewayStatus& s) {
    cycles.post({j, s});
  });
  std::atomic<bool> stop{false};
  std::thread consumer([&] {
    while (!stop) cycles.take(50ms);
  });
  client.start();
  ASSERT_TRUE(test::eventually([&] { return core.status().mode == Mode::kDisarmed; }, 3000ms));
  std::this_thread::sleep_for(500ms);  // warm-up: buffers grow to their working size
  const uint64_t answered_before = client.states_answered();
  const uint64_t disarmed = allocations_over(1000ms);
  EXPECT_GT(client.states_answered() - answered_before, 100u) << "the thread did not run";
  EXPECT_EQ(disarmed, 0u) << "allocations on the real-time thread in 1 s, disarmed";

  ASSERT_TRUE(core.arm().accepted());
  std::thread screws([&] {
    while (!stop) {
      ScrewInput s;
      s.frame_id = "camera";
      s.twist = Twist::Zero();
      s.twist[1] = 0.01;
      core.submit_screw(s);
      std::this_thread::sleep_for(40ms);
    }
  });
  std::this_thread::sleep_for(500ms);
  const uint64_t armed = allocations_over(1000ms);
  EXPECT_EQ(core.status().mode, Mode::kArmed) << core.status().stop_reason;
  EXPECT_EQ(armed, 0u) << "allocations on the real-time thread in 1 s, armed and moving";
  std::printf("{\"disarmed_allocations\": %lu, \"armed_allocations\": %lu}\n",
              static_cast<unsigned long>(disarmed), static_cast<unsigned long>(armed));
  stop = true;
  screws.join();
  consumer.join();
  client.stop();
}

}  // namespace
}  // namespace vigor::robot_gateway
