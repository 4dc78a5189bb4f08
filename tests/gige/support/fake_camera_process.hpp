#pragma once
// Starts a GigE Vision fake camera as a child process on 127.0.0.1 for a test: Aravis' stock
// arv-fake-gv-camera-0.8 (package aravis-tools), or the program named by $VIGOR_FAKE_GV_CAMERA.
// GVCP's port 3956 is fixed, so one fake camera per address: the tests using this run serially.

#include <memory>
#include <string>
#include <vector>

#include "vigor/runtime/process.hpp"
#include "vigor/test/output_lines.hpp"

namespace vigor::camera_gige::testing {

struct FakeCameraOptions {
  std::string serial = "VIGORTEST";
  double packet_loss_per_thousand = 0.0;
  // Another program taking the same -i/-s/-r flags (gige_sim); empty: the stock one.
  std::string program;
  std::vector<std::string> extra_args;
};

inline FakeCameraOptions fake_camera(std::string serial, double packet_loss_per_thousand = 0.0) {
  FakeCameraOptions o;
  o.serial = std::move(serial);
  o.packet_loss_per_thousand = packet_loss_per_thousand;
  return o;
}

class FakeCameraProcess {
 public:
  // Starts the camera and waits until its GVCP socket is bound; throws std::runtime_error with
  // the program's output if it does not come up, or if another process already holds the port.
  explicit FakeCameraProcess(FakeCameraOptions options = {});
  ~FakeCameraProcess();
  FakeCameraProcess(const FakeCameraProcess&) = delete;
  FakeCameraProcess& operator=(const FakeCameraProcess&) = delete;

  // SIGKILL, as a crash or a pulled cable would leave it: no goodbye on the control channel.
  void kill();
  bool running() const { return process_ != nullptr; }
  const std::string& program() const { return program_; }

  static constexpr const char* kAddress = "127.0.0.1";

 private:
  std::string program_;
  std::unique_ptr<vigor::test::OutputLines> output_ = std::make_unique<vigor::test::OutputLines>();
  std::unique_ptr<runtime::ChildProcess> process_;
};

// True while some process has UDP 127.0.0.1:3956 bound.
bool gvcp_port_in_use();
// Path of a program in $VIGOR_BIN_DIR (build/bin).
std::string bin_path(const std::string& program);

}  // namespace vigor::camera_gige::testing
