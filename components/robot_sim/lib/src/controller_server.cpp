#include "vigor/robot_sim/controller_server.hpp"

#include <spdlog/spdlog.h>
#include <sys/syscall.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>

#include "vigor/kinematics/rx90.hpp"

namespace vigor::robot_sim {

using kinematics::JointVector;
using controller_link::ControllerStatus;
using namespace std::chrono_literals;

namespace {

uint64_t monotonic_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<uint64_t>(ts.tv_sec) * 1'000'000'000ULL + static_cast<uint64_t>(ts.tv_nsec);
}

// The system call itself, not libc's wrapper: robot_sim stands for the robot's own controller,
// a computer of its own, so a clock offset preloaded into the control PC's processes (libfaketime
// in tests/two_host_cell) must not reach its cycle. libfaketime's clock_nanosleep returns at once
// for an absolute monotonic time, which turned the cycle into a busy loop.
void sleep_until_ns(uint64_t t_ns) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t_ns / 1'000'000'000ULL);
  ts.tv_nsec = static_cast<long>(t_ns % 1'000'000'000ULL);
  while (::syscall(SYS_clock_nanosleep, CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0 &&
         errno == EINTR) {
  }
}

controller_link::JointArray to_array(const JointVector& v) {
  controller_link::JointArray a{};
  for (int i = 0; i < kinematics::kJointCount; ++i) a[static_cast<size_t>(i)] = v[i];
  return a;
}

JointVector to_joints(const controller_link::JointArray& a) { return Eigen::Map<const JointVector>(a.data()); }

const SimParameters& validated(const SimParameters& p) {
  p.validate();
  return p;
}

}  // namespace

ControllerServer::ControllerServer(const SimParameters& params)
    : params_(validated(params)),
      arm_(kinematics::rx90_model()),
      sim_(params_.simulator(), params_.initial_q()),
      turntable_(params_.cell.model().turntable),
      listener_(controller_link::listen_tcp(params_.address, static_cast<uint16_t>(params_.port))),
      port_(controller_link::bound_port(listener_)) {
  if (!params_.csv_log.empty()) {
    csv_ = std::make_unique<std::ofstream>(params_.csv_log);
    if (!*csv_) throw std::runtime_error(params_.csv_log + ": cannot open the CSV log for writing");
    *csv_ << "cycle_index,t_ns,status,faults,command_echo";
    for (int i = 1; i <= 6; ++i) *csv_ << ",q" << i;
    for (int i = 1; i <= 6; ++i) *csv_ << ",qdot" << i;
    *csv_ << ",turntable\n";
  }
  spdlog::info("{}: listening on {}:{} (cycle {} ms, watchdog {} cycles, latency {} ms)",
               params_.name, params_.address, port_, params_.cycle_ms,
               params_.watchdog_missed_cycles, params_.command_latency_ms);
}

ControllerServer::~ControllerServer() {
  if (csv_) csv_->flush();
}

void ControllerServer::run(const std::atomic<bool>& stop) {
  const auto period_ns = static_cast<uint64_t>(std::llround(params_.cycle_ms * 1e6));
  uint64_t next_ns = monotonic_ns();
  uint64_t previous_slot = 0;
  uint64_t slot = 0;
  bool first = true;
  while (!stop.load()) {
    sleep_until_ns(next_ns);
    const uint64_t now_ns = monotonic_ns();
    // Woken more than a period late (an overloaded host): skip the lost slots rather than run
    // a burst of cycles, and integrate over the time that really passed.
    if (now_ns > next_ns + period_ns) {
      const uint64_t skipped = (now_ns - next_ns) / period_ns;
      slot += skipped;
      next_ns += skipped * period_ns;
      ++overruns_;
    }
    const double dt = first ? params_.cycle_ms * 1e-3
                            : static_cast<double>(slot - previous_slot) * params_.cycle_ms * 1e-3;
    first = false;
    cycle_index_ = slot;  // the slot number: index and timestamp advance together
    cycle(now_ns, dt);
    previous_slot = slot;
    ++slot;
    next_ns += period_ns;
  }
  if (client_.open()) client_.close("shutting down");
  if (csv_) csv_->flush();
  spdlog::info("{}: stopped after {} cycles ({} overruns, {} late commands, {} missed cycles)",
               params_.name, cycle_index_ + 1, overruns_, late_commands_, missed_cycles_);
}

void ControllerServer::accept_client() {
  std::string peer;
  controller_link::Socket s = controller_link::accept_tcp(listener_, 0ms, &peer);
  if (!s.valid()) return;
  client_ = controller_link::Connection(std::move(s), peer);
  last_state_sequence_ = 0;
  pending_.clear();
  spdlog::info("{}: client {} connected (status {})", params_.name, peer,
               controller_link::to_string(sim_.status()));
  controller_link::Hello hello;
  hello.role = controller_link::Role::kController;
  hello.watchdog_cycles = static_cast<uint16_t>(params_.watchdog_missed_cycles);
  hello.cycle_period_ns = static_cast<uint32_t>(std::llround(params_.cycle_ms * 1e6));
  hello.name = params_.name.substr(0, 32);
  client_.send(hello);
}

CycleInput ControllerServer::read_client(uint64_t now_ns) {
  CycleInput in;
  if (lost_on_send_) {
    in.client_lost = true;
    lost_on_send_ = false;
  }
  if (!client_.open()) return in;
  std::optional<controller_link::Command> on_time;
  for (auto& m : client_.receive(0ms)) {
    if (const auto* c = std::get_if<controller_link::Command>(&m.payload)) {
      if (last_state_sequence_ != 0 && c->state_sequence == last_state_sequence_) {
        on_time = *c;  // a repeated answer to the same State: the last one wins
      } else {
        ++late_commands_;
      }
    } else if (const auto* t = std::get_if<controller_link::TurntableRequest>(&m.payload)) {
      if (params_.cell.turntable_present) {
        spdlog::info("{}: turntable to {:.6f} rad", params_.name, t->angle);
        turntable_.request(t->angle);
      } else {
        spdlog::warn("{}: turntable request ignored: no turntable (cell.turntable.present)",
                     params_.name);
      }
    } else if (const auto* h = std::get_if<controller_link::Hello>(&m.payload)) {
      spdlog::info("{}: client says hello: '{}'", params_.name, h->name);
    } else {
      spdlog::warn("{}: ignoring a {} from the client", params_.name,
                   controller_link::to_string(controller_link::type_of(m.payload)));
    }
  }
  if (!client_.open()) {
    spdlog::warn("{}: client {} lost: {}", params_.name, client_.peer(), client_.error());
    in.client_lost = true;
    in.protocol_error = client_.error().rfind("protocol error", 0) == 0;
  }
  if (on_time) {
    ++on_time_commands_;
    in.command_on_time = true;
    const JointVector v = to_joints(on_time->velocity);
    in.rearm_request = (on_time->flags & controller_link::command_flag::kRearm) && v.isZero(0);
    const auto latency_ns = static_cast<uint64_t>(std::llround(params_.command_latency_ms * 1e6));
    pending_.push_back({now_ns + latency_ns, v, on_time->state_sequence});
  }
  while (!pending_.empty() && pending_.front().due_ns <= now_ns) {
    in.apply_velocity = pending_.front().velocity;
    in.apply_echo = pending_.front().echo;
    pending_.pop_front();
  }
  return in;
}

void ControllerServer::cycle(uint64_t now_ns, double dt) {
  if (!client_.open()) accept_client();
  // Whether the previous State (sent last cycle) was answered in time: what the watchdog counts.
  const bool expecting = client_.open() && last_state_sequence_ != 0;
  const CycleInput in = read_client(now_ns);
  if (expecting && !in.command_on_time) ++missed_cycles_;
  const ControllerStatus before = sim_.status();
  sim_.step(dt, in);
  turntable_.step(dt);
  const ControllerStatus after = sim_.status();
  if (after != before) {
    spdlog::info("{}: cycle {}: {} -> {} (faults 0x{:x})", params_.name, cycle_index_,
                 controller_link::to_string(before), controller_link::to_string(after), sim_.faults());
    if (before == ControllerStatus::kFaulted) pending_.clear();  // nothing queued while faulted
  }
  if (client_.open()) {
    controller_link::State s;
    s.cycle_index = cycle_index_;
    s.cycle_time_ns = now_ns;
    s.status = after;
    s.faults = sim_.faults();
    s.command_echo = sim_.applied_echo();
    s.position = to_array(sim_.measured_position());
    s.velocity = to_array(sim_.velocity());
    s.turntable_angle = turntable_.angle();
    last_state_sequence_ = client_.send(s);
    if (!client_.open()) {
      spdlog::warn("{}: client {} lost: {}", params_.name, client_.peer(), client_.error());
      lost_on_send_ = true;
    }
  }
  log_cycle(now_ns);
}

void ControllerServer::log_cycle(uint64_t now_ns) {
  {
    std::lock_guard lock(snapshot_mutex_);
    snapshot_.cycle_index = cycle_index_;
    snapshot_.cycle_time_ns = now_ns;
    snapshot_.status = sim_.status();
    snapshot_.faults = sim_.faults();
    snapshot_.position = sim_.position();
    snapshot_.velocity = sim_.velocity();
    snapshot_.turntable_angle = turntable_.angle();
    snapshot_.client_connected = client_.open();
    snapshot_.late_commands = late_commands_;
    snapshot_.missed_cycles = missed_cycles_;
    snapshot_.commands_on_time = on_time_commands_;
    snapshot_.cycles_run = ++cycles_run_;
    snapshot_.overruns = overruns_;
  }
  if (!csv_) return;
  auto& out = *csv_;
  out << cycle_index_ << ',' << now_ns << ',' << static_cast<unsigned>(sim_.status()) << ','
      << sim_.faults() << ',' << sim_.applied_echo();
  out.precision(10);
  for (int i = 0; i < 6; ++i) out << ',' << sim_.position()[i];
  for (int i = 0; i < 6; ++i) out << ',' << sim_.velocity()[i];
  out << ',' << turntable_.angle() << '\n';
}

ControllerSnapshot ControllerServer::snapshot() const {
  std::lock_guard lock(snapshot_mutex_);
  return snapshot_;
}

}  // namespace vigor::robot_sim
