#pragma once
// Runs a shell command line as a separate process (the multi-process tests).

#include <cstdlib>
#include <string>

#include "vigor/test/run_command.hpp"

namespace vigor::experiments {

struct ProcessResult {
  int exit_code = -1;
  std::string output;  // stdout (stderr too when the command redirects it)
};

inline ProcessResult run_process(const std::string& command) {
  const test::CommandResult run = test::run_shell(command);
  return {run.exit_code(), run.output};
}

inline std::string bin_dir() {
  const char* dir = std::getenv("VIGOR_BIN_DIR");
  return dir ? dir : "build/bin";
}

}  // namespace vigor::experiments
