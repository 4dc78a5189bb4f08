// `vigor launch` as a user runs it: real processes, real heartbeats over DDS.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <regex>
#include <optional>
#include <sstream>
#include <thread>

#include "vigor/runtime/process.hpp"
#include "vigor/test/test_env.hpp"

using namespace vigor::runtime;
using vigor::test::eventually;

namespace {

struct LaunchRun {
  std::unique_ptr<ChildProcess> process;
  std::mutex mutex;
  std::vector<std::string> lines;

  // `options` go before the file, as a user types them.
  explicit LaunchRun(const std::string& launch_yaml, const std::vector<std::string>& options = {}) {
    const auto path = std::filesystem::temp_directory_path() /
                      ("launch_" + std::to_string(getpid()) + "_" +
                       std::to_string(counter()++) + ".yaml");
    std::ofstream(path) << launch_yaml;
    std::vector<std::string> argv = {vigor::test::bin("vigor"), "launch"};
    argv.insert(argv.end(), options.begin(), options.end());
    argv.insert(argv.end(), {path.string(), "--domain", std::to_string(vigor::test::domain_id())});
    process = std::make_unique<ChildProcess>(ProcessSpec{
        std::move(argv),
        {},
        [this](const std::string& line) {
          std::lock_guard lock(mutex);
          lines.push_back(line);
        },
        {}});
  }
  static int& counter() {
    static int c = 0;
    return c;
  }
  bool saw(const std::string& text) {
    std::lock_guard lock(mutex);
    for (const auto& l : lines) {
      if (l.find(text) != std::string::npos) return true;
    }
    return false;
  }
  std::vector<int> child_pids() {
    std::lock_guard lock(mutex);
    std::vector<int> pids;
    const std::regex re("started '.*' \\(pid ([0-9]+)\\)");
    for (const auto& l : lines) {
      std::smatch m;
      if (std::regex_search(l, m, re)) pids.push_back(std::stoi(m[1]));
    }
    return pids;
  }
  std::string all() {
    std::lock_guard lock(mutex);
    std::string s;
    for (const auto& l : lines) s += l + "\n";
    return s;
  }
};

bool alive(int pid) { return kill(pid, 0) == 0; }

std::string component(const std::string& name, const std::string& extra = "") {
  return "  - name: " + name + "\n    command: vigor_test_component\n" + extra;
}

}  // namespace

TEST(Launcher, StartsInOrderAfterHeartbeatsAndStopsCleanlyOnSigterm) {
  LaunchRun run("processes:\n" + component("first") + component("second"));
  ASSERT_TRUE(eventually([&] { return run.saw("all processes ready"); }, std::chrono::seconds(30)))
      << run.all();
  EXPECT_TRUE(run.saw("'first' is ready (first heartbeat)"));
  EXPECT_TRUE(run.saw("'second' is ready (first heartbeat)"));
  const auto pids = run.child_pids();
  ASSERT_EQ(pids.size(), 2u);
  run.process->send_signal(SIGTERM);
  const auto status = run.process->wait_for(std::chrono::seconds(20));
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(status->success()) << status->describe() << "\n" << run.all();
  EXPECT_TRUE(run.saw("'first' stopped cleanly"));
  EXPECT_TRUE(run.saw("'second' stopped cleanly"));
  for (int pid : pids) EXPECT_FALSE(alive(pid)) << pid;
}

TEST(Launcher, RequiredProcessDeathStopsEverythingAndFails) {
  LaunchRun run("processes:\n" + component("steady") +
                component("fragile", "    args: [--set, exit_after_s=4, --set, exit_code=3]\n"));
  const auto status = run.process->wait_for(std::chrono::seconds(30));
  ASSERT_TRUE(status.has_value()) << run.all();
  EXPECT_TRUE(status->exited);
  EXPECT_NE(status->code, 0) << run.all();
  EXPECT_TRUE(run.saw("required process 'fragile' ended: exit code 3")) << run.all();
  EXPECT_TRUE(run.saw("'steady' stopped cleanly")) << run.all();
  for (int pid : run.child_pids()) EXPECT_FALSE(alive(pid)) << pid;
}

