#pragma once
// A configuration from which no trustworthy answer can be computed (too few points, points near
// one plane or one line, a degenerate basis, a goal too uncertain): refused with the reason, never
// turned into a result.
#include <stdexcept>
#include <string>

namespace vigor::projective {

class Refusal : public std::runtime_error {
 public:
  explicit Refusal(const std::string& why) : std::runtime_error(why) {}
};

}  // namespace vigor::projective
