#include "fake_camera_process.hpp"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <vector>

namespace vigor::gige::testing {

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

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
  char log_template[] = "/tmp/vigor-fake-gv-camera-XXXXXX";
  const int log_fd = mkstemp(log_template);
  if (log_fd < 0) throw std::runtime_error("cannot create a log file in /tmp");
  log_path_ = log_template;

  std::vector<std::string> args = {program_, "-i", kAddress, "-s", options.serial};
  if (options.packet_loss_per_thousand > 0.0) {
    args.push_back("-r");
    args.push_back(std::to_string(options.packet_loss_per_thousand));
  }
  args.insert(args.end(), options.extra_args.begin(), options.extra_args.end());
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    dup2(log_fd, STDOUT_FILENO);
    dup2(log_fd, STDERR_FILENO);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  close(log_fd);

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (std::chrono::steady_clock::now() < deadline) {
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      throw std::runtime_error(program_ + " exited at start (status " + std::to_string(status) +
                               "): " + read_file(log_path_));
    }
    if (gvcp_port_in_use()) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  kill();
  throw std::runtime_error(program_ +
                           " did not bind 127.0.0.1:3956 within 10 s: " + read_file(log_path_));
}

FakeCameraProcess::~FakeCameraProcess() {
  if (pid_ > 0) {
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 100; ++i) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        pid_ = -1;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    kill();
  }
  if (!log_path_.empty()) unlink(log_path_.c_str());
}

void FakeCameraProcess::kill() {
  if (pid_ <= 0) return;
  ::kill(pid_, SIGKILL);
  int status = 0;
  waitpid(pid_, &status, 0);
  pid_ = -1;
}

}  // namespace vigor::gige::testing
