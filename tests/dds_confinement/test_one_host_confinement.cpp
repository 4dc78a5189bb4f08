// Issue 12 part 2, "packets stay on the host": the eye-in-hand cell under the default profile
// (deploy/dds/one-host.xml). While it runs, every one of its processes (the launcher included)
// has no UDP or TCP socket bound to anything but a loopback address (0.0.0.0 and :: count as
// external: they receive on every interface, and a sender bound to them may leave by any), except
// UDP sockets bound to a multicast group (Fast DDS binds its discovery socket to 239.255.0.1 when
// it has an interface whitelist), and no interface but lo has joined the DDS discovery group
// 239.255.0.1. /proc/net/igmp is host-wide, not per process: if the group is joined on an
// external interface before the cell starts or after it stopped, another program on the host did
// it (any Fast DDS process without such a profile), and that part of the test is skipped.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "vigor/runtime/process.hpp"
#include "vigor/test/test_env.hpp"

using namespace vigor::runtime;
using namespace std::chrono_literals;

namespace {

struct SocketEntry {
  std::string table;  // udp, udp6, tcp, tcp6
  std::string local;  // hex address as in /proc/net/*, e.g. 0100007F
  std::string port;   // hex
  std::string state;  // hex (0A: TCP listen)
};

// inode -> socket, from /proc/net/{udp,udp6,tcp,tcp6}.
std::map<std::string, SocketEntry> socket_table() {
  std::map<std::string, SocketEntry> out;
  for (const std::string table : {"udp", "udp6", "tcp", "tcp6"}) {
    std::ifstream in("/proc/net/" + table);
    std::string line;
    std::getline(in, line);  // header
    while (std::getline(in, line)) {
      std::istringstream s(line);
      std::string sl, local, remote, state, queues, timer, retr, uid, timeout, inode;
      s >> sl >> local >> remote >> state >> queues >> timer >> retr >> uid >> timeout >> inode;
      const auto colon = local.find(':');
      if (colon == std::string::npos) continue;
      out[inode] = {table, local.substr(0, colon), local.substr(colon + 1), state};
    }
  }
  return out;
}

// /proc/net prints an IPv4 address as one little-endian word: 127.x.y.z ends in "7F".
bool is_loopback(const SocketEntry& e) {
  if (e.local.size() == 8) return e.local.substr(6, 2) == "7F";
  if (e.local == "00000000000000000000000001000000") return true;  // ::1
  // ::ffff:127.x.y.z
  return e.local.substr(0, 16) == "0000000000000000" && e.local.substr(16, 8) == "FFFF0000" &&
         e.local.substr(30, 2) == "7F";
}

// A UDPv4 socket bound to a group (224.0.0.0/4) receives only what is sent to that group, on the
// interfaces where it is joined (checked with /proc/net/igmp).
bool is_multicast_group(const SocketEntry& e) {
  return e.table == "udp" && e.local.size() == 8 && e.local[6] == 'E';
}

std::string describe(const SocketEntry& e) {
  std::string addr;
  if (e.local.size() == 8) {
    const unsigned long v = std::stoul(e.local, nullptr, 16);
    addr = std::to_string(v & 0xff) + "." + std::to_string((v >> 8) & 0xff) + "." +
           std::to_string((v >> 16) & 0xff) + "." + std::to_string((v >> 24) & 0xff);
  } else {
    addr = "[" + e.local + "]";
  }
  return e.table + " " + addr + ":" + std::to_string(std::stoul(e.port, nullptr, 16)) +
         " state " + e.state;
}

pid_t parent_of(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string text((std::istreambuf_iterator<char>(in)), {});
  const auto paren = text.rfind(')');
  if (paren == std::string::npos) return -1;
  std::istringstream s(text.substr(paren + 2));
  char state = 0;
  pid_t ppid = -1;
  s >> state >> ppid;
  return ppid;
}

std::string command_of(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/comm");
  std::string name;
  std::getline(in, name);
  return name;
}

// `root` and every process below it.
std::vector<pid_t> process_tree(pid_t root) {
  std::map<pid_t, std::vector<pid_t>> children;
  for (const auto& d : std::filesystem::directory_iterator("/proc")) {
    const std::string name = d.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = std::stoi(name);
    children[parent_of(pid)].push_back(pid);
  }
  std::vector<pid_t> out{root};
  for (size_t i = 0; i < out.size(); ++i) {
    for (pid_t c : children[out[i]]) out.push_back(c);
  }
  return out;
}

std::set<std::string> socket_inodes(pid_t pid) {
  std::set<std::string> out;
  std::error_code ec;
  for (const auto& fd :
       std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    const std::string target = std::filesystem::read_symlink(fd.path(), ec).string();
    if (target.rfind("socket:[", 0) == 0) out.insert(target.substr(8, target.size() - 9));
  }
  return out;
}

// Interfaces other than lo on which 239.255.0.1 is joined (/proc/net/igmp prints the group as
// a little-endian word: 0100FFEF).
std::vector<std::string> external_interfaces_with_dds_group() {
  std::ifstream in("/proc/net/igmp");
  std::string line, device;
  std::vector<std::string> out;
  std::getline(in, line);
  while (std::getline(in, line)) {
    if (!line.empty() && line[0] != '\t' && line[0] != ' ') {
      std::istringstream s(line);
      std::string index;
      s >> index >> device;
    } else if (line.find("0100FFEF") != std::string::npos && device != "lo") {
      out.push_back(device);
    }
  }
  return out;
}

}  // namespace

