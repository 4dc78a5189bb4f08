#pragma once
// Recognises the warning and error lines a process prints: Fast DDS 2.9's log
// ("<date> <time> [RTPS_TRANSPORT_SHM Error] Failed init_port ... -> Function init_port", warnings
// and errors on stderr) and spdlog's, in its default pattern ("[warning]") and in the runtime's
// ("<date> <time> warning [name] ...").
#include <regex>
#include <string>
#include <vector>

namespace vigor::test {

inline bool is_warning_line(const std::string& line) {
  static const std::regex fastdds(R"(\[[A-Z][A-Z0-9_]* (Warning|Error)\])");
  static const std::regex spdlog_default(R"(\[(warning|error|critical)\])");
  static const std::regex spdlog_runtime(R"(^\S+ \S+ (warning|error|critical)\s+\[)");
  return std::regex_search(line, fastdds) || std::regex_search(line, spdlog_default) ||
         std::regex_search(line, spdlog_runtime);
}

inline std::vector<std::string> warning_lines(const std::vector<std::string>& lines) {
  std::vector<std::string> found;
  for (const auto& l : lines) {
    if (is_warning_line(l)) found.push_back(l);
  }
  return found;
}

inline std::string joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += "  " + l + "\n";
  return out;
}

}  // namespace vigor::test
