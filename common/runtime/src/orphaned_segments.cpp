#include "vigor/runtime/orphaned_segments.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <set>

namespace vigor::runtime {

namespace fs = std::filesystem;

namespace {

// Every file under `dir` that some process maps or has open.
std::set<std::string> files_in_use(const std::string& dir) {
  std::set<std::string> used;
  std::error_code ec;
  for (const auto& proc : fs::directory_iterator("/proc", ec)) {
    const std::string pid = proc.path().filename();
    if (pid.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream maps(proc.path() / "maps");
    for (std::string line; std::getline(maps, line);) {
      const auto at = line.find(dir + "/");
      if (at != std::string::npos) used.insert(line.substr(at));
    }
    std::error_code fd_ec;
    for (const auto& fd : fs::directory_iterator(proc.path() / "fd", fd_ec)) {
      std::error_code link_ec;
      const auto target = fs::read_symlink(fd.path(), link_ec);
      if (!link_ec && target.string().rfind(dir + "/", 0) == 0) used.insert(target.string());
    }
  }
  return used;
}

}  // namespace

RemovedSegments remove_orphaned_segments(const std::string& dir, double min_age_s) {
  RemovedSegments removed;
  std::error_code ec;
  std::set<std::string> candidates;
  const auto now = std::chrono::system_clock::now();
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename();
    if (name.rfind("fast_datasharing_", 0) != 0) continue;
    struct stat st {};
    if (::stat(entry.path().c_str(), &st) != 0 || st.st_uid != ::geteuid()) continue;
    const auto modified = std::chrono::system_clock::from_time_t(st.st_mtime);
    if (std::chrono::duration<double>(now - modified).count() < min_age_s) continue;
    candidates.insert(entry.path().string());
  }
  if (candidates.empty()) return removed;
  const auto used = files_in_use(dir);
  for (const auto& path : candidates) {
    if (used.count(path)) continue;
    std::error_code size_ec, remove_ec;
    const auto size = fs::file_size(path, size_ec);
    if (fs::remove(path, remove_ec) && !remove_ec) {
      ++removed.files;
      removed.bytes += size_ec ? 0 : size;
    }
  }
  return removed;
}

}  // namespace vigor::runtime
