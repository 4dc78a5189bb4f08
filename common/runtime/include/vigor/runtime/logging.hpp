#pragma once
#include <string>

namespace vigor::runtime {

// Levels: trace, debug, info, warn, error, critical, off. Throws std::invalid_argument otherwise.
void setup_logging(const std::string& program, const std::string& level);

}  // namespace vigor::runtime
