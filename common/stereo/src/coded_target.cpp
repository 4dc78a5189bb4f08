#include "vigor/stereo/coded_target.hpp"

#include <algorithm>
#include <bit>
#include <stdexcept>
#include <string>

namespace vigor::stereo {

using coded_target::kSectors;

TargetCode rotate_code(TargetCode code, int steps) {
  const int s = ((steps % kSectors) + kSectors) % kSectors;
  const unsigned c = code;
  return static_cast<TargetCode>(((c >> s) | (c << (kSectors - s))) & 0xFFu);
}

TargetCode canonical_code(TargetCode code) {
  TargetCode best = code;
  for (int s = 1; s < kSectors; ++s) best = std::min(best, rotate_code(code, s));
  return best;
}

bool is_aperiodic(TargetCode code) {
  for (int s = 1; s < kSectors; ++s) {
    if (rotate_code(code, s) == code) return false;
  }
  return true;
}

const std::vector<TargetCode>& valid_codes() {
  static const std::vector<TargetCode> codes = [] {
    std::vector<TargetCode> out;
    for (unsigned c = 0; c < 256; ++c) {
      const auto code = static_cast<TargetCode>(c);
      const int bright = std::popcount(c);
      if (bright < coded_target::kMinBright || bright > coded_target::kMaxBright) continue;
      if (canonical_code(code) != code || !is_aperiodic(code)) continue;
      out.push_back(code);  // ascending, since c is
    }
    return out;
  }();
  return codes;
}

std::optional<int> code_id(TargetCode code) {
  const auto& codes = valid_codes();
  const auto it = std::lower_bound(codes.begin(), codes.end(), canonical_code(code));
  if (it == codes.end() || *it != canonical_code(code)) return std::nullopt;
  return static_cast<int>(it - codes.begin());
}

TargetCode code_of(int id) {
  const auto& codes = valid_codes();
  if (id < 0 || id >= static_cast<int>(codes.size())) {
    throw std::out_of_range("coded target id " + std::to_string(id) + ": valid ids are 0.." +
                            std::to_string(codes.size() - 1));
  }
  return codes[static_cast<std::size_t>(id)];
}

}  // namespace vigor::stereo
