#pragma once
// A program run to its end as a child process (runtime::ChildProcess), for the tests that judge a
// command by what it printed and how it ended. run_shell() is the same through `sh -c`, for
// command lines with redirections; like popen() it collects stdout only, stderr passing through
// to the test's own unless the line redirects it (`2>&1`).
#include <signal.h>

#include <chrono>
#include <map>
#include <string>
#include <vector>

#include "vigor/runtime/process.hpp"
#include "vigor/test/output_lines.hpp"

namespace vigor::test {

struct CommandResult {
  runtime::ExitStatus status;
  bool timed_out = false;  // killed (SIGKILL) when the timeout passed
  std::string output;      // its lines, each ended by '\n'
  // The exit code, -1 when the program did not exit by itself.
  int exit_code() const { return !timed_out && status.exited ? status.code : -1; }
};

struct RunOptions {
  std::chrono::milliseconds timeout = std::chrono::minutes(10);
  std::map<std::string, std::string> env;  // added to the test's environment
  std::string working_directory;
  bool capture_stderr = true;  // false: stderr passes through to the test's
};

inline CommandResult run_command(std::vector<std::string> argv, const RunOptions& options = {}) {
  OutputLines lines;
  runtime::ProcessSpec spec;
  spec.argv = std::move(argv);
  spec.env = options.env;
  spec.on_line = lines.sink();
  spec.working_directory = options.working_directory;
  spec.capture_stderr = options.capture_stderr;
  CommandResult result;
  runtime::ChildProcess child(std::move(spec));
  if (auto status = child.wait_for(options.timeout)) {
    result.status = *status;
  } else {
    result.timed_out = true;
    child.send_signal(SIGKILL);
    result.status = child.wait_for(std::chrono::seconds(5)).value_or(runtime::ExitStatus{});
  }
  result.output = lines.dump();
  return result;
}

inline CommandResult run_shell(const std::string& command_line, RunOptions options = {}) {
  options.capture_stderr = false;
  return run_command({"/bin/sh", "-c", command_line}, options);
}

}  // namespace vigor::test
