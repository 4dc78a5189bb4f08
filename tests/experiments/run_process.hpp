#pragma once
// Runs a shell command line as a separate process (the multi-process tests, STYLE.md §8).

#include <cstdio>
#include <cstdlib>
#include <string>
#include <sys/wait.h>

namespace vigor::experiments {

struct ProcessResult {
  int exit_code = -1;
  std::string output;  // stdout (stderr too when the command redirects it)
};

inline ProcessResult run_process(const std::string& command) {
  ProcessResult result;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return result;
  char buffer[4096];
  while (size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) result.output.append(buffer, n);
  const int status = pclose(pipe);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

inline std::string bin_dir() {
  const char* dir = std::getenv("VIGOR_BIN_DIR");
  return dir ? dir : "build/bin";
}

}  // namespace vigor::experiments
