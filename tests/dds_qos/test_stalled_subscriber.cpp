// A subscriber process stopped with SIGSTOP for 2 s must not slow its publishers (issue 2,
// item 3): the command and state screws at 250 Hz, the camera's ImageFrame at 100 Hz and the
// compact 5 MP Image a recorder reads at 25 Hz keep their rate, no write blocks, and the
// subscriber receives again after SIGCONT.
#include <gtest/gtest.h>
#include <signal.h>

#include <algorithm>
#include <cstring>
#include <memory>
#include <thread>

#include "child_output.hpp"
#include "paced_writer.hpp"
#include "qos_topics.hpp"
#include "vigor/runtime/publisher.hpp"

using namespace vigor::runtime;
using namespace std::chrono_literals;
using vigor::test::eventually;
using vigor::test::PacedWriter;
namespace qos = vigor::test::qos;

namespace {

constexpr auto kStall = 2s;
// Correctness bound on blocking, generous against machine speed: a blocked writer waits
// max_blocking_time (or forever), a running one takes microseconds.
constexpr int64_t kMaxWriteNs = 50'000'000;
constexpr double kMinRateFraction = 0.9;

bool write_screw(Publisher<vigor::msg::VelocityScrew>& pub, uint64_t& seq) {
  vigor::msg::VelocityScrew m;
  m.header().seq(++seq);
  m.header().stamp_ns(now_ns());
  m.header().frame_id("camera");
  return pub.publish(m);
}

// The camera's path: loan a slot, write the frame into it, publish. Only the header and a few
// pixels are written: blocking does not depend on the pixels, and the test should not load the
// machine with 500 MB/s of memset.
bool write_frame(Publisher<vigor::msg::ImageFrame>& pub, uint64_t& seq) {
  vigor::msg::ImageFrame* f = pub.loan();
  if (!f) return false;
  f->seq(++seq);
  f->stamp_ns(now_ns());
  f->width(2448);
  f->height(2048);
  f->step(2448);
  f->data_size(2448 * 2048);
  std::memset(f->data().data(), static_cast<int>(seq & 0xff), 4096);
  return pub.publish_loan(f);
}

// The recorder's path: a compact frame, serialized by the write (its pixels are constant here).
bool write_image(Publisher<vigor::msg::Image>& pub, vigor::msg::Image& image, uint64_t& seq) {
  image.header().seq(++seq);
  image.header().stamp_ns(now_ns());
  return pub.publish(image);
}

struct WindowStats {
  size_t ok_writes = 0;
  size_t failed_writes = 0;
  int64_t max_write_ns = 0;
};

WindowStats stats_between(const PacedWriter& w, int64_t from_ns, int64_t to_ns) {
  WindowStats s;
  for (const auto& r : w.records()) {
    if (r.start_ns < from_ns || r.start_ns >= to_ns) continue;
    (r.ok ? s.ok_writes : s.failed_writes) += 1;
    s.max_write_ns = std::max(s.max_write_ns, r.duration_ns);
  }
  return s;
}

}  // namespace

