// A participant killed with SIGKILL leaves its Fast DDS shared-memory files in /dev/shm (issue 2,
// item 6). `fastdds shm clean` removes the SHM transport's segments and exclusively locked ports,
// but in Fast DDS 2.9 neither shared ports (an SHM-only profile's discovery port) nor data-sharing
// segments (fast_datasharing_*, the 30 MB pool of an ImageFrame writer): shm_clean.sh removes
// those too. After it a participant starts without "Failed init_port".
// (2.9.1 itself recovers a zombie port without that error; the old versions of Fast-DDS #2003
// printed it. So the test checks the files, and the clean start after the cleanup.)
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <set>
#include <thread>

#include "child_output.hpp"
#include "fastdds_log.hpp"
#include "shm_files.hpp"

using namespace std::chrono_literals;
using vigor::test::CapturedChild;
using vigor::test::QosSubscriberProcess;
using vigor::test::listed;
using vigor::test::only_named;
using vigor::test::shm_files_of;
using vigor::test::still_existing;

namespace {

// The files `fastdds shm clean` (2.9) knows: fastrtps_* except ports locked shared (_sl).
std::set<std::string> known_to_fastdds_clean(const std::set<std::string>& files) {
  std::set<std::string> known;
  for (const auto& f : only_named(files, "fastrtps_")) {
    const std::string port = f.size() > 3 && f.compare(f.size() - 3, 3, "_sl") == 0
                                 ? f.substr(0, f.size() - 3)
                                 : f;
    if (!files.count(port + "_sl")) known.insert(f);
  }
  return known;
}

bool mentions_failed_init_port(const std::vector<std::string>& lines) {
  for (const auto& l : lines) {
    if (l.find("Failed init_port") != std::string::npos) return true;
  }
  return false;
}

// Starts a subscriber process, lets it run its start-up, stops it cleanly; returns its output.
std::vector<std::string> output_of_one_clean_run() {
  QosSubscriberProcess next;
  EXPECT_TRUE(next.wait_ready()) << "the next participant never started";
  std::this_thread::sleep_for(500ms);
  next.process().send_signal(SIGTERM);
  const auto status = next.wait_for_exit(5s);
  EXPECT_TRUE(status.has_value() && status->success())
      << "next participant: " << (status ? status->describe() : "still running");
  return next.lines();
}

}  // namespace

TEST(ShmCleanup, SigkillLeavesFilesThatTheCleanupRemoves) {
  std::set<std::string> files;
  {
    QosSubscriberProcess victim;
    ASSERT_TRUE(victim.wait_ready()) << "the victim process never started";
    files = shm_files_of(victim.pid());
    ASSERT_FALSE(files.empty()) << "the victim's participant uses no /dev/shm file: is the SHM "
                                   "transport of deploy/dds/one-host.xml in use?";
    victim.process().send_signal(SIGKILL);
    const auto status = victim.wait_for_exit(5s);
    ASSERT_TRUE(status.has_value() && !status->exited && status->signal == SIGKILL);
  }
  const auto left = still_existing(files);
  ASSERT_FALSE(left.empty()) << "SIGKILL left none of the victim's files:\n" << listed(files);
  std::printf("left by SIGKILL (%zu of %zu):\n%s", left.size(), files.size(),
              listed(left).c_str());

  CapturedChild fastdds_clean({"fastdds", "shm", "clean"});
  const auto fastdds_status = fastdds_clean.wait_for_exit(30s);
  ASSERT_TRUE(fastdds_status.has_value()) << "fastdds shm clean did not finish";
  ASSERT_TRUE(fastdds_status->success())
      << "fastdds shm clean: " << fastdds_status->describe() << "\n"
      << vigor::test::joined(fastdds_clean.lines());
  const auto transport_left = still_existing(known_to_fastdds_clean(files));
  EXPECT_TRUE(transport_left.empty()) << "fastdds shm clean left:\n" << listed(transport_left);
  std::printf("left by fastdds shm clean:\n%s", listed(still_existing(files)).c_str());

  CapturedChild clean({vigor::test::source_dir() + "/tests/dds_qos/shm_clean.sh"});
  const auto clean_status = clean.wait_for_exit(30s);
  ASSERT_TRUE(clean_status.has_value()) << "shm_clean.sh did not finish";
  ASSERT_TRUE(clean_status->success()) << "shm_clean.sh: " << clean_status->describe() << "\n"
                                       << vigor::test::joined(clean.lines());
  const auto after_clean = still_existing(files);
  EXPECT_TRUE(after_clean.empty()) << "shm_clean.sh left:\n" << listed(after_clean);

  const auto after = output_of_one_clean_run();
  EXPECT_FALSE(mentions_failed_init_port(after))
      << "a start after fastdds shm clean still fails to init a port:\n"
      << vigor::test::joined(after);
  EXPECT_TRUE(vigor::test::warning_lines(after).empty())
      << "warnings from a start after the clean:\n"
      << vigor::test::joined(vigor::test::warning_lines(after));
}
