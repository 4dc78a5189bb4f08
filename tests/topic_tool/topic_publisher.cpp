// Test publisher for the vigor_topic tests: publishes one of the round-trip samples on a topic at
// a steady rate, header.seq counting from 0. Exits 0 on SIGTERM.
#include <CLI/CLI.hpp>
#include <thread>

#include "roundtrip_types.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/stop_signal.hpp"
#include "vigor/runtime/time.hpp"

using namespace vigor::runtime;

namespace {

template <class Msg>
void publish_at(Participant& participant, const std::string& topic, QosKind qos, Msg sample,
                double rate_hz) {
  Publisher<Msg> publisher(participant, topic, qos);
  const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / rate_hz));
  auto next = std::chrono::steady_clock::now();
  for (uint64_t seq = 0; !StopSignal::requested(); ++seq) {
    sample.header().seq(seq);
    sample.header().stamp_ns(now_ns());
    publisher.publish(sample);
    next += period;
    std::this_thread::sleep_until(next);
  }
}

}  // namespace

int main(int argc, char** argv) {
  StopSignal::install();
  CLI::App app{"Publishes a test sample at a steady rate"};
  int domain = -1;
  std::string topic = "rt/test/pose";
  std::string type = "pose";
  std::string name = "test_publisher";
  double rate_hz = 50;
  app.add_option("--domain", domain, "DDS domain id");
  app.add_option("--topic", topic, "Topic name");
  app.add_option("--type", type,
                 "pose (TrackedPose, reliable), image (Image, best effort), "
                 "status (RobotStatus, transient local)")
      ->check(CLI::IsMember({"pose", "image", "status"}));
  app.add_option("--rate", rate_hz, "Samples per second")->check(CLI::Range(0.1, 10000.0));
  app.add_option("--name", name, "Participant name");
  CLI11_PARSE(app, argc, argv);

  Participant participant(ParticipantOptions{name, domain, "", "vigor_participant"});
  if (type == "pose") {
    publish_at(participant, topic, QosKind::kState, vigor::test::sample_tracked_pose(), rate_hz);
  } else if (type == "image") {
    publish_at(participant, topic, QosKind::kImage, vigor::test::sample_image(), rate_hz);
  } else {
    publish_at(participant, topic, QosKind::kLatched, vigor::test::sample_robot_status(), rate_hz);
  }
  return 0;
}