TEST(OneHostConfinement, TheCellUsesNoExternalAddressAndJoinsNoExternalGroup) {
  const auto groups_before = external_interfaces_with_dds_group();
  const auto run_dir = std::filesystem::temp_directory_path() /
                       ("vigor_confine_" + std::to_string(getpid()));
  std::filesystem::create_directories(run_dir);
  std::mutex mutex;
  std::string all;
  ChildProcess launch(ProcessSpec{
      {vigor::test::bin("vigor"), "launch",
       vigor::test::source_dir() + "/deploy/cell-eye-in-hand.yaml", "--domain",
       std::to_string(vigor::test::domain_id())},
      {{"VIGOR_RUN_DIR", run_dir.string()},
       {"VIGOR_CONTROLLER_PORT", std::to_string(31000 + vigor::test::domain_id())}},
      [&](const std::string& line) {
        std::lock_guard lock(mutex);
        all += line + "\n";
      },
      {}});
  const auto text = [&] {
    std::lock_guard lock(mutex);
    return all;
  };
  ASSERT_TRUE(vigor::test::eventually(
      [&] { return text().find("all processes ready") != std::string::npos; }, 60s))
      << text();
  // Discovery and the first samples between the components (a few announcement periods).
  std::this_thread::sleep_for(4s);

  const auto tree = process_tree(launch.pid());
  const auto sockets = socket_table();
  std::set<std::string> names;
  int checked = 0;
  for (pid_t pid : tree) {
    const std::string name = command_of(pid);
    names.insert(name);
    for (const auto& inode : socket_inodes(pid)) {
      const auto it = sockets.find(inode);
      if (it == sockets.end()) continue;  // a Unix or netlink socket
      ++checked;
      EXPECT_TRUE(is_loopback(it->second) || is_multicast_group(it->second))
          << name << " (pid " << pid << ") has a socket on a non-loopback address: "
          << describe(it->second);
    }
  }
  for (const char* p : {"robot_sim", "robot_gateway", "sim_camera", "edge_tracker", "pose_servo"}) {
    EXPECT_TRUE(names.count(p)) << p << " is not running\n" << text();
  }
  EXPECT_GT(checked, 0) << "no UDP/TCP socket found at all: the controller link is TCP";
  const auto groups_during = external_interfaces_with_dds_group();

  const auto status = launch.stop(10s);
  EXPECT_TRUE(status.success()) << status.describe() << "\n" << text();
  std::error_code ec;
  std::filesystem::remove_all(run_dir, ec);
  const auto groups_after = external_interfaces_with_dds_group();
  if (!groups_during.empty() && (!groups_before.empty() || !groups_after.empty())) {
    GTEST_SKIP() << "sockets checked; the multicast part is not: 239.255.0.1 is joined on "
                 << groups_during[0] << (groups_before.empty() ? " after" : " before")
                 << " the cell ran, by another program on this host";
  }
  EXPECT_TRUE(groups_during.empty())
      << "239.255.0.1 joined on " << groups_during[0] << " while the cell ran (only then)";
}
