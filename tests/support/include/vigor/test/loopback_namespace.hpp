#pragma once
// For tests that serve GigE Vision cameras on 127.0.0.2, 127.0.0.3, ... (one fake camera per
// address, GVCP's port 3956 being fixed). Linux routes all of 127.0.0.0/8 to lo, but Aravis' fake
// camera binds only an address that an interface carries, and lo carries 127.0.0.1 alone. Rather
// than add addresses to the host's lo, the test moves itself into a network namespace of its own
// whose lo carries them: its children (the cell's processes) inherit it, no packet of theirs can
// reach another process of the host, and the 127.0.0.1:3956 of the other GigE suites stays free.
#include <sched.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

namespace vigor::test {

// Moves this process into a new network namespace whose lo is up, with multicast (Fast DDS
// discovery on loopback), and carries 127.0.0.1 and `addresses`. Returns "" when done, otherwise
// why not (not root, no `ip`), for GTEST_SKIP. Call it while the process has one thread only: a
// namespace belongs to a thread, and threads made earlier would stay behind.
inline std::string enter_loopback_namespace(const std::vector<std::string>& addresses) {
  std::size_t threads = 0;
  for ([[maybe_unused]] const auto& t : std::filesystem::directory_iterator("/proc/self/task")) {
    ++threads;
  }
  if (threads != 1) {
    return "the test has " + std::to_string(threads) +
           " threads already: enter the namespace before anything starts one";
  }
  if (std::system("command -v ip > /dev/null 2>&1") != 0) return "no `ip` (iproute2) to set up lo";
  if (unshare(CLONE_NEWNET) != 0) {
    return std::string("unshare(CLONE_NEWNET): ") + std::strerror(errno) + " (needs root)";
  }
  std::string script = "ip link set lo up multicast on";
  for (const auto& a : addresses) script += " && ip addr add " + a + "/8 dev lo";
  if (std::system(script.c_str()) != 0) return "'" + script + "' failed";
  return "";
}

}  // namespace vigor::test
