#pragma once
// Every line a child process writes (stdout and stderr arrive merged), collected on the
// process's reader thread, for the tests' assertions and failure messages.
#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace vigor::test {

struct OutputLines {
  std::mutex mutex;
  std::vector<std::string> lines;

  // For ProcessSpec::on_line.
  std::function<void(const std::string&)> sink() {
    return [this](const std::string& line) {
      std::lock_guard lock(mutex);
      lines.push_back(line);
    };
  }
  std::vector<std::string> get() {
    std::lock_guard lock(mutex);
    return lines;
  }
  std::string dump() {
    std::string all;
    for (const auto& l : get()) all += l + "\n";
    return all;
  }
  bool contains(const std::string& text) { return dump().find(text) != std::string::npos; }
};

}  // namespace vigor::test
