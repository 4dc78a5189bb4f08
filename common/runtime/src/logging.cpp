#include "vigor/runtime/logging.hpp"

#include <spdlog/async.h>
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

void log_without_blocking() {
  const auto current = spdlog::default_logger();
  spdlog::init_thread_pool(8192, 1);
  auto logger = std::make_shared<spdlog::async_logger>(
      current->name(), current->sinks().begin(), current->sinks().end(), spdlog::thread_pool(),
      spdlog::async_overflow_policy::overrun_oldest);
  logger->set_pattern(kLogPattern);
  logger->set_level(current->level());
  spdlog::set_default_logger(logger);
}

}  // namespace vigor::runtime
