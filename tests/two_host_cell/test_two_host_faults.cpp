// The short form of `vigor_experiment two_host_faults` (issue 16), as CI runs it: on the two-host
// cell, a path delaying each way by 150 ms, the link down for 2 s, and the gateway killed
// mid-motion. Each time the arm must stop within the command deadline plus one controller cycle
// (and the status's delivery on the host), never move on a stale command, stay stopped until
// the operator re-arms, and converge after the re-arm; discovery must recover by itself and the
// operator's STOP must arrive. The full run (every fault) is in docs/results.md.
#include <gtest/gtest.h>

#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "vigor/runtime/process.hpp"
#include "vigor/test/test_env.hpp"
#include "vigor/test/two_host_network.hpp"

namespace vigor::test {
namespace {

TEST(TwoHostFaults, EveryFaultStopsTheArmInTimeAndTheCellRecovers) {
  if (const std::string why = TwoHostNetwork::unavailable(); !why.empty()) GTEST_SKIP() << why;
  std::string out, all;
  runtime::ProcessSpec spec;
  spec.argv = {bin("vigor_experiment"), "two_host_faults", "--json", "--set", "short=1"};
  spec.on_line = [&](const std::string& line) {
    all += line + "\n";
    if (!line.empty() && line[0] == '{') out += line + "\n";
  };
  runtime::ChildProcess experiment(std::move(spec));
  const auto exit = experiment.wait_for(std::chrono::minutes(8));
  ASSERT_TRUE(exit.has_value()) << all;
  ASSERT_TRUE(exit->success()) << exit->describe() << "\n" << all;

  std::map<std::string, nlohmann::json> faults;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    const auto j = nlohmann::json::parse(line);
    faults[j.at("fault")] = j;
  }
  ASSERT_EQ(faults.size(), 3u) << out;
  for (const auto& [name, f] : faults) {
    SCOPED_TRACE(name + ": " + f.dump());
    const int runs = f.at("runs");
    EXPECT_EQ(f.at("runs_completed").get<int>(), runs);
    EXPECT_EQ(f.at("stopped_runs").get<int>(), runs);
    // 100 ms deadline + a 4 ms cycle, and the status's delivery to the probe on the same host.
    EXPECT_GE(f.at("stop_onset_max_ms").get<double>(), 0.0);
    EXPECT_LE(f.at("stop_onset_max_ms").get<double>(), 104.0 + 15.0);
    EXPECT_EQ(f.at("moved_on_stale").get<int>(), 0);
    EXPECT_EQ(f.at("stayed_stopped_runs").get<int>(), runs);
    EXPECT_EQ(f.at("at_rest_before_rearm_runs").get<int>(), runs);
    EXPECT_EQ(f.at("operator_stop_delivered").get<int>(), runs);
    EXPECT_GE(f.at("rediscovery_max_s").get<double>(), 0.0);
    EXPECT_TRUE(f.at("converged_after_rearm").get<bool>());
  }
}

}  // namespace
}  // namespace vigor::test
