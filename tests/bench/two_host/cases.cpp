#include "cases.hpp"

namespace vigor::bench::two_host {

const std::vector<CaseSpec>& all_cases() {
  static const std::vector<CaseSpec> cases = {
      {"screw", Payload::kVelocityScrew, 100, 0, 0, 0},
      {"image_640x480", Payload::kImage, 100, 640, 480, 0},
      {"image_640x480_loss10", Payload::kImage, 100, 640, 480, 10},
  };
  return cases;
}

const CaseSpec* find_case(const std::string& name) {
  for (const auto& c : all_cases()) {
    if (c.name == name) return &c;
  }
  return nullptr;
}

std::string case_names() {
  std::string out;
  for (const auto& c : all_cases()) out += (out.empty() ? "" : ", ") + c.name;
  return out;
}

}  // namespace vigor::bench::two_host
