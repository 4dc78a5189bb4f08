#pragma once
#include <string>

namespace vigor::runtime {

// Every program's log line: "2026-12-13 02:24:00.123 info  [name] text".
inline constexpr const char* kLogPattern = "%Y-%m-%d %H:%M:%S.%e %^%-5l%$ [%n] %v";

// Levels: trace, debug, info, warn, error, critical, off. Throws std::invalid_argument otherwise.
void setup_logging(const std::string& program, const std::string& level);

}  // namespace vigor::runtime
