// Subscriber process of the dds_qos tests: reads the stall test's four topics and prints
// "ready" once its readers exist, then every 50 ms
//   counts command=N state=N frame=N image=N
// Exits 0 on SIGTERM.
#include <CLI/CLI.hpp>

#include <cstdio>

#include "qos_topics.hpp"
#include "vigor/runtime/stop_signal.hpp"
#include "vigor/runtime/subscriber.hpp"

using namespace vigor::runtime;
namespace qos = vigor::test::qos;

int main(int argc, char** argv) {
  StopSignal::install();
  CLI::App app{"Subscriber process of the dds_qos tests"};
  int domain = -1;
  app.add_option("--domain", domain, "DDS domain id");
  CLI11_PARSE(app, argc, argv);

  Participant participant(ParticipantOptions{"qos_subscriber", domain, "", "vigor_participant"});
  Subscriber<vigor::msg::VelocityScrew> command(participant, qos::kCommandTopic, QosKind::kCommand,
                                                [](const auto&, const SampleMeta&) {},
                                                qos::kCommandRequestedDeadline);
  Subscriber<vigor::msg::VelocityScrew> state(participant, qos::kStateTopic, QosKind::kState,
                                              [](const auto&, const SampleMeta&) {});
  Subscriber<vigor::msg::ImageFrame> frame(participant, qos::kFrameTopic, QosKind::kImageFrame,
                                           [](const auto&, const SampleMeta&) {});
  Subscriber<vigor::msg::Image> image(participant, qos::kImageTopic, QosKind::kImage,
                                      [](const auto&, const SampleMeta&) {});
  std::printf("ready\n");
  std::fflush(stdout);
  while (!StopSignal::wait_for(std::chrono::milliseconds(50))) {
    std::printf("counts command=%llu state=%llu frame=%llu image=%llu\n",
                static_cast<unsigned long long>(command.received()),
                static_cast<unsigned long long>(state.received()),
                static_cast<unsigned long long>(frame.received()),
                static_cast<unsigned long long>(image.received()));
    std::fflush(stdout);
  }
  return 0;
}
