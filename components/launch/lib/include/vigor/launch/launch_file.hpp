#pragma once
// A launch file: the processes of a cell, their arguments, environment, start order, readiness
// and restart policy. Format documented in docs/launch.md; errors name the file, line and key.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace vigor::launch {

enum class RestartPolicy { kNever, kOnFailure, kAlways };
enum class Readiness {
  kHeartbeat,  // ready when its first Health sample (name == process name) arrives
  kStarted,    // ready as soon as it runs (programs that are not components)
};

struct ProcessEntry {
  std::string name;
  std::string command;  // a program in the launcher's bin folder, or a path, or a name in PATH
  std::vector<std::string> args;
  std::map<std::string, std::string> env;
  bool required = true;         // its death stops the whole launch with a failure
  bool completes_launch = false;  // its exit ends the launch with its exit code
  bool pass_name = true;        // append `--name <name>` (components take it)
  RestartPolicy restart = RestartPolicy::kNever;
  int max_restarts = 3;
  Readiness ready = Readiness::kHeartbeat;
  double ready_timeout_s = 20;
  double start_delay_s = 0;     // wait this long before starting it
  int realtime_priority = 0;    // > 0: SCHED_FIFO at this priority (runtime::ProcessSpec)
  int line = 0;                 // where it was declared, for messages
};

struct LaunchFile {
  std::string path;
  std::string name;
  std::optional<int> domain_id;
  std::map<std::string, std::string> env;  // for every process
  std::vector<ProcessEntry> processes;
};

// Parses and validates. ${LAUNCH_DIR} (folder of the file), ${BIN_DIR} (the launcher's bin
// folder) and ${VAR} (environment) are substituted in commands, args and env values.
LaunchFile load_launch_file(const std::string& path, const std::string& bin_dir);

// Appends `more`'s processes (and environment) to `into`: a cell file plus an experiment file.
// Throws ConfigError if a process name is used in both, or the domains differ.
void append(LaunchFile& into, const LaunchFile& more);

}  // namespace vigor::launch
