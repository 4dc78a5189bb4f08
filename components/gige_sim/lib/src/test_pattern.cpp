#include "vigor/gige_sim/test_pattern.hpp"

namespace vigor::gige_sim {

void fill_diagonal_ramp(std::uint64_t frame_index, std::uint8_t* data, int width, int height,
                        std::size_t stride) {
  const auto shift = static_cast<int>(frame_index % 255);
  for (int y = 0; y < height; ++y) {
    std::uint8_t* row = data + static_cast<std::size_t>(y) * stride;
    int value = (y + shift) % 255;
    for (int x = 0; x < width; ++x) {
      row[x] = static_cast<std::uint8_t>(value);
      if (++value == 255) value = 0;
    }
  }
}

std::optional<int> match_diagonal_ramp(const std::uint8_t* data, int width, int height,
                                       std::size_t stride, std::string* mismatch) {
  if (width <= 0 || height <= 0 || data[0] == 255) {
    if (mismatch) *mismatch = "empty frame or pixel (0,0) = 255, which the ramp never takes";
    return std::nullopt;
  }
  const int shift = data[0];
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = data + static_cast<std::size_t>(y) * stride;
    int expected = (y + shift) % 255;
    for (int x = 0; x < width; ++x) {
      if (row[x] != expected) {
        if (mismatch) {
          *mismatch = "pixel (" + std::to_string(x) + "," + std::to_string(y) +
                      ") = " + std::to_string(row[x]) + ", expected " + std::to_string(expected) +
                      " for shift " + std::to_string(shift);
        }
        return std::nullopt;
      }
      if (++expected == 255) expected = 0;
    }
  }
  return shift;
}

}  // namespace vigor::gige_sim
