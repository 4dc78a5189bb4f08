// vigor_camera_probe as an integrator runs it: exit codes and what it prints.

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "fake_camera_process.hpp"
#include "vigor/test/run_command.hpp"

namespace {

using vigor::camera_gige::testing::bin_path;
using vigor::camera_gige::testing::fake_camera;
using vigor::camera_gige::testing::FakeCameraProcess;

struct Run {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// stdout is collected by run_shell, stderr goes to a file: the tests tell the two apart.
Run probe(const std::string& args) {
  const std::string err = testing::TempDir() + "vigor_probe_" + std::to_string(getpid()) + ".err";
  const vigor::test::CommandResult run =
      vigor::test::run_shell(bin_path("vigor_camera_probe") + " " + args + " 2>" + err);
  Run r;
  r.exit_code = run.exit_code();
  r.out = run.output;
  r.err = slurp(err);
  std::remove(err.c_str());
  return r;
}

TEST(CameraProbe, HelpDescribesTheTool) {
  const auto r = probe("--help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--device"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--frames"), std::string::npos) << r.out;
}

TEST(CameraProbe, UnknownDeviceFailsNamingIt) {
  const auto r = probe("--device no-such-camera-7 -n 5");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("no-such-camera-7"), std::string::npos) << r.err;
}

TEST(CameraProbe, CapturesAndReportsAsJson) {
  FakeCameraProcess fake(fake_camera("VIGORPROBE"));
  const auto r = probe("--device VIGORPROBE -n 10 --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto result = nlohmann::json::parse(r.out);
  EXPECT_EQ(result["frames"], 10);
  EXPECT_EQ(result["failed_frames"], 0);
  EXPECT_GT(result["fps"].get<double>(), 0.0);
  EXPECT_GT(result["MBps"].get<double>(), 0.0);
  EXPECT_EQ(result["encoding"], "mono8");
}

TEST(CameraProbe, PrintsFeaturesAndRejectsAnUnknownOne) {
  FakeCameraProcess fake(fake_camera("VIGORPROBE"));
  const auto listed = probe("--device 127.0.0.1 --features -n 0");
  ASSERT_EQ(listed.exit_code, 0) << listed.err;
  EXPECT_NE(listed.out.find("PixelFormat [RW] = Mono8"), std::string::npos) << listed.out;

  const auto bad = probe("--device 127.0.0.1 -F NoSuchFeature=3 -n 1");
  EXPECT_EQ(bad.exit_code, 1);
  EXPECT_NE(bad.err.find("'NoSuchFeature' = '3'"), std::string::npos) << bad.err;

  const auto out_of_range = probe("--device 127.0.0.1 --width 99999 -n 1");
  EXPECT_EQ(out_of_range.exit_code, 1);
  EXPECT_NE(out_of_range.err.find("'Width' = '99999'"), std::string::npos) << out_of_range.err;
}

}  // namespace
