#include "fake_camera_process.hpp"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <stdexcept>
#include <thread>

namespace vigor::camera_gige::testing {

namespace {

std::string find_program() {
  if (const char* chosen = std::getenv("VIGOR_FAKE_GV_CAMERA"); chosen && *chosen) return chosen;
  for (const char* dir : {"/usr/bin", "/usr/local/bin"}) {
    const std::string path = std::string(dir) + "/arv-fake-gv-camera-0.8";
    if (access(path.c_str(), X_OK) == 0) return path;
  }
  throw std::runtime_error(
      "arv-fake-gv-camera-0.8 not found: install the Debian package aravis-tools (or set "
      "VIGOR_FAKE_GV_CAMERA to a compatible program taking -i ADDRESS -s SERIAL -r LOSS)");
}

}  // namespace

bool gvcp_port_in_use() {
  // /proc/net/udp lists local addresses as hex "0100007F:0F74" for 127.0.0.1:3956.
  std::ifstream in("/proc/net/udp");
  std::string line;
  while (std::getline(in, line)) {
    if (line.find(" 0100007F:0F74 ") != std::string::npos) return true;
  }
  return false;
}

std::string bin_path(const std::string& program) {
  const char* dir = std::getenv("VIGOR_BIN_DIR");
  return std::string(dir != nullptr ? dir : ".") + "/" + program;
}

FakeCameraProcess::FakeCameraProcess(FakeCameraOptions options)
    : program_(options.program.empty() ? find_program() : options.program) {
  if (gvcp_port_in_use()) {
    throw std::runtime_error(
        "UDP 127.0.0.1:3956 (GVCP) is already in use by another process: another fake camera "
        "or gige_sim is running");
  }
  runtime::ProcessSpec spec;
  spec.argv = {program_, "-i", kAddress, "-s", options.serial};
  if (options.packet_loss_per_thousand > 0.0) {
    spec.argv.push_back("-r");
    spec.argv.push_back(std::to_string(options.packet_loss_per_thousand));
  }
  spec.argv.insert(spec.argv.end(), options.extra_args.begin(), options.extra_args.end());
  spec.on_line = output_->sink();
  process_ = std::make_unique<runtime::ChildProcess>(std::move(spec));

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < deadline) {
    if (const auto status = process_->poll()) {
      process_.reset();
      throw std::runtime_error(program_ + " exited at start (" + status->describe() +
                               "): " + output_->dump());
    }
    if (gvcp_port_in_use()) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill();
  throw std::runtime_error(program_ +
                           " did not bind 127.0.0.1:3956 within 10 s: " + output_->dump());
}

FakeCameraProcess::~FakeCameraProcess() {
  if (process_) process_->stop(std::chrono::seconds(2));
}

void FakeCameraProcess::kill() {
  if (!process_) return;
  process_->send_signal(SIGKILL);
  process_->wait_for(std::chrono::seconds(5));
  process_.reset();
}

}  // namespace vigor::camera_gige::testing
