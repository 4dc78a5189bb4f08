#pragma once
// A file written so that a reader (or a process started after a crash) sees the old content or
// the new, never half of it: a temporary file beside it, flushed and fsynced, renamed over it.
#include <string>

namespace vigor::runtime {

// Throws std::runtime_error naming the file and `what` (e.g. "the target") if it cannot write.
void write_file_atomically(const std::string& path, const std::string& text,
                           const std::string& what);

// FNV-1a 64 of a file's bytes as 16 hex digits (what a taught target or goal was made with);
// throws std::runtime_error if it cannot be read.
std::string file_hash(const std::string& path);

}  // namespace vigor::runtime
