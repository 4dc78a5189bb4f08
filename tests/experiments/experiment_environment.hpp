#pragma once
// What an experiment that runs the cell's programs as processes needs from its environment when
// it is run by hand rather than by ctest: the programs beside this one, a DDS domain of its own.

#include <unistd.h>

#include <cstdlib>
#include <string>

namespace vigor::experiments {

inline void default_process_environment() {
  if (!std::getenv("VIGOR_BIN_DIR")) {
    char self[4096] = {};
    const ssize_t n = ::readlink("/proc/self/exe", self, sizeof self - 1);
    const std::string path(self, n > 0 ? static_cast<size_t>(n) : 0);
    ::setenv("VIGOR_BIN_DIR", path.substr(0, path.find_last_of('/')).c_str(), 1);
  }
  // A domain of its own, so that no other cell on this host can answer.
  if (!std::getenv("VIGOR_DOMAIN_ID")) {
    ::setenv("VIGOR_DOMAIN_ID", std::to_string(100 + ::getpid() % 100).c_str(), 1);
  }
}

}  // namespace vigor::experiments
