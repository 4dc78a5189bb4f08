// The systemd units of deploy/systemd (docs/deployment.md, "Two machines"): what systemd itself
// says of them (`systemd-analyze verify`, which prints every unknown key or bad value), and that
// every file of the repository they start ($VIGOR_HOME/...) exists: a renamed profile or launch
// file must not leave a unit pointing at nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

#include "vigor/runtime/process.hpp"
#include "vigor/test/test_env.hpp"

namespace vigor::test {
namespace {

const std::vector<std::string> kUnits = {"vigor-vision.service", "vigor-control.service",
                                         "vigor-discovery.service"};

std::string unit_path(const std::string& unit) { return source_dir() + "/deploy/systemd/" + unit; }

TEST(SystemdUnits, EveryRepositoryFileAUnitStartsExists) {
  // The repository's files (the build folder is wherever the integrator built it).
  const std::regex home_path(R"(\$VIGOR_HOME/(deploy/[A-Za-z0-9_./-]+))");
  std::set<std::string> seen;
  for (const auto& unit : kUnits) {
    std::ifstream in(unit_path(unit));
    ASSERT_TRUE(in) << unit_path(unit);
    for (std::string line; std::getline(in, line);) {
      if (line.rfind("ExecStart=", 0) != 0) continue;
      for (std::sregex_iterator it(line.begin(), line.end(), home_path), end; it != end; ++it) {
        const std::string rel = (*it)[1].str();
        seen.insert(rel);
        EXPECT_TRUE(std::filesystem::exists(source_dir() + "/" + rel)) << unit << ": " << rel;
      }
    }
  }
  // Both hosts' profiles and launch files, and the server's profile.
  EXPECT_EQ(seen.size(), 5u);
  EXPECT_TRUE(std::filesystem::exists(source_dir() + "/deploy/systemd/vigor.env"));
}

TEST(SystemdUnits, SystemdFindsNothingWrongInThem) {
  if (std::system("command -v systemd-analyze > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "no systemd-analyze on this machine";
  }
  for (const auto& unit : kUnits) {
    std::string said;
    runtime::ProcessSpec spec;
    spec.argv = {"systemd-analyze", "verify", unit_path(unit)};
    spec.on_line = [&](const std::string& line) { said += line + "\n"; };
    runtime::ChildProcess verify(std::move(spec));
    const auto status = verify.wait_for(std::chrono::seconds(30));
    ASSERT_TRUE(status.has_value()) << unit;
    EXPECT_TRUE(status->success()) << unit << ": " << status->describe() << "\n" << said;
    // It reports unknown keys and bad values on its output and still exits 0.
    EXPECT_EQ(said, "") << unit;
  }
}

}  // namespace
}  // namespace vigor::test
