#pragma once
// The reference of the goal transfer (paper Fig. 6, the blue phase's first pair): what both
// cameras saw when the operator taught — the workpiece's targets and the effector's patches at
// the taught position — as detected (distorted) pixels, the measurements themselves; the lens
// model is applied when they are used, so a re-calibrated lens needs no new reference. Kept in a
// file so that a restarted process has it again, with what it depends on: the hashes of the
// targets file and the patch layout that gave the ids their meaning.
//
//   cameras:
//     left:  {targets: {ids: [...], pixels: [u, v, ...]}, effector: {ids: [...], pixels: [...]}}
//     right: {...}
//   targets_file_hash: "..."
//   patches_file_hash: "..."
//   taken_at_ns: ...
#include <array>
#include <cstdint>
#include <string>

#include "vigor/goal_transfer/goal_computation.hpp"

namespace vigor::goal_transfer {

struct Reference {
  StereoObservation observation;  // detected pixels; index 0: cameras[0]
  std::string targets_file_hash, patches_file_hash;
  std::int64_t taken_at_ns = 0;
};

// Throws std::runtime_error naming the file, line and key of the first problem (a camera
// missing, not two coordinates per id, an id twice, a number not finite).
Reference load_reference(const std::string& path, const std::array<std::string, 2>& cameras);
// Atomic (temporary file, fsync, rename). Throws if it cannot write.
void save_reference(const std::string& path, const std::array<std::string, 2>& cameras,
                    const Reference& reference);

}  // namespace vigor::goal_transfer