TEST(Launcher, OptionalProcessIsRestartedByPolicy) {
  LaunchRun run("processes:\n" + component("steady") +
                component("flaky",
                          "    required: false\n    restart: on-failure\n    max_restarts: 2\n"
                          "    args: [--set, exit_after_s=0.5, --set, exit_code=1]\n"));
  ASSERT_TRUE(eventually([&] { return run.saw("optional process 'flaky' ended"); },
                         std::chrono::seconds(40)))
      << run.all();
  EXPECT_TRUE(run.saw("restart 1 of 2"));
  EXPECT_TRUE(run.saw("restart 2 of 2"));
  EXPECT_FALSE(run.process->poll().has_value()) << "an optional death must not end the launch";
  run.process->send_signal(SIGINT);
  const auto status = run.process->wait_for(std::chrono::seconds(20));
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(status->success()) << status->describe() << "\n" << run.all();
}

TEST(Launcher, ProcessThatCompletesTheLaunchGivesItsExitCode) {
  LaunchRun run("processes:\n" + component("steady") +
                component("job", "    completes_launch: true\n"
                                 "    args: [--set, exit_after_s=1, --set, exit_code=0]\n"));
  const auto status = run.process->wait_for(std::chrono::seconds(30));
  ASSERT_TRUE(status.has_value()) << run.all();
  EXPECT_TRUE(status->success()) << run.all();
  EXPECT_TRUE(run.saw("'job' completed: exit code 0"));
}

TEST(Launcher, RealtimePriorityRunsTheProcessSchedFifo) {
  LaunchRun run(
      "processes:\n  - name: rt\n    command: /bin/sh\n    args: [-c, \"chrt -p $$\"]\n"
      "    pass_name: false\n    ready: started\n    completes_launch: true\n"
      "    realtime_priority: 20\n");
  const auto status = run.process->wait_for(std::chrono::seconds(30));
  ASSERT_TRUE(status.has_value()) << run.all();
  EXPECT_TRUE(status->success()) << run.all();
  if (run.saw("SCHED_FIFO refused")) {
    // No CAP_SYS_NICE here: the child must say so and still run, with normal scheduling.
    EXPECT_TRUE(run.saw("SCHED_OTHER")) << run.all();
  } else {
    EXPECT_TRUE(run.saw("SCHED_FIFO")) << run.all();
    EXPECT_TRUE(run.saw("priority: 20")) << run.all();
  }
}

TEST(Launcher, MissingProgramFailsAtStart) {
  LaunchRun run("processes:\n  - name: ghost\n    command: no-such-program-xyz\n");
  const auto status = run.process->wait_for(std::chrono::seconds(20));
  ASSERT_TRUE(status.has_value());
  EXPECT_FALSE(status->success());
  EXPECT_TRUE(run.saw("cannot start 'no-such-program-xyz'")) << run.all();
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(Launcher, SummaryShowsTheStepsAndLogsEveryProcessToItsFile) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("launch_logs_" + std::to_string(getpid()));
  std::filesystem::remove_all(dir);
  LaunchRun run("processes:\n" + component("shown") + component("quiet"),
                {"--summary", "--show", "shown", "--log-dir", dir.string()});
  ASSERT_TRUE(eventually([&] { return run.saw("'quiet' ready"); }, std::chrono::seconds(30)))
      << run.all();
  EXPECT_TRUE(run.saw("'shown' ready")) << run.all();
  EXPECT_TRUE(run.saw("[shown] ")) << run.all();
  EXPECT_FALSE(run.saw("[quiet] ")) << "not in --show\n" << run.all();
  EXPECT_FALSE(run.saw("started 'shown' (pid")) << "the launcher's own log goes to its file\n"
                                                << run.all();
  run.process->send_signal(SIGTERM);
  const auto status = run.process->wait_for(std::chrono::seconds(20));
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(status->success()) << status->describe() << "\n" << run.all();
  EXPECT_TRUE(run.saw("stopped: every process ended cleanly")) << run.all();
  for (const char* name : {"shown", "quiet"}) {
    const std::string log = read_file(dir / (std::string(name) + ".log"));
    EXPECT_NE(log.find("starting: "), std::string::npos) << name << ".log:\n" << log;
  }
  const std::string launcher = read_file(dir / "launcher.log");
  EXPECT_NE(launcher.find("started 'quiet' (pid"), std::string::npos) << launcher;
  EXPECT_NE(launcher.find("'quiet' stopped cleanly"), std::string::npos) << launcher;
  std::filesystem::remove_all(dir);
}

