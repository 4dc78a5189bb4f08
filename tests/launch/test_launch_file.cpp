// Launch files: parsing, substitution, and errors that name file, line and key.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "vigor/launch/launch_file.hpp"
#include "vigor/runtime/parameters.hpp"

using vigor::launch::load_launch_file;

namespace {
std::string write_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path.string();
}
std::string error_of(const std::string& name, const std::string& text) {
  try {
    load_launch_file(write_file(name, text), "/opt/bin");
  } catch (const vigor::runtime::ConfigError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(LaunchFile, ParsesProcessesWithDefaultsAndSubstitutions) {
  const auto path = write_file("ok.yaml",
                               "name: cell\ndomain: 7\nprocesses:\n"
                               "  - name: a\n    command: robot_sim\n    args: [--config, \"${LAUNCH_DIR}/a.yaml\"]\n"
                               "  - name: b\n    command: ${BIN_DIR}/b\n    required: false\n"
                               "    restart: on-failure\n    ready: started\n");
  const auto lf = load_launch_file(path, "/opt/bin");
  EXPECT_EQ(lf.name, "cell");
  ASSERT_TRUE(lf.domain_id.has_value());
  EXPECT_EQ(*lf.domain_id, 7);
  ASSERT_EQ(lf.processes.size(), 2u);
  EXPECT_EQ(lf.processes[0].args[1],
            std::filesystem::path(path).parent_path().string() + "/a.yaml");
  EXPECT_TRUE(lf.processes[0].required);
  EXPECT_EQ(lf.processes[0].ready, vigor::launch::Readiness::kHeartbeat);
  EXPECT_EQ(lf.processes[1].command, "/opt/bin/b");
  EXPECT_FALSE(lf.processes[1].required);
  EXPECT_EQ(lf.processes[1].restart, vigor::launch::RestartPolicy::kOnFailure);
}

TEST(LaunchFile, ErrorsNameTheFileLineAndKey) {
  const auto dir = std::filesystem::temp_directory_path().string();
  EXPECT_EQ(error_of("e1.yaml", "processes:\n  - name: a\n    comand: x\n"),
            dir + "/e1.yaml:3: processes[0].comand: unknown key (known: args, command, "
                  "completes_launch, env, max_restarts, name, pass_name, ready, ready_timeout_s, "
                  "realtime_priority, "
                  "required, restart, start_delay_s)");
  EXPECT_EQ(error_of("e2.yaml", "processes:\n  - name: a\n    command: x\n    restart: sometimes\n"),
            dir + "/e2.yaml:4: processes[0].restart: expected never, on-failure or always");
  EXPECT_EQ(error_of("e2b.yaml",
                     "processes:\n  - name: a\n    command: x\n    realtime_priority: 120\n"),
            dir + "/e2b.yaml:4: processes[0].realtime_priority: expected a number in [0, 99]");
  EXPECT_EQ(error_of("e3.yaml", "processes:\n  - command: x\n"),
            dir + "/e3.yaml:2: processes[0].name: missing");
  EXPECT_EQ(error_of("e4.yaml", "processes:\n  - {name: a, command: x}\n  - {name: a, command: y}\n"),
            dir + "/e4.yaml:3: processes[1].name: 'a' used twice");
  EXPECT_EQ(error_of("e5.yaml", "processes: []\n"),
            dir + "/e5.yaml: processes: expected a non-empty list");
  EXPECT_EQ(error_of("e6.yaml", "processes:\n  - {name: a, command: '${NO_SUCH_VAR_X}'}\n"),
            dir + "/e6.yaml:2: processes[0].command: ${NO_SUCH_VAR_X} is not set in the environment");
  EXPECT_EQ(load_launch_file(write_file("d1.yaml",
                                        "processes:\n  - {name: a, command: '${NO_SUCH_VAR_X:-fallback}'}\n"),
                             "/opt/bin")
                .processes[0]
                .command,
            "fallback");
  EXPECT_EQ(error_of("e7.yaml", "domain: 999\nprocesses:\n  - {name: a, command: x}\n"),
            dir + "/e7.yaml:1: domain: expected a number in [0, 232]");
}

// A cell split over two hosts: each host's file alone, and the one-host cell as both included.
TEST(LaunchFile, IncludedFilesComeFirstWithTheirOwnLaunchDir) {
  const auto root = std::filesystem::temp_directory_path() / "vigor_launch_include";
  std::filesystem::create_directories(root / "sub");
  write_file("vigor_launch_include/sub/control.yaml",
             "name: control\nprocesses:\n  - {name: sim, command: x, args: ['${LAUNCH_DIR}']}\n");
  write_file("vigor_launch_include/vision.yaml",
             "name: vision\nenv: {A: '1'}\nprocesses:\n  - {name: cam, command: y}\n");
  const auto cell = write_file("vigor_launch_include/cell.yaml",
                               "name: cell\ninclude: [sub/control.yaml, vision.yaml]\n"
                               "processes:\n  - {name: demo, command: z}\n");
  const auto lf = load_launch_file(cell, "/opt/bin");
  EXPECT_EQ(lf.name, "cell");
  ASSERT_EQ(lf.processes.size(), 3u);
  EXPECT_EQ(lf.processes[0].name, "sim");
  EXPECT_EQ(lf.processes[0].args[0], (root / "sub").string());
  EXPECT_EQ(lf.processes[1].name, "cam");
  EXPECT_EQ(lf.processes[2].name, "demo");
  EXPECT_EQ(lf.env.at("A"), "1");
  const auto only =
      write_file("vigor_launch_include/only.yaml", "include: [sub/control.yaml, vision.yaml]\n");
  EXPECT_EQ(load_launch_file(only, "/opt/bin").processes.size(), 2u);
}

TEST(LaunchFile, IncludeErrorsNameTheIncludingFile) {
  const auto dir = std::filesystem::temp_directory_path().string();
  EXPECT_EQ(error_of("i1.yaml", "include: [no_such.yaml]\n"),
            dir + "/i1.yaml:1: include[0]: '" + dir + "/no_such.yaml' does not exist");
  EXPECT_EQ(error_of("i2.yaml", "include: [i2.yaml]\n"),
            dir + "/i2.yaml:1: include[0]: '" + dir + "/i2.yaml' includes itself");
  write_file("i3a.yaml", "processes:\n  - {name: a, command: x}\n");
  EXPECT_EQ(error_of("i3.yaml", "include: [i3a.yaml]\nprocesses:\n  - {name: a, command: y}\n"),
            dir + "/i3.yaml:3: processes[0].name: 'a' used twice");
  EXPECT_EQ(error_of("i4.yaml", "include: i3a.yaml\n"),
            dir + "/i4.yaml:1: include: expected a list of launch files");
}
