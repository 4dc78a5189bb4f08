// Smoke test of vigor_bench_two_host: a short screw case between the two hosts gives a JSON line
// with every field, samples arrive, and the namespaces are gone afterwards. No timing bounds:
// the figures are the benchmark's to report, not the test's to judge on an unknown machine.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "vigor/runtime/process.hpp"
#include "vigor/test/output_lines.hpp"
#include "vigor/test/run_command.hpp"
#include "vigor/test/test_env.hpp"
#include "vigor/test/two_host_network.hpp"

using namespace std::chrono_literals;

namespace {

std::string bench() { return vigor::test::bin("vigor_bench_two_host"); }

TEST(BenchTwoHost, RefusesBadFlagsWithExitCodeTwo) {
  for (const std::vector<std::string>& args : {std::vector<std::string>{"--cases", "screw,nope"},
                                               {"--seconds", "0"},
                                               {"--domain", "300"},
                                               {"--vision-profile", "/nonexistent.xml"},
                                               {"--frobnicate"}}) {
    std::vector<std::string> argv{bench()};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto r = vigor::test::run_command(argv);
    EXPECT_EQ(r.exit_code(), 2) << args.front() << ": " << r.output;
  }
  EXPECT_EQ(vigor::test::run_command({bench(), "--help"}).exit_code(), 0);
}

TEST(BenchTwoHost, ScrewCaseReportsEveryFieldAndLeavesNoNamespace) {
  if (const auto why = vigor::test::TwoHostNetwork::unavailable(); !why.empty())
    GTEST_SKIP() << why;
  vigor::test::OutputLines out;
  vigor::runtime::ProcessSpec spec;
  spec.argv = {bench(),   "--json", "--seconds", "2",
               "--cases", "screw",  "--domain",  std::to_string(vigor::test::domain_id())};
  spec.on_line = out.sink();
  spec.capture_stderr = false;  // its log to ours; stdout is the JSON
  vigor::runtime::ChildProcess child(spec);
  const auto pid = child.pid();
  const auto status = child.wait_for(240s);
  ASSERT_TRUE(status.has_value()) << "still running after 240 s";
  ASSERT_TRUE(status->success()) << status->describe() << "\n" << out.dump();

  const auto lines = out.get();
  ASSERT_EQ(lines.size(), 1u) << out.dump();
  const auto j = nlohmann::json::parse(lines[0]);
  for (const char* field : {"case", "p50_us", "p99_us", "max_us", "sent", "received", "lost",
                            "rate_hz", "payload_bytes", "datagrams_per_sample"}) {
    EXPECT_TRUE(j.contains(field)) << field << " missing in " << lines[0];
  }
  EXPECT_EQ(j.at("case"), "screw");
  const uint64_t sent = j.at("sent"), received = j.at("received"), lost = j.at("lost");
  EXPECT_GT(sent, 0u);
  EXPECT_GT(received, 0u);
  EXPECT_EQ(sent, received + lost);
  EXPECT_TRUE(j.at("p50_us").is_number());
  EXPECT_EQ(j.at("bad_payload"), 0);

  const std::string mine = "vigor-bth-" + std::to_string(pid) + "-";
  std::stringstream ns(vigor::test::run_command({"ip", "netns", "list"}).output);
  for (std::string line; std::getline(ns, line);) {
    EXPECT_NE(line.rfind(mine, 0), 0u) << "left behind: " << line;
  }
}

}  // namespace
