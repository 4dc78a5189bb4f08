#include "cases.hpp"

#include <stdexcept>

namespace vigor::bench {

std::string CaseSpec::type_name() const {
  switch (payload) {
    case Payload::kVelocityScrew:
      return "VelocityScrew";
    case Payload::kImageFrame:
      return "ImageFrame";
    case Payload::kImage:
      return "Image";
  }
  return "unknown";
}

std::vector<CaseSpec> all_cases() {
  // 100 Hz: the servo loop and a VGA camera; 25 Hz: what a 5 MP GigE camera delivers.
  return {
      {"velocity_screw", Payload::kVelocityScrew, 0, 0, 100.0, "shm"},
      {"image_frame_640x480_mono8", Payload::kImageFrame, 640, 480, 100.0, "data_sharing_loan"},
      {"image_640x480_mono8", Payload::kImage, 640, 480, 100.0, "shm"},
      {"image_frame_2448x2048_mono8", Payload::kImageFrame, 2448, 2048, 25.0,
       "data_sharing_loan"},
      {"image_2448x2048_mono8", Payload::kImage, 2448, 2048, 25.0, "shm"},
  };
}

const CaseSpec& find_case(const std::string& name) {
  static const std::vector<CaseSpec> cases = all_cases();
  std::string known;
  for (const auto& c : cases) {
    if (c.name == name) return c;
    known += (known.empty() ? "" : ", ") + c.name;
  }
  throw std::invalid_argument("unknown benchmark case '" + name + "': expected one of " + known);
}

}  // namespace vigor::bench
