#pragma once
#include <string>

namespace vigor::runtime {

// Every program's log line: "2026-12-13 02:24:00.123 info  [name] text".
inline constexpr const char* kLogPattern = "%Y-%m-%d %H:%M:%S.%e %^%-5l%$ [%n] %v";

// Levels: trace, debug, info, warn, error, critical, off. Throws std::invalid_argument otherwise.
void setup_logging(const std::string& program, const std::string& level);

// Swaps the default logger for one that formats on the caller's thread and writes from a thread
// of its own, dropping the oldest lines when it falls 8192 lines behind: a real-time thread that
// logs (a latched stop) never waits on a slow reader of stderr, such as the launcher's pipe.
// Lines still queued are written by spdlog::shutdown(), which run_component calls at its end.
void log_without_blocking();

}  // namespace vigor::runtime
