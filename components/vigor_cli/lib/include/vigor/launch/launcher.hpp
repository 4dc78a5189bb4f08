#pragma once
#include <string>

#include "vigor/launch/launch_file.hpp"

namespace vigor::launch {

struct LaunchOptions {
  std::string bin_dir;       // where programs named without a path are looked up first
  int domain_id = -1;        // overrides the file's domain; -1: file, else $VIGOR_DOMAIN_ID, else 0
  std::string dds_profiles;  // passed to every process as VIGOR_DDS_PROFILES when set
};

// Starts the processes in file order, each after the previous one is ready; prefixes every
// output line with the process name; restarts by policy; stops everything (reverse order,
// SIGTERM then SIGKILL) on SIGINT/SIGTERM, when a required process dies, or when the process
// that completes the launch ends. Returns the launch's exit code: 0 when every process stopped
// cleanly (or the completing process succeeded), otherwise non-zero.
int run_launch(const LaunchFile& file, const LaunchOptions& options);

}  // namespace vigor::launch
