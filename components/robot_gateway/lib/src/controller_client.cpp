#include "vigor/robot_gateway/controller_client.hpp"

#include <pthread.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <unistd.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "vigor/controller_link/connection.hpp"

namespace vigor::robot_gateway {

using std::chrono::milliseconds;
using Steady = std::chrono::steady_clock;

namespace {
milliseconds to_ms(double v) { return milliseconds(static_cast<int64_t>(v)); }

// The controller expects an answer every cycle (4 ms) and stops the arm after a few missed ones;
// on a busy PC a normal thread is now and then delayed by tens of milliseconds.
void raise_to_realtime(int priority) {
  if (priority <= 0) return;
  sched_param param{};
  param.sched_priority = priority;
  const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (err != 0) {
    spdlog::warn("robot_gateway: controller link thread stays at normal scheduling: SCHED_FIFO {} "
                 "refused: {}",
                 priority, std::strerror(err));
  } else {
    spdlog::info("robot_gateway: controller link thread runs SCHED_FIFO {}", priority);
  }
}

// A page fault on the real-time thread waits on the kernel (or the disk): the pages the process
// has, and those it maps later, stay in RAM once touched (MCL_ONFAULT: an 8 MiB thread stack that
// is never used is not made resident). Without CAP_IPC_LOCK and under a finite RLIMIT_MEMLOCK,
// MCL_FUTURE would make allocations fail at the limit: then only what is mapped now is locked.
void lock_memory() {
  rlimit limit{};
  const bool may_lock_all = ::geteuid() == 0 || (::getrlimit(RLIMIT_MEMLOCK, &limit) == 0 &&
                                                 limit.rlim_cur == RLIM_INFINITY);
  const int flags = MCL_CURRENT | MCL_ONFAULT | (may_lock_all ? MCL_FUTURE : 0);
  if (::mlockall(flags) != 0) {
    spdlog::warn("robot_gateway: memory not locked (mlockall: {}): the controller link thread may "
                 "wait on page faults",
                 std::strerror(errno));
  }
}

// Touches the stack the thread will use, so that its first deep call does not fault.
void prefault_stack() {
  volatile char stack[256 * 1024];
  for (size_t i = 0; i < sizeof stack; i += 4096) stack[i] = 0;
}
}  // namespace

ControllerClient::ControllerClient(GatewayCore& core, const GatewayParameters& params)
    : core_(core), params_(params) {}

ControllerClient::~ControllerClient() { stop(); }

void ControllerClient::start() {
  if (thread_.joinable()) return;
  stop_ = false;
  thread_ = std::thread([this] { run(); });
}

void ControllerClient::stop() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void ControllerClient::set_cycle_observer(CycleObserver observer) {
  std::lock_guard lock(mutex_);
  observer_ = std::move(observer);
}

void ControllerClient::request_turntable(double angle) {
  std::lock_guard lock(mutex_);
  turntable_ = angle;
}

bool ControllerClient::sleep_unless_stopped(Nanoseconds d) {
  const auto until = Steady::now() + d;
  while (!stop_ && Steady::now() < until) std::this_thread::sleep_for(milliseconds(5));
  return !stop_;
}

void ControllerClient::run() {
  pthread_setname_np(pthread_self(), "controller_link");  // 15 characters at most
  if (params_.realtime_priority > 0) {
    lock_memory();
    prefault_stack();
  }
  raise_to_realtime(params_.realtime_priority);
  milliseconds backoff = to_ms(params_.backoff_initial_ms);
  const std::string where = params_.controller_host + ":" + std::to_string(params_.controller_port);
  while (!stop_) {
    controller_link::Connection connection;
    try {
      connection = controller_link::Connection(
          controller_link::connect_tcp(params_.controller_host, static_cast<uint16_t>(params_.controller_port),
                            to_ms(params_.connect_timeout_ms)),
          where);
    } catch (const std::exception& e) {
      spdlog::warn("robot_gateway: {} (retrying in {} ms)", e.what(), backoff.count());
      if (!sleep_unless_stopped(backoff)) break;
      backoff = std::min(backoff * 2, to_ms(params_.backoff_max_ms));
      continue;
    }
    backoff = to_ms(params_.backoff_initial_ms);
    ++connections_;
    session(connection);
  }
}

void ControllerClient::session(controller_link::Connection& connection) {
  controller_link::Hello hello;
  hello.role = controller_link::Role::kGateway;
  hello.name = "robot_gateway";
  connection.send(hello);
  bool announced = false;
  auto last_state = Steady::now();
  const auto timeout = to_ms(params_.state_timeout_ms);
  auto last_wake = Steady::now();
  while (!stop_ && connection.open()) {
    const auto& messages = connection.receive(milliseconds(2));
    // How long since the loop last came round (poll waits 2 ms at most): a long gap means this
    // thread did not run, as opposed to States that did not arrive.
    const auto woke = Steady::now();
    const int64_t gap_ns =
        std::chrono::duration_cast<std::chrono::nanoseconds>(woke - last_wake).count();
    last_wake = woke;
    int64_t seen = loop_gap_max_ns_.load(std::memory_order_relaxed);
    while (gap_ns > seen && !loop_gap_max_ns_.compare_exchange_weak(seen, gap_ns)) {
    }
    std::optional<controller_link::Message> newest;
    uint64_t oldest_cycle_ns = 0;
    int states = 0;
    for (const auto& m : messages) {
      if (const auto* h = std::get_if<controller_link::Hello>(&m.payload)) {
        spdlog::info("robot_gateway: controller '{}' (cycle {} ns, watchdog {} cycles)", h->name,
                     h->cycle_period_ns, h->watchdog_cycles);
        core_.on_connected(h->cycle_period_ns);
        announced = true;
      } else if (const auto* st = std::get_if<controller_link::State>(&m.payload)) {
        if (states++ == 0) oldest_cycle_ns = st->cycle_time_ns;
        newest = m;
      }
    }
    if (newest) {
      if (!announced) {  // a controller that skipped its Hello: assume its cycle from States
        core_.on_connected(0);
        announced = true;
      }
      last_state = Steady::now();
      const controller_link::Command command =
          core_.on_state(newest->sequence, std::get<controller_link::State>(newest->payload));
      connection.send(command);
      ++answered_;
      // From the oldest State of the burst: the ones before the newest are never answered, and
      // the controller's watchdog counts them.
      answer_latency_.record(
          std::chrono::duration_cast<std::chrono::nanoseconds>(Steady::now().time_since_epoch())
              .count() -
          static_cast<int64_t>(oldest_cycle_ns));
      if (states > 1) states_skipped_.fetch_add(static_cast<uint64_t>(states - 1));
      std::optional<double> turntable;
      CycleObserver observer;
      {
        std::lock_guard lock(mutex_);
        turntable.swap(turntable_);
        observer = observer_;
      }
      if (turntable) connection.send(controller_link::TurntableRequest{*turntable});
      if (observer) observer(core_.joint_state(), core_.status());
    }
    if (connection.open() && Steady::now() - last_state > timeout) {
      connection.close("no State for " + std::to_string(timeout.count()) + " ms");
    }
  }
  const std::string why = connection.open() ? "gateway shutting down" : connection.error();
  if (announced) {
    core_.on_disconnected(why);
  } else {
    spdlog::warn("robot_gateway: connection to {} closed before the controller spoke: {}",
                 connection.peer(), why);
  }
}

}  // namespace vigor::robot_gateway
