// Parameters: defaults, file loading, overrides, and errors that name file, line and key.
#include <gtest/gtest.h>

#include <fstream>

#include "vigor/runtime/parameters.hpp"

using vigor::runtime::ConfigError;
using vigor::runtime::Parameters;

namespace {
struct Sample {
  double rate = 0;
  int retries = 0;
  bool enabled = false;
  std::string mode;
  std::vector<double> offset;
  double port_timeout = 0;
  void declare(Parameters& p) {
    p.declare("rate_hz", rate, 25.0, "Frame rate", {1.0, 100.0});
    p.declare("retries", retries, 3, "Reconnect attempts", {0, 10});
    p.declare("enabled", enabled, true, "Whether it runs");
    p.declare("mode", mode, "auto", "Operating mode", {"auto", "manual"});
    p.declare("offset", offset, {0, 0, 0}, "Offset (m)", 3);
    p.declare("link.timeout_s", port_timeout, 1.5, "Link timeout", {0.0, std::nullopt});
  }
};

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Parameters, DefaultsApplyAtDeclaration) {
  Parameters p("test");
  Sample s;
  s.declare(p);
  EXPECT_EQ(s.rate, 25.0);
  EXPECT_EQ(s.retries, 3);
  EXPECT_TRUE(s.enabled);
  EXPECT_EQ(s.mode, "auto");
  EXPECT_EQ(s.offset.size(), 3u);
  EXPECT_EQ(s.port_timeout, 1.5);
}

TEST(Parameters, LoadsNestedYamlAndOverrides) {
  Parameters p("test");
  Sample s;
  s.declare(p);
  p.load_string("rate_hz: 50\nmode: manual\nlink:\n  timeout_s: 0.25\noffset: [1, 2, 3]\n", "x.yaml");
  p.set_override("retries=7");
  EXPECT_EQ(s.rate, 50.0);
  EXPECT_EQ(s.mode, "manual");
  EXPECT_EQ(s.port_timeout, 0.25);
  EXPECT_EQ(s.offset, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(s.retries, 7);
}

TEST(Parameters, ErrorsNameFileLineKeyAndExpectation) {
  Parameters p("test");
  Sample s;
  s.declare(p);
  EXPECT_EQ(error_of([&] { p.load_string("enabled: true\nrate_hz: 500\n", "cell.yaml"); }),
            "cell.yaml:2: rate_hz: expected a number in [1, 100], got '500'");
  EXPECT_EQ(error_of([&] { p.load_string("rate_hz: fast\n", "cell.yaml"); }),
            "cell.yaml:1: rate_hz: expected a number in [1, 100], got 'fast'");
  EXPECT_EQ(error_of([&] { p.load_string("retries: 2.5\n", "a.yaml"); }),
            "a.yaml:1: retries: expected an integer in [0, 10], got '2.5'");
  EXPECT_EQ(error_of([&] { p.load_string("mode: turbo\n", "a.yaml"); }),
            "a.yaml:1: mode: expected one of 'auto' 'manual', got 'turbo'");
  EXPECT_EQ(error_of([&] { p.load_string("offset: [1, 2]\n", "a.yaml"); }),
            "a.yaml:1: offset: expected a list of 3 numbers, got a map or list");
  EXPECT_EQ(error_of([&] { p.load_string("rate_hz: .nan\n", "a.yaml"); }),
            "a.yaml:1: rate_hz: expected a number in [1, 100], got '.nan'");
  EXPECT_EQ(error_of([&] { p.load_string("enabled: yes please\n", "a.yaml"); }),
            "a.yaml:1: enabled: expected true or false, got 'yes please'");
}

TEST(Parameters, UnknownKeysAreErrors) {
  Parameters p("test");
  Sample s;
  s.declare(p);
  const auto e = error_of([&] { p.load_string("rate_hz: 30\nlink:\n  timeout: 2\n", "c.yaml"); });
  EXPECT_EQ(e, "c.yaml:3: link.timeout: unknown key for test (print the known keys with "
               "--print-config)");
  EXPECT_FALSE(error_of([&] { p.set_override("nope=1"); }).empty());
  EXPECT_FALSE(error_of([&] { p.set_override("rate_hz"); }).empty());
}

TEST(Parameters, BadYamlAndMissingFileAreReported) {
  Parameters p("test");
  Sample s;
  s.declare(p);
  EXPECT_EQ(error_of([&] { p.load_file("/nonexistent/x.yaml"); }),
            "/nonexistent/x.yaml: cannot open the config file");
  const auto e = error_of([&] { p.load_string("rate_hz: [1,\n", "bad.yaml"); });
  EXPECT_NE(e.find("bad.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("not valid YAML"), std::string::npos) << e;
}

TEST(Parameters, DocumentedDefaultsReloadToTheSameValues) {
  Parameters p("test");
  Sample s;
  s.declare(p);
  const std::string yaml = p.defaults_as_yaml();
  EXPECT_NE(yaml.find("# Frame rate (a number in [1, 100])"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("link:\n  # Link timeout"), std::string::npos) << yaml;
  Parameters q("test");
  Sample t;
  t.declare(q);
  t.rate = 0;
  q.load_string(yaml, "defaults.yaml");
  EXPECT_EQ(t.rate, 25.0);
  EXPECT_EQ(t.mode, "auto");
}
