#pragma once
// A file written so that a reader (or a process started after a crash) sees the old content or
// the new, never half of it: a temporary file beside it, flushed and fsynced, renamed over it.
#include <string>

namespace vigor::runtime {

// Throws std::runtime_error naming the file and `what` (e.g. "the target") if it cannot write.
void write_file_atomically(const std::string& path, const std::string& text,
                           const std::string& what);

}  // namespace vigor::runtime
