#include "peer.hpp"

#include <memory>

#include "pattern.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/stop_signal.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"

namespace vigor::bench {

using namespace vigor::runtime;
using vigor::msg::VelocityScrew;

namespace {

// `received_ns`: our monotonic clock when the handler got the sample. CLOCK_MONOTONIC is one
// clock for every process of a host, so the sender can subtract its write time from it.
void send_ack(Publisher<VelocityScrew>& acks, uint64_t seq, bool pixels_ok, int64_t received_ns) {
  VelocityScrew ack;
  ack.header().seq(seq);
  ack.source_image_stamp_ns(received_ns);
  ack.linear()[0] = pixels_ok ? 1.0 : 0.0;
  acks.publish(ack);
}

}  // namespace

int run_peer(const CaseSpec& spec, int domain_id, const std::string& profiles_file) {
  StopSignal::install();
  Participant participant(
      ParticipantOptions{"bench_peer", domain_id, profiles_file, "vigor_participant"});
  auto acks = std::make_shared<Publisher<VelocityScrew>>(participant, spec.ack_topic(),
                                                         QosKind::kEvent);
  std::shared_ptr<void> reader;
  switch (spec.payload) {
    case Payload::kVelocityScrew:
      reader = std::make_shared<Subscriber<VelocityScrew>>(
          participant, spec.data_topic(), QosKind::kCommand,
          [acks](const VelocityScrew& m, const SampleMeta&) {
            send_ack(*acks, m.header().seq(), true, monotonic_ns());
          });
      break;
    case Payload::kImageFrame:
      reader = std::make_shared<Subscriber<vigor::msg::ImageFrame>>(
          participant, spec.data_topic(), QosKind::kImageFrame,
          [acks, bytes = spec.image_bytes()](const vigor::msg::ImageFrame& m, const SampleMeta&) {
            const int64_t received = monotonic_ns();
            send_ack(*acks, m.seq(),
                     m.data_size() == bytes && pixels_match(m.data().data(), bytes, m.seq()),
                     received);
          });
      break;
    case Payload::kImage:
      reader = std::make_shared<Subscriber<vigor::msg::Image>>(
          participant, spec.data_topic(), QosKind::kImage,
          [acks, bytes = spec.image_bytes()](const vigor::msg::Image& m, const SampleMeta&) {
            const int64_t received = monotonic_ns();
            send_ack(*acks, m.header().seq(),
                     m.data().size() == bytes &&
                         pixels_match(m.data().data(), bytes, m.header().seq()),
                     received);
          });
      break;
  }
  while (!StopSignal::wait_for(std::chrono::milliseconds(200))) {
  }
  reader.reset();
  acks.reset();
  return 0;
}

}  // namespace vigor::bench
