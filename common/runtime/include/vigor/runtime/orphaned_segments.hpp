#pragma once
// Fast DDS data-sharing segments (/dev/shm/fast_datasharing_*) outlive a writer that was
// SIGKILLed: every ImageFrame writer owns a pool, a 30 MB file of which the frames it wrote are
// resident (about 0.8 MB at 640x480, all of it at 5 MP), so a camera that crashes again and
// again fills /dev/shm, which is RAM. The launcher removes them after a child died
// by a signal and when it starts.
#include <cstdint>
#include <string>

namespace vigor::runtime {

struct RemovedSegments {
  int files = 0;
  uint64_t bytes = 0;
};

// Removes the data-sharing segments in `dir` that this user owns, that no process maps or holds
// open, and that are older than `min_age_s` (a writer being created has made its file but not
// mapped it yet). Processes whose maps cannot be read (another user's) cannot map this user's
// files in a default /dev/shm (0644), so they are not a concern.
RemovedSegments remove_orphaned_segments(const std::string& dir = "/dev/shm",
                                         double min_age_s = 10);

}  // namespace vigor::runtime