TEST(Launcher, ShowRefusesAProcessNotInTheLaunch) {
  LaunchRun run("processes:\n" + component("only"), {"--show", "nobody"});
  const auto status = run.process->wait_for(std::chrono::seconds(20));
  ASSERT_TRUE(status.has_value());
  EXPECT_EQ(status->exited ? status->code : -1, 2) << run.all();
  EXPECT_TRUE(run.saw("--show: no process 'nobody' in the launch")) << run.all();
}


// The exit status of an orphan this test adopted (PR_SET_CHILD_SUBREAPER), once it has ended.
std::optional<ExitStatus> reap_within(int pid, std::chrono::seconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) {
      ExitStatus s;
      s.exited = WIFEXITED(status);
      s.code = s.exited ? WEXITSTATUS(status) : 0;
      s.signal = WIFSIGNALED(status) ? WTERMSIG(status) : 0;
      return s;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return std::nullopt;
}

TEST(Launcher, KilledLauncherStopsItsChildrenCleanlyAndANewOneTakesOver) {
  // The children of the killed launcher become this test's, so their exit codes can be read.
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  const std::string file = "processes:\n" + component("left") + component("right");
  LaunchRun first(file);
  ASSERT_TRUE(eventually([&] { return first.saw("all processes ready"); }, std::chrono::seconds(30)))
      << first.all();
  const auto pids = first.child_pids();
  ASSERT_EQ(pids.size(), 2u);
  first.process->send_signal(SIGKILL);
  ASSERT_TRUE(first.process->wait_for(std::chrono::seconds(5)).has_value());
  LaunchRun second(file);  // at once, while the first one's children are still stopping
  for (int pid : pids) {
    const auto status = reap_within(pid, std::chrono::seconds(15));
    ASSERT_TRUE(status.has_value()) << "pid " << pid << " still runs without its launcher";
    EXPECT_TRUE(status->success()) << "pid " << pid << ": " << status->describe();
  }
  ASSERT_TRUE(eventually([&] { return second.saw("all processes ready"); }, std::chrono::seconds(40)))
      << second.all();
  second.process->send_signal(SIGTERM);
  const auto status = second.process->wait_for(std::chrono::seconds(20));
  ASSERT_TRUE(status.has_value());
  EXPECT_TRUE(status->success()) << status->describe() << "\n" << second.all();
}

TEST(Launcher, RefusesToStartBesideAProcessOfItsCellThatStillRuns) {
  // Started by hand, outside any launcher: nothing will stop it for the new launch.
  ChildProcess stray(ProcessSpec{{vigor::test::bin("vigor_test_component"), "--name", "busy",
                                  "--domain", std::to_string(vigor::test::domain_id())},
                                 {},
                                 [](const std::string&) {},
                                 {}});
  LaunchRun probe("processes:\n" + component("other"));  // waits until `busy` beats
  ASSERT_TRUE(eventually([&] { return probe.saw("all processes ready"); }, std::chrono::seconds(30)))
      << probe.all();
  probe.process->send_signal(SIGTERM);
  probe.process->wait_for(std::chrono::seconds(20));
  LaunchRun run("processes:\n" + component("busy"), {"--takeover-wait", "1"});
  const auto status = run.process->wait_for(std::chrono::seconds(20));
  ASSERT_TRUE(status.has_value()) << run.all();
  EXPECT_EQ(status->exited ? status->code : -1, 1) << run.all();
  EXPECT_TRUE(run.saw("'busy' (pid " + std::to_string(stray.pid()) + ")")) << run.all();
  EXPECT_TRUE(run.saw("Another launch runs this cell")) << run.all();
  EXPECT_FALSE(run.saw("started 'busy'")) << "two of one process must never run\n" << run.all();
  stray.stop();
}
