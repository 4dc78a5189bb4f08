#include "endpoints.hpp"

#include <signal.h>
#include <spdlog/spdlog.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <functional>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <thread>
#include <type_traits>
#include <unordered_set>
#include <vector>

#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/stop_signal.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/test/pacer.hpp"

namespace vigor::bench::two_host {

using namespace vigor::runtime;
using nlohmann::ordered_json;
using Clock = std::chrono::steady_clock;

namespace {

// The one-way latency needs no clock synchronisation: the sender puts its CLOCK_MONOTONIC time
// of the write call into header.stamp_ns (for both types; this benchmark's own topics, so the
// Header's wall-clock meaning is set aside) and the receiver subtracts it from its own at
// arrival. Network namespaces share the kernel's monotonic clock (nsenter enters no time
// namespace), so the two readings are of one clock.
constexpr const char* kWarmup = "warmup";
constexpr const char* kMeasured = "measured";
// Both ends of the command topic: the writer must offer a deadline no longer than the reader
// asks for, or they do not match (docs/topics.md). 100 ms, as pose_servo's default.
constexpr std::chrono::milliseconds kScrewDeadline{100};
// CDR encapsulation header ahead of every serialized sample.
constexpr size_t kEncapsulation = 4;

void emit(const ordered_json& line) { std::cout << line.dump() << std::endl; }

double us(double ns) { return std::round(ns / 100.0) / 10.0; }  // one decimal

// Nearest-rank percentile of sorted values; null when there are none.
ordered_json percentile_us(const std::vector<int64_t>& sorted, double p) {
  if (sorted.empty()) return nullptr;
  const auto rank = static_cast<size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return us(static_cast<double>(sorted[std::clamp<size_t>(rank, 1, sorted.size()) - 1]));
}

using test::Pacer;

// Polls until `condition` or a stop request; throws after `timeout`.
void wait_for(const std::function<bool()>& condition, std::chrono::seconds timeout,
              const std::string& what) {
  const auto until = Clock::now() + timeout;
  while (!condition()) {
    if (StopSignal::requested()) throw std::runtime_error("stopped while waiting for " + what);
    if (Clock::now() > until) {
      throw std::runtime_error("no " + what + " within " + std::to_string(timeout.count()) + " s");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
}

// The orchestrator's go. SIGUSR1 is blocked in every thread, so it waits here, handler-free.
void wait_for_go(std::chrono::seconds timeout) {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGUSR1);
  const timespec tick{0, 100'000'000};
  const auto until = Clock::now() + timeout;
  while (sigtimedwait(&set, nullptr, &tick) != SIGUSR1) {
    if (StopSignal::requested()) throw std::runtime_error("stopped while waiting for the go");
    if (Clock::now() > until) throw std::runtime_error("no go (SIGUSR1) from the orchestrator");
  }
}

void wait_for_stop() {
  // The orchestrator stops us; the limit only keeps an orphan from living forever.
  const auto until = Clock::now() + std::chrono::minutes(10);
  while (!StopSignal::wait_for(std::chrono::milliseconds(100))) {
    if (Clock::now() > until) {
      spdlog::warn("not stopped within 10 minutes, ending");
      return;
    }
  }
}

template <class Msg>
struct Writer {
  Writer(Participant& participant, const CaseSpec& spec)
      : pub(participant, spec.topic(),
            spec.payload == Payload::kImage ? QosKind::kImage : QosKind::kCommand,
            spec.payload == Payload::kImage ? std::chrono::milliseconds{} : kScrewDeadline) {}
  Publisher<Msg> pub;
  Msg msg;
};

template <class Msg>
int send(const CaseSpec& spec, const EndpointOptions& options, Writer<Msg>& w,
         size_t payload_bytes) {
  wait_for([&] { return w.pub.matched() > 0; }, std::chrono::seconds(60), "matching reader");
  emit({{"event", "matched"}});
  wait_for_go(std::chrono::seconds(120));

  uint64_t seq = 0, measured = 0, failed = 0;
  Pacer pacer(spec.rate_hz);
  int64_t first_ns = 0, last_ns = 0;
  const auto send_for = [&](double seconds, bool measuring) {
    w.msg.header().frame_id(measuring ? kMeasured : kWarmup);
    const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(seconds));
    while (Clock::now() < end && !StopSignal::requested()) {
      w.msg.header().seq(seq);
      if constexpr (std::is_same_v<Msg, vigor::msg::Image>) {
        std::memcpy(w.msg.data().data(), &seq, sizeof seq);  // the receiver checks it
      }
      const int64_t stamp = monotonic_ns();
      w.msg.header().stamp_ns(stamp);
      if (!w.pub.publish(w.msg)) ++failed;
      if (measuring) {
        if (measured == 0) first_ns = stamp;
        last_ns = stamp;
        ++measured;
      }
      ++seq;
      pacer.wait();
    }
  };
  send_for(options.warmup_seconds, false);
  const uint64_t overruns_in_warmup = pacer.overruns();
  send_for(options.seconds, true);
  if (spec.payload == Payload::kVelocityScrew &&
      !w.pub.wait_for_acknowledgments(std::chrono::seconds(2))) {
    spdlog::warn("{}: not every screw acknowledged 2 s after the last", spec.name);
  }
  const double window_s =
      measured > 0 ? static_cast<double>(last_ns - first_ns) / 1e9 + 1.0 / spec.rate_hz : 0.0;
  emit({{"event", "sent"},
        {"sent", measured},
        {"written", seq},
        {"write_failed", failed},
        {"overruns", pacer.overruns() - overruns_in_warmup},
        {"window_s", window_s},
        {"payload_bytes", payload_bytes},
        {"sample_bytes", Msg::getCdrSerializedSize(w.msg) + kEncapsulation}});
  wait_for_stop();
  return 0;
}

// What the receiver's handler saw of each sample, for the report at the end.
class Arrivals {
 public:
  void add(uint64_t seq, bool measured, int64_t latency_ns, bool payload_ok) {
    std::lock_guard lock(mutex_);
    if (!measured) {
      ++warmup_;
      return;
    }
    if (!seen_.insert(seq).second) {
      ++duplicates_;
      return;
    }
    latencies_ns_.push_back(latency_ns);
    if (!payload_ok) ++bad_payload_;
  }
  ordered_json report() {
    std::lock_guard lock(mutex_);
    std::vector<int64_t> sorted = latencies_ns_;
    std::sort(sorted.begin(), sorted.end());
    return {{"event", "result"},
            {"received", sorted.size()},
            {"duplicates", duplicates_},
            {"bad_payload", bad_payload_},
            {"warmup_received", warmup_},
            {"min_us", percentile_us(sorted, 0.0)},
            {"p50_us", percentile_us(sorted, 0.5)},
            {"p99_us", percentile_us(sorted, 0.99)},
            {"max_us", percentile_us(sorted, 1.0)}};
  }

