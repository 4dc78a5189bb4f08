#pragma once
#include <set>
#include <string>

#include "vigor/launch/launch_file.hpp"

namespace vigor::launch {

struct LaunchOptions {
  std::string bin_dir;       // where programs named without a path are looked up first
  int domain_id = -1;        // overrides the file's domain; -1: file, else $VIGOR_DOMAIN_ID, else 0
  std::string dds_profiles;  // passed to every process as VIGOR_DDS_PROFILES when set
  // Non-empty: every line a process writes also goes to LOG_DIR/NAME.log (appended across
  // restarts), so that a short terminal output loses nothing.
  std::string log_dir;
  // Non-empty: only these processes' lines are printed (log_dir still gets every line).
  std::set<std::string> shown;
  // The launch's progress as one line per step (each process ready, the end) on stderr. The
  // launcher's own log then shows only warnings and errors there (all of it in log_dir).
  bool summary = false;
  // >= 0: every process's max_restarts (a soak or a crash-recovery experiment); -1: the file's.
  int max_restarts = -1;
  // Processes of this file that already beat on the domain (another launch, or the children of
  // a launcher that was killed, stopping) are waited for this long before the launch refuses.
  double takeover_wait_s = 10;
};

// Listens 1.5 s for processes of this file already running on the domain (waits for them to end,
// see takeover_wait_s), then starts the processes in file order, each after the previous one is ready; prints every
// output line (of the shown processes) with the process name as prefix; restarts by policy;
// stops everything (reverse order, SIGTERM then SIGKILL) on SIGINT/SIGTERM, when a required
// process dies, or when the process that completes the launch ends. Returns the launch's exit
// code: 0 when every process stopped cleanly (or the completing process succeeded), otherwise
// non-zero.
int run_launch(const LaunchFile& file, const LaunchOptions& options);

}  // namespace vigor::launch