TEST(StalledSubscriber, PublishersKeepTheirRateAndNeverBlock) {
  vigor::test::QosSubscriberProcess subscriber;
  ASSERT_TRUE(subscriber.wait_ready()) << "the subscriber process never started";

  Participant participant(ParticipantOptions{"qos_publisher", vigor::test::domain_id(), "",
                                             "vigor_participant"});
  Publisher<vigor::msg::VelocityScrew> command(participant, qos::kCommandTopic, QosKind::kCommand,
                                               qos::kCommandOfferedDeadline);
  Publisher<vigor::msg::VelocityScrew> state(participant, qos::kStateTopic, QosKind::kState);
  Publisher<vigor::msg::ImageFrame> frame(participant, qos::kFrameTopic, QosKind::kImageFrame);
  Publisher<vigor::msg::Image> image(participant, qos::kImageTopic, QosKind::kImage);
  ASSERT_TRUE(eventually([&] {
    return command.matched() > 0 && state.matched() > 0 && frame.matched() > 0 &&
           image.matched() > 0;
  })) << "the subscriber process never matched";

  vigor::msg::Image compact;
  compact.header().frame_id("camera");
  compact.width(qos::kImageWidth);
  compact.height(qos::kImageHeight);
  compact.encoding("mono8");
  compact.step(qos::kImageWidth);
  compact.data().assign(size_t{qos::kImageWidth} * qos::kImageHeight, 0x80);

  uint64_t command_seq = 0, state_seq = 0, frame_seq = 0, image_seq = 0;
  std::vector<std::unique_ptr<PacedWriter>> writers;
  writers.push_back(std::make_unique<PacedWriter>(
      "command", qos::kScrewRateHz, [&] { return write_screw(command, command_seq); }));
  writers.push_back(std::make_unique<PacedWriter>(
      "state", qos::kScrewRateHz, [&] { return write_screw(state, state_seq); }));
  writers.push_back(std::make_unique<PacedWriter>(
      "frame", qos::kFrameRateHz, [&] { return write_frame(frame, frame_seq); }));
  writers.push_back(std::make_unique<PacedWriter>(
      "image", qos::kImageRateHz, [&] { return write_image(image, compact, image_seq); }));
  for (auto& w : writers) w->start();

  ASSERT_TRUE(eventually([&] {
    const auto c = subscriber.latest();
    return c.command > 0 && c.state > 0 && c.frame > 0 && c.image > 0;
  })) << "the subscriber never received all four topics before the stall";
  std::this_thread::sleep_for(500ms);

  const int64_t stall_start = monotonic_ns();
  subscriber.process().send_signal(SIGSTOP);
  std::this_thread::sleep_for(kStall);
  const int64_t stall_end = monotonic_ns();
  subscriber.process().send_signal(SIGCONT);

  // Receiving again: counts printed after the resume grow by fresh samples on every topic.
  vigor::test::ReceivedCounts resumed;
  ASSERT_TRUE(eventually([&] {
    resumed = subscriber.latest_after(stall_end);
    return resumed.arrival_ns > 0;
  })) << "the subscriber printed nothing after SIGCONT";
  const bool receives_again = eventually([&] {
    const auto c = subscriber.latest();
    return c.command >= resumed.command + 25 && c.state >= resumed.state + 25 &&
           c.frame >= resumed.frame + 10 && c.image >= resumed.image + 5;
  });
  for (auto& w : writers) w->stop();
  const auto final_counts = subscriber.latest();
  EXPECT_TRUE(receives_again) << "after SIGCONT: command " << resumed.command << " -> "
                              << final_counts.command << ", state " << resumed.state << " -> "
                              << final_counts.state << ", frame " << resumed.frame << " -> "
                              << final_counts.frame << ", image " << resumed.image << " -> "
                              << final_counts.image;

  const double stall_s = static_cast<double>(stall_end - stall_start) / 1e9;
  for (const auto& w : writers) {
    const WindowStats in_stall = stats_between(*w, stall_start, stall_end);
    const WindowStats all = stats_between(*w, 0, INT64_MAX);
    const double nominal = w->rate_hz() * stall_s;
    std::printf("%-8s stall window: %zu writes (nominal %.0f), %zu failed, longest %.3f ms; "
                "whole run: %zu writes, longest %.3f ms\n",
                w->name().c_str(), in_stall.ok_writes, nominal, in_stall.failed_writes,
                static_cast<double>(in_stall.max_write_ns) / 1e6, all.ok_writes,
                static_cast<double>(all.max_write_ns) / 1e6);
    EXPECT_GE(static_cast<double>(in_stall.ok_writes), kMinRateFraction * nominal)
        << w->name() << ": the publisher slowed down while its subscriber was stopped";
    EXPECT_EQ(in_stall.failed_writes, 0u) << w->name() << ": writes failed during the stall";
    EXPECT_LT(all.max_write_ns, kMaxWriteNs) << w->name() << ": a write call blocked";
  }
  const auto status = subscriber.process().stop(5s);
  EXPECT_TRUE(status.success()) << "subscriber process: " << status.describe();
}
