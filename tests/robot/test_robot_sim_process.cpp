// The robot_sim executable itself: --help, a refused parameter, and a run that serves a client,
// writes its CSV log and exits cleanly on SIGTERM.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <string>

#include "sim_fixture.hpp"

namespace vigor::robot_sim {
namespace {

using namespace std::chrono_literals;

// ctest sets VIGOR_BIN_DIR; run by hand, the executables sit next to the test binary.
std::string bin(const std::string& name) {
  if (const char* dir = std::getenv("VIGOR_BIN_DIR")) return std::string(dir) + "/" + name;
  char self[4096] = {};
  const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
  const std::string path(self, n > 0 ? static_cast<size_t>(n) : 0);
  return path.substr(0, path.find_last_of('/') + 1) + name;
}

// A child process whose stdout and stderr we read.
class Child {
 public:
  explicit Child(std::vector<std::string> args) {
    int fds[2];
    if (::pipe(fds) != 0) throw std::runtime_error("pipe");
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(fds[1], 1);
      ::dup2(fds[1], 2);
      ::close(fds[0]);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execv(argv[0], argv.data());
      _exit(127);
    }
    ::close(fds[1]);
    out_ = fds[0];
  }
  ~Child() {
    if (pid_ > 0) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    ::close(out_);
  }
  // Reads until `pattern` matches the output so far (or the child closes its output).
  std::smatch wait_for(const std::regex& pattern) {
    std::smatch m;
    char buf[512];
    while (!std::regex_search(text_, m, pattern)) {
      const ssize_t n = ::read(out_, buf, sizeof buf);
      if (n <= 0) break;
      text_.append(buf, static_cast<size_t>(n));
    }
    std::regex_search(text_, m, pattern);
    return m;
  }
  int terminate_and_wait(int sig) {
    ::kill(pid_, sig);
    return wait();
  }
  int wait() {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  const std::string& text() {
    char buf[512];
    ssize_t n;
    while ((n = ::read(out_, buf, sizeof buf)) > 0) text_.append(buf, static_cast<size_t>(n));
    return text_;
  }

 private:
  pid_t pid_ = -1;
  int out_ = -1;
  std::string text_;
};

TEST(RobotSimProcess, HelpExitsZero) {
  Child c({bin("robot_sim"), "--help"});
  EXPECT_EQ(c.wait(), 0);
  EXPECT_NE(c.text().find("--initial-joints"), std::string::npos);
}

TEST(RobotSimProcess, RefusesABadParameterNamingIt) {
  Child c({bin("robot_sim"), "--set", "watchdog.missed_cycles=0"});
  EXPECT_EQ(c.wait(), 1);
  EXPECT_NE(c.text().find("watchdog.missed_cycles: expected an integer in [1, 1000]"),
            std::string::npos)
      << c.text();
}

TEST(RobotSimProcess, ServesLogsAndStopsCleanlyOnSigterm) {
  const std::string csv =
      ::testing::TempDir() + "robot_sim_cycles_" + std::to_string(::getpid()) + ".csv";
  std::remove(csv.c_str());
  Child c({bin("robot_sim"), "--set", "link.port=0", "--set", "log.csv=" + csv, "--initial-joints",
           "0,-0.4,-1.9,0,-0.8,0"});
  const auto m = c.wait_for(std::regex("listening on 127\\.0\\.0\\.1:([0-9]+)"));
  ASSERT_FALSE(m.empty()) << c.text();
  const auto port = static_cast<uint16_t>(std::stoi(m[1].str()));
  {
    testing::TestClient client(port);
    auto s = client.next_state();
    ASSERT_TRUE(s);
    EXPECT_NEAR(s->second.position[1], -0.4, 1e-4);  // --initial-joints (+ encoder noise)
    for (int i = 0; i < 50; ++i) {
      client.answer(s->first, testing::joint1(0.1));
      s = client.latest_state();
      ASSERT_TRUE(s);
    }
  }
  EXPECT_EQ(c.terminate_and_wait(SIGTERM), 0);
  std::ifstream in(csv);
  ASSERT_TRUE(in) << csv;
  std::string header, line;
  std::getline(in, header);
  EXPECT_EQ(header.rfind("cycle_index,t_ns,status,faults,command_echo,q1", 0), 0u) << header;
  int rows = 0;
  bool moved = false;
  while (std::getline(in, line)) {
    ++rows;
    if (line.find(",1,") != std::string::npos) moved = true;  // status running
  }
  EXPECT_GT(rows, 50);
  EXPECT_TRUE(moved);
}

}  // namespace
}  // namespace vigor::robot_sim
