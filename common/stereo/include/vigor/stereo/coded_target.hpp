#pragma once
// Ring-coded targets, as photogrammetry sticks them to a workpiece: what one looks like and which
// codes are identities. Shared by the layout file (target_layout.hpp), the detector
// (target_detector.hpp) and the simulator that draws them (sim_camera::RigView).
//
//   Seen from the front, radii in units of r (the centre disk's radius, the layout's `radius`):
//     0   .. 1     bright centre disk   its centre is the target's image point
//     1   .. 2     dark gap             keeps the disk's edge clear of the code
//     2   .. 3     code ring            8 sectors of 45 deg; sector k bright iff bit k is 1
//     3   .. 3.5   dark backing         keeps the code clear of whatever the target is stuck on
//   Sector k spans [45 k, 45 (k + 1)) deg counter-clockwise about the outward normal from the
//   target's own reference direction. No image shows that direction (a circle seen through a
//   camera gives the affine map from the target to the image only up to a rotation), so a code is
//   read cyclically and known by its minimal rotation: canonical_code().
//
// The valid codes: the 8-sector codes with 2 to 6 bright sectors that are aperiodic (no rotation
// other than the identity maps the code to itself), as canonical codes in ascending order; a
// target's id is its code's index in that list (3 + 7 + 8 + 7 + 3 = 28 codes, ids 0..27; the
// list depends on nothing else, so ids are stable). Why these: 0 or 1 bright sector is what a
// plain bright disk with or without a bright spot beside it gives, 7 or 8 what a disk on a bright
// surface gives; an aperiodic code also fixes the phase of the reading, hence the target's
// in-plane rotation. A single misread sector can still turn one valid code into another (the
// set has Hamming distance 1): the detector refuses readings whose sectors are not clearly
// bright or dark instead.
#include <cstdint>
#include <optional>
#include <vector>

namespace vigor::stereo {

namespace coded_target {
inline constexpr int kSectors = 8;
inline constexpr double kGapOuter = 2.0;      // radii: the code ring starts here ...
inline constexpr double kRingOuter = 3.0;     // ... and ends here
inline constexpr double kBackingOuter = 3.5;  // the whole target
inline constexpr int kMinBright = 2, kMaxBright = 6;
}  // namespace coded_target

using TargetCode = std::uint8_t;  // bit k: sector k

// The code read `steps` sectors further round: bit k of the result is bit k + steps of `code`.
TargetCode rotate_code(TargetCode code, int steps);
// The smallest of the code's 8 rotations: the same for every starting sector.
TargetCode canonical_code(TargetCode code);
// True if only the identity rotation maps the code to itself.
bool is_aperiodic(TargetCode code);
// The valid canonical codes in ascending order; id = index.
const std::vector<TargetCode>& valid_codes();
// The id of a code read from any starting sector; nullopt if it is not a valid code.
std::optional<int> code_id(TargetCode code);
// The canonical code of a valid id; throws std::out_of_range otherwise.
TargetCode code_of(int id);

}  // namespace vigor::stereo