 private:
  std::mutex mutex_;
  std::unordered_set<uint64_t> seen_;
  std::vector<int64_t> latencies_ns_;
  uint64_t duplicates_ = 0, bad_payload_ = 0, warmup_ = 0;
};

template <class Msg>
int receive(const CaseSpec& spec, Participant& participant) {
  Arrivals arrivals;
  const auto kind = spec.payload == Payload::kImage ? QosKind::kImage : QosKind::kCommand;
  const auto deadline =
      spec.payload == Payload::kImage ? std::chrono::milliseconds{} : kScrewDeadline;
  Subscriber<Msg> sub(
      participant, spec.topic(), kind,
      [&arrivals, &spec](const Msg& m, const SampleMeta&) {
        const int64_t now = monotonic_ns();
        bool ok = true;
        if constexpr (std::is_same_v<Msg, vigor::msg::Image>) {
          uint64_t seq = 0;
          ok = m.width() == spec.width && m.height() == spec.height &&
               m.data().size() == spec.image_bytes();
          if (ok) std::memcpy(&seq, m.data().data(), sizeof seq);
          ok = ok && seq == m.header().seq();
        }
        arrivals.add(m.header().seq(), m.header().frame_id() == kMeasured,
                     now - m.header().stamp_ns(), ok);
      },
      deadline);
  wait_for([&] { return sub.matched() > 0; }, std::chrono::seconds(60), "matching writer");
  emit({{"event", "matched"}});
  wait_for_stop();
  auto report = arrivals.report();
  report["torn"] = sub.torn();
  emit(report);
  return 0;
}

}  // namespace

int run_sender(const CaseSpec& spec, const EndpointOptions& options) {
  Participant participant(ParticipantOptions{"bench_two_host_sender", options.domain_id,
                                             options.profiles_file, "vigor_participant"});
  if (spec.payload == Payload::kImage) {
    Writer<vigor::msg::Image> w(participant, spec);
    w.msg.width(spec.width);
    w.msg.height(spec.height);
    w.msg.encoding("mono8");
    w.msg.step(spec.width);
    w.msg.data().resize(spec.image_bytes());
    // Not all zeros, in case anything on the path ever compressed runs.
    for (size_t i = 0; i < w.msg.data().size(); ++i) {
      w.msg.data()[i] = static_cast<uint8_t>((i * 131u) >> 3);
    }
    return send(spec, options, w, spec.image_bytes());
  }
  Writer<vigor::msg::VelocityScrew> w(participant, spec);
  w.msg.linear({0.01, -0.02, 0.03});
  w.msg.angular({0.001, 0.002, -0.003});
  const size_t bytes = vigor::msg::VelocityScrew::getCdrSerializedSize(w.msg) + kEncapsulation;
  return send(spec, options, w, bytes);
}

int run_receiver(const CaseSpec& spec, const EndpointOptions& options) {
  Participant participant(ParticipantOptions{"bench_two_host_receiver", options.domain_id,
                                             options.profiles_file, "vigor_participant"});
  if (spec.payload == Payload::kImage) return receive<vigor::msg::Image>(spec, participant);
  return receive<vigor::msg::VelocityScrew>(spec, participant);
}

}  // namespace vigor::bench::two_host
