// A child started by ChildProcess holds stdin, stdout and stderr and nothing else of its parent:
// not a launcher's DDS sockets, not its /dev/shm/fastrtps_* port locks (by which Fast DDS judges a
// shared-memory port alive, so a restarted process could take a dead peer's port for a live one),
// not an open file. Fails if the descriptors are not closed at exec.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "vigor/runtime/participant.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/test/test_env.hpp"

namespace vigor::runtime {
namespace {

// The targets of the child's descriptors, as `ls -l /proc/self/fd` of the child shows them.
std::vector<std::string> child_descriptors() {
  std::mutex mutex;
  std::vector<std::string> lines;
  ProcessSpec spec;
  // readlink of each entry, from inside the child (the shell's own descriptors are 0-2, and 255
  // or 10 for its script: bash -c keeps none).
  spec.argv = {"/bin/sh", "-c",
               "for f in /proc/$$/fd/*; do echo \"${f##*/} $(readlink $f)\"; done"};
  spec.on_line = [&](const std::string& line) {
    std::lock_guard lock(mutex);
    lines.push_back(line);
  };
  ChildProcess child(std::move(spec));
  const auto status = child.wait_for(std::chrono::seconds(20));
  EXPECT_TRUE(status && status->success());
  std::lock_guard lock(mutex);
  return lines;
}

TEST(ChildDescriptors, AChildInheritsNoSocketNoShmLockNoFile) {
  // What a launcher holds: a DDS participant (UDP sockets, SHM port locks) and an open file.
  Participant participant(ParticipantOptions{"descriptor_test", test::domain_id(), "",
                                             "vigor_participant"});
  const std::string path =
      (std::filesystem::temp_directory_path() / ("vigor_fd_test_" + std::to_string(getpid())))
          .string();
  const int file = ::open(path.c_str(), O_CREAT | O_WRONLY, 0600);  // not O_CLOEXEC on purpose
  ASSERT_GE(file, 0);

  const auto lines = child_descriptors();
  ::close(file);
  std::filesystem::remove(path);
  ASSERT_FALSE(lines.empty());
  for (const auto& line : lines) {
    const int fd = std::stoi(line.substr(0, line.find(' ')));
    const std::string target = line.substr(line.find(' ') + 1);
    if (fd <= 2) continue;
    // The shell's own descriptor for the /proc/PID/fd listing itself.
    if (target.rfind("/proc/", 0) == 0) continue;
    EXPECT_EQ(target.find("socket:"), std::string::npos) << "inherited a socket: fd " << line;
    EXPECT_EQ(target.find("/dev/shm/"), std::string::npos) << "inherited a SHM lock: fd " << line;
    EXPECT_NE(target, path) << "inherited an open file: fd " << line;
  }
}

}  // namespace
}  // namespace vigor::runtime
