#include "sender.hpp"

#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <functional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "frame_sources.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/test/pacer.hpp"

namespace vigor::bench {

using namespace vigor::runtime;
using Clock = std::chrono::steady_clock;

namespace {

// Arrival time of the ack of every seq, written by the ack reader's thread.
class AckLog {
 public:
  explicit AckLog(size_t capacity)
      : received_ns_(capacity), peer_received_ns_(capacity), pixels_bad_(capacity) {}

  void on_ack(const vigor::msg::VelocityScrew& ack) {
    const int64_t now = monotonic_ns();
    const uint64_t seq = ack.header().seq();
    if (seq >= received_ns_.size()) return;
    // One listener thread writes; the arrival time goes last, so a reader that sees it sees
    // the rest. A duplicate ack keeps the first arrival.
    if (received_ns_[seq].load() != 0) return;
    pixels_bad_[seq] = ack.linear()[0] != 1.0;
    peer_received_ns_[seq] = ack.source_image_stamp_ns();
    received_ns_[seq] = now;
    ++acked_;
  }
  uint64_t acked() const { return acked_.load(); }  // any seq, warm-up included
  int64_t received_ns(uint64_t seq) const { return received_ns_[seq].load(); }
  int64_t peer_received_ns(uint64_t seq) const { return peer_received_ns_[seq].load(); }
  bool pixels_bad(uint64_t seq) const { return pixels_bad_[seq].load(); }

 private:
  std::vector<std::atomic<int64_t>> received_ns_;  // 0: no ack (yet)
  std::vector<std::atomic<int64_t>> peer_received_ns_;
  std::vector<std::atomic<bool>> pixels_bad_;
  std::atomic<uint64_t> acked_{0};
};

using test::Pacer;

bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto until = Clock::now() + timeout;
  while (!condition()) {
    if (Clock::now() >= until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

std::vector<std::string> peer_command(const CaseSpec& spec, const SenderOptions& options) {
  std::vector<std::string> argv{options.self_exe, "--peer", spec.name, "--domain",
                                std::to_string(resolve_domain_id(options.domain_id))};
  if (!options.profiles_file.empty()) {
    argv.push_back("--dds-profiles");
    argv.push_back(options.profiles_file);
  }
  return argv;
}

}  // namespace

CaseResult run_case(const CaseSpec& spec, const SenderOptions& options) {
  ChildProcess peer(ProcessSpec{
      peer_command(spec, options),
      {},
      [name = spec.name](const std::string& line) {
        std::fprintf(stderr, "[peer %s] %s\n", name.c_str(), line.c_str());
      },
      {}});
  CaseResult result;
  {
    Participant participant(ParticipantOptions{"bench_sender", options.domain_id,
                                               options.profiles_file, "vigor_participant"});
    // Warm-up is at most 15 s plus 1 s, then the measured window; one slot per seq.
    const auto capacity = static_cast<size_t>((options.seconds + 20.0) * spec.rate_hz) + 100;
    AckLog acks(capacity);
    Subscriber<vigor::msg::VelocityScrew> ack_reader(
        participant, spec.ack_topic(), QosKind::kEvent,
        [&acks](const vigor::msg::VelocityScrew& ack, const SampleMeta&) { acks.on_ack(ack); });
    auto source = make_frame_source(spec, participant);
    if (!wait_until([&] { return source->matched() > 0 && ack_reader.matched() > 0; },
                    std::chrono::seconds(15))) {
      throw std::runtime_error(spec.name + ": the echo peer did not match within 15 s");
    }
    result.bytes = source->payload_bytes();
    result.sample_bytes = source->sample_bytes();

    std::vector<SendTiming> sends(capacity);
    uint64_t seq = 0;
    Pacer pacer(spec.rate_hz);
    const auto send_next = [&] {
      sends[seq] = source->send(seq);
      ++seq;
      pacer.wait();
    };
    // Warm-up: until the peer's reader answers (it may match a little after ours), then 1 s
    // more so that pools, caches and the peer's threads are in their steady state.
    const auto warm_limit = Clock::now() + std::chrono::seconds(15);
    while (acks.acked() == 0) {
      if (Clock::now() > warm_limit) {
        throw std::runtime_error(spec.name + ": no ack from the echo peer within 15 s");
      }
      send_next();
    }
    const auto warm_end = Clock::now() + std::chrono::seconds(1);
    while (Clock::now() < warm_end) send_next();

    const uint64_t first = seq;
    const auto measure_end =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(options.seconds));
    while (Clock::now() < measure_end && seq < capacity) send_next();
    const uint64_t end = seq;
    // Drain: a frame still in flight after 1 s is lost.
    wait_until(
        [&] {
          for (uint64_t s = first; s < end; ++s) {
            if (sends[s].ok && acks.received_ns(s) == 0) return false;
          }
          return true;
        },
        std::chrono::seconds(1));

    std::vector<int64_t> round_trips, deliveries, write_calls, loan_calls;
    for (uint64_t s = first; s < end; ++s) {
      const SendTiming& t = sends[s];
      ++result.sent;
      if (spec.payload == Payload::kImageFrame) loan_calls.push_back(t.loan_ns);
      if (!t.ok) {
        ++result.send_failed;
        continue;
      }
      write_calls.push_back(t.write_end_ns - t.write_start_ns);
      const int64_t received = acks.received_ns(s);
      if (received == 0) continue;
      ++result.acked;
      if (acks.pixels_bad(s)) ++result.bad_pixels;
      round_trips.push_back(received - t.write_start_ns);
      deliveries.push_back(acks.peer_received_ns(s) - t.write_start_ns);
    }
    result.lost = result.sent - result.acked;
    result.round_trip = latency_stats(std::move(round_trips));
    result.delivery = latency_stats(std::move(deliveries));
    result.write_call = latency_stats(std::move(write_calls));
    result.loan_call = latency_stats(std::move(loan_calls));
    if (end > first + 1) {
      const double window_s =
          static_cast<double>(sends[end - 1].write_start_ns - sends[first].write_start_ns) / 1e9 +
          1.0 / spec.rate_hz;
      result.rate_hz = static_cast<double>(result.acked) / window_s;
    }
  }
  const ExitStatus status = peer.stop(std::chrono::seconds(5));
  if (!status.success()) {
    spdlog::warn("echo peer of {} ended with {}", spec.name, status.describe());
  }
  return result;
}

}  // namespace vigor::bench
