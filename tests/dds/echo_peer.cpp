// Test peer: republishes every sample it receives on rt/in/<Type> onto rt/out/<Type>, for every
// message type, in its own process. Exits 0 on SIGTERM.
#include <CLI/CLI.hpp>

#include <memory>
#include <vector>

#include "roundtrip_types.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/stop_signal.hpp"
#include "vigor/runtime/subscriber.hpp"

using namespace vigor::runtime;

int main(int argc, char** argv) {
  StopSignal::install();
  CLI::App app{"Echo peer for the IDL round-trip test"};
  int domain = -1;
  app.add_option("--domain", domain, "DDS domain id");
  CLI11_PARSE(app, argc, argv);

  Participant participant(ParticipantOptions{"echo_peer", domain, "", "vigor_participant"});
  std::vector<std::shared_ptr<void>> keep;
  vigor::test::for_each_sample([&](const std::string& name, auto sample) {
    using Msg = decltype(sample);
    auto pub = std::make_shared<Publisher<Msg>>(participant, "rt/out/" + name, QosKind::kState);
    auto sub = std::make_shared<Subscriber<Msg>>(
        participant, "rt/in/" + name, QosKind::kState,
        [pub](const Msg& m, const SampleMeta&) { pub->publish(m); });
    keep.push_back(pub);
    keep.push_back(sub);
  });
  auto frame_pub =
      std::make_shared<Publisher<vigor::msg::ImageFrame>>(participant, "rt/out/ImageFrame",
                                                          QosKind::kImageFrame);
  auto frame_sub = std::make_shared<Subscriber<vigor::msg::ImageFrame>>(
      participant, "rt/in/ImageFrame", QosKind::kImageFrame,
      [frame_pub](const vigor::msg::ImageFrame& m, const SampleMeta&) {
        if (auto* out = frame_pub->loan()) {
          *out = m;
          frame_pub->publish_loan(out);
        }
      });
  keep.push_back(frame_pub);
  keep.push_back(frame_sub);
  while (!StopSignal::wait_for(std::chrono::milliseconds(200))) {
  }
  return 0;
}
