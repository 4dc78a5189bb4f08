// The robot_sim executable itself: --help, a refused parameter, and a run that serves a client,
// writes its CSV log and exits cleanly on SIGTERM.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <regex>
#include <string>

#include "sim_fixture.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/test/output_lines.hpp"
#include "vigor/test/run_command.hpp"
#include "vigor/test/test_env.hpp"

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

TEST(RobotSimProcess, HelpExitsZero) {
  const auto c = test::run_command({bin("robot_sim"), "--help"});
  EXPECT_EQ(c.exit_code(), 0);
  EXPECT_NE(c.output.find("--initial-joints"), std::string::npos);
}

TEST(RobotSimProcess, RefusesABadParameterNamingIt) {
  const auto c = test::run_command({bin("robot_sim"), "--set", "watchdog.missed_cycles=0"});
  EXPECT_EQ(c.exit_code(), 1);
  EXPECT_NE(c.output.find("watchdog.missed_cycles: expected an integer in [1, 1000]"),
            std::string::npos)
      << c.output;
}

TEST(RobotSimProcess, ServesLogsAndStopsCleanlyOnSigterm) {
  const std::string csv =
      ::testing::TempDir() + "robot_sim_cycles_" + std::to_string(::getpid()) + ".csv";
  std::remove(csv.c_str());
  test::OutputLines out;
  runtime::ChildProcess c(
      runtime::ProcessSpec{{bin("robot_sim"), "--set", "link.port=0", "--set", "log.csv=" + csv,
                            "--initial-joints", "0,-0.4,-1.9,0,-0.8,0"},
                           {},
                           out.sink(),
                           {}});
  const std::regex listening("listening on 127\\.0\\.0\\.1:([0-9]+)");
  std::smatch m;
  std::string text;
  ASSERT_TRUE(test::eventually(
      [&] {
        text = out.dump();
        return std::regex_search(text, m, listening);
      },
      20s))
      << out.dump();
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
  c.send_signal(SIGTERM);
  const auto status = c.wait_for(20s);
  ASSERT_TRUE(status.has_value()) << "robot_sim did not end on SIGTERM";
  EXPECT_EQ(status->exited ? status->code : -1, 0) << status->describe();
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
