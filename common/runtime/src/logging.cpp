#include "vigor/runtime/logging.hpp"

#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <stdexcept>

namespace vigor::runtime {

void setup_logging(const std::string& program, const std::string& level) {
  const auto parsed = spdlog::level::from_str(level);
  if (parsed == spdlog::level::off && level != "off") {
    throw std::invalid_argument("--log-level: expected trace, debug, info, warn, error, critical "
                                "or off, got '" + level + "'");
  }
  // Logs go to stderr so that stdout stays for data (topic echo, JSON results).
  auto logger = spdlog::stderr_color_mt(program);
  logger->set_pattern(kLogPattern);
  logger->set_level(parsed);
  spdlog::set_default_logger(logger);
}

}  // namespace vigor::runtime
