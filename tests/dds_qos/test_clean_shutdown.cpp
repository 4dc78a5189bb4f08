// A process with publishers and subscribers (tests/dds' echo peer, under traffic) stops on
// SIGTERM or SIGINT: exit code 0 within 2 s, not one warning or error line (Fast DDS's included),
// and once its partner has gone too, none of its /dev/shm files is left (issue 2, item 3).
#include <gtest/gtest.h>
#include <signal.h>

#include <atomic>
#include <cstring>
#include <optional>
#include <thread>

#include "child_output.hpp"
#include "fastdds_log.hpp"
#include "shm_files.hpp"
#include "vigor/runtime/publisher.hpp"
#include "vigor/runtime/subscriber.hpp"

using namespace vigor::runtime;
using namespace std::chrono_literals;
using vigor::test::eventually;
using vigor::test::is_warning_line;

TEST(WarningLines, RecognisesFastDdsAndSpdlogLines) {
  EXPECT_TRUE(is_warning_line("2024-01-02 10:11:12.345 [RTPS_TRANSPORT_SHM Error] Failed "
                              "init_port fastrtps_port7413: open_and_lock_file failed -> "
                              "Function open_port_internal"));
  EXPECT_TRUE(is_warning_line("2024-01-02 10:11:12.345 [PARTICIPANT Warning] something"));
  EXPECT_TRUE(is_warning_line("[2024-01-02 10:11:12.345] [warning] write on 'x' failed"));
  EXPECT_TRUE(is_warning_line("2024-01-02 10:11:12.345 error [echo_peer] boom"));
  EXPECT_FALSE(is_warning_line("[2024-01-02 10:11:12.345] [info] participant up"));
  EXPECT_FALSE(is_warning_line("counts command=1 state=2 frame=3"));
}

class CleanShutdown : public ::testing::TestWithParam<int> {};

TEST_P(CleanShutdown, EchoPeerExitsZeroQuicklySilentlyAndLeavesNoFiles) {
  const int sig = GetParam();
  vigor::test::CapturedChild peer({vigor::test::bin("vigor_test_echo_peer"), "--domain",
                                   std::to_string(vigor::test::domain_id())});
  std::set<std::string> peer_files;
  std::optional<ExitStatus> status;
  std::chrono::steady_clock::duration took{};
  bool echoing = false;
  std::atomic<uint64_t> screws_back{0}, frames_back{0};
  {
    Participant participant(ParticipantOptions{"shutdown_test", vigor::test::domain_id(), "",
                                               "vigor_participant"});
    Subscriber<vigor::msg::VelocityScrew> screw_echo(
        participant, "rt/out/VelocityScrew", QosKind::kState,
        [&](const vigor::msg::VelocityScrew&, const SampleMeta&) { ++screws_back; });
    Subscriber<vigor::msg::ImageFrame> frame_echo(
        participant, "rt/out/ImageFrame", QosKind::kImageFrame,
        [&](const vigor::msg::ImageFrame&, const SampleMeta&) { ++frames_back; });
    Publisher<vigor::msg::VelocityScrew> screws(participant, "rt/in/VelocityScrew",
                                                QosKind::kState);
    Publisher<vigor::msg::ImageFrame> frames(participant, "rt/in/ImageFrame",
                                             QosKind::kImageFrame);

    // Traffic both ways until the peer has gone: it is stopped in the middle of its work.
    std::atomic<bool> sending{true};
    std::thread traffic([&] {
      uint64_t seq = 0;
      while (sending) {
        vigor::msg::VelocityScrew m;
        m.header().seq(++seq);
        screws.publish(m);
        if (auto* f = frames.loan()) {
          f->seq(seq);
          f->data_size(640 * 480);
          std::memset(f->data().data(), 0, 640 * 480);
          frames.publish_loan(f);
        }
        std::this_thread::sleep_for(10ms);
      }
    });
    echoing = eventually([&] { return screws_back > 10 && frames_back > 10; });
    peer_files = vigor::test::shm_files_of(peer.pid());

    const auto t0 = std::chrono::steady_clock::now();
    peer.process().send_signal(sig);
    status = peer.wait_for_exit(2s);
    took = std::chrono::steady_clock::now() - t0;
    sending = false;
    traffic.join();
  }

  ASSERT_TRUE(echoing) << "the echo peer never echoed (screws " << screws_back << ", frames "
                       << frames_back << "); output:\n"
                       << vigor::test::joined(peer.lines());
  ASSERT_TRUE(status.has_value()) << "still running 2 s after signal " << sig;
  EXPECT_TRUE(status->success()) << status->describe();
  std::printf("signal %d: exit 0 after %.0f ms\n", sig,
              std::chrono::duration<double, std::milli>(took).count());
  const auto warnings = vigor::test::warning_lines(peer.lines());
  EXPECT_TRUE(warnings.empty()) << "warnings while stopping:\n" << vigor::test::joined(warnings);

  // Segments shared with us go when the last user closes them: our participant is gone now.
  ASSERT_FALSE(peer_files.empty()) << "the peer used no /dev/shm file: no SHM transport?";
  const bool all_removed =
      eventually([&] { return vigor::test::still_existing(peer_files).empty(); }, 2s);
  EXPECT_TRUE(all_removed) << "left in /dev/shm after a clean stop:\n"
                           << vigor::test::listed(vigor::test::still_existing(peer_files));
}

INSTANTIATE_TEST_SUITE_P(Signals, CleanShutdown, ::testing::Values(SIGTERM, SIGINT),
                         [](const auto& info) {
                           return info.param == SIGTERM ? "Sigterm" : "Sigint";
                         });
