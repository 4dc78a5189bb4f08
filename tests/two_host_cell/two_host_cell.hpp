#pragma once
// The eye-in-hand cell split over the two "hosts" of a TwoHostNetwork, as an integrator deploys
// it: on each host `vigor launch` with the host's shipped profile and launch file
// (deploy/dds/{vision,control}-pc.xml, deploy/{vision,control}-pc.yaml), and a vigor_cell_probe
// that listens and sends operator commands there. Optionally one host's wall clock is off
// (faketime; the monotonic clocks are left alone) or discovery goes through a Fast DDS
// discovery server on the control PC.
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "host_probe.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/test/two_host_network.hpp"

namespace vigor::test {

enum class Host { kVision, kControl };
const char* to_string(Host h);

struct TwoHostCellOptions {
  int domain = 0;
  std::string run_dir;  // logs and the taught target; made if missing
  // A faketime offset for the host's wall clock ("+0.5s", "-0.5s"); "" leaves it true.
  std::map<Host, std::string> clock_offset;
  bool discovery_server = false;  // `fastdds discovery` on the control PC, ROS_DISCOVERY_SERVER
};

class TwoHostCell {
 public:
  TwoHostCell(TwoHostNetwork& net, TwoHostCellOptions options);
  ~TwoHostCell();

  // Starts the host's launcher (and the discovery server first, on the control PC, if asked).
  void start(Host h, const std::vector<std::string>& more_launch_files = {});
  // The launcher's exit, when it ended within `timeout` (a launch completed by an experiment).
  std::optional<runtime::ExitStatus> wait_exit(Host h, std::chrono::milliseconds timeout);
  // SIGTERM to the launcher (its processes stop in order), waiting for it.
  void stop(Host h);
  // SIGKILL to every process the host's launcher started, then to the launcher: a crash of the
  // whole PC's software.
  void kill(Host h);
  // SIGKILL to one process of the host (the launcher restarts it if its policy says so).
  void kill_process(Host h, const std::string& name);
  bool running(Host h);

  HostProbe& probe(Host h);
  std::string launcher_output(Host h) const;
  // When the host's launcher printed the first line at or after `since` that contains `text`
  // (monotonic ns, as it reached this process).
  std::optional<int64_t> line_time(Host h, const std::string& text, int64_t since) const;
  std::vector<std::string> on(Host h, std::vector<std::string> argv) const;
  std::map<std::string, std::string> environment(Host h) const;
  const std::string& profiles(Host h) const;

 private:
  struct Side {
    std::string profiles, launch_file;
    std::unique_ptr<runtime::ChildProcess> launcher;
    std::unique_ptr<HostProbe> probe;
    std::vector<std::pair<int64_t, std::string>> lines;
  };
  Side& side(Host h) { return h == Host::kVision ? vision_ : control_; }
  const Side& side(Host h) const { return h == Host::kVision ? vision_ : control_; }

  TwoHostNetwork& net_;
  TwoHostCellOptions options_;
  mutable std::mutex lines_mutex_;
  Side vision_, control_;
  std::unique_ptr<runtime::ChildProcess> discovery_server_;
};

}  // namespace vigor::test
