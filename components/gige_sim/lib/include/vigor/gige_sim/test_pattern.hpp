#pragma once
// The test pattern of Aravis' stock fake camera (arv-fake-gv-camera): a Mono8 diagonal ramp
// value(x, y) = (x + y + frame_id) mod 255 that shifts by one grey level per frame (at gain 0 and
// the default 10 ms exposure, where its brightness scale is 1).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

namespace vigor::gige_sim {

void fill_diagonal_ramp(std::uint64_t frame_index, std::uint8_t* data, int width, int height,
                        std::size_t stride);

// The shift s in [0, 255) such that every pixel equals (x + y + s) mod 255, or nullopt if any
// pixel breaks the ramp. `mismatch`, when given, receives where and what was wrong.
std::optional<int> match_diagonal_ramp(const std::uint8_t* data, int width, int height,
                                       std::size_t stride, std::string* mismatch = nullptr);

}  // namespace vigor::gige_sim
