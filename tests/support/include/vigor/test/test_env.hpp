#pragma once
// Where a test finds the built programs and the sources, as set by vigor_add_gtest.
#include <chrono>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>
#include <thread>

namespace vigor::test {

inline std::string env_or_throw(const char* name) {
  const char* v = std::getenv(name);
  if (!v || !*v) throw std::runtime_error(std::string(name) + " is not set: run through ctest");
  return v;
}
inline std::string bin_dir() { return env_or_throw("VIGOR_BIN_DIR"); }
inline std::string source_dir() { return env_or_throw("VIGOR_SOURCE_DIR"); }
inline std::string bin(const std::string& program) { return bin_dir() + "/" + program; }
// This test's own DDS domain (unique per ctest entry).
inline int domain_id() { return std::atoi(env_or_throw("VIGOR_DOMAIN_ID").c_str()); }

// Polls `condition` every 10 ms until it holds or `timeout` passes.
inline bool eventually(const std::function<bool()>& condition,
                       std::chrono::milliseconds timeout = std::chrono::seconds(10)) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (condition()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return condition();
}

}  // namespace vigor::test
