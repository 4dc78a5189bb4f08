#pragma once
// The /dev/shm files of a process: what Fast DDS's SHM transport and data sharing create.
#include <sys/types.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace vigor::test {

// The /dev/shm files a live process has mapped or open: segments, ports, lock files.
inline std::set<std::string> shm_files_of(pid_t pid) {
  std::set<std::string> files;
  std::ifstream maps("/proc/" + std::to_string(pid) + "/maps");
  for (std::string line; std::getline(maps, line);) {
    const auto at = line.find("/dev/shm/");
    if (at != std::string::npos) files.insert(line.substr(at));
  }
  std::error_code ec;
  for (const auto& fd :
       std::filesystem::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    std::error_code link_ec;
    const auto target = std::filesystem::read_symlink(fd.path(), link_ec).string();
    if (!link_ec && target.rfind("/dev/shm/", 0) == 0) files.insert(target);
  }
  return files;
}

inline std::set<std::string> still_existing(const std::set<std::string>& files) {
  std::set<std::string> left;
  for (const auto& f : files) {
    if (std::filesystem::exists(f)) left.insert(f);
  }
  return left;
}

// Those of `files` whose name starts with `prefix` ("fastrtps_", "fast_datasharing_").
inline std::set<std::string> only_named(const std::set<std::string>& files,
                                        const std::string& prefix) {
  std::set<std::string> out;
  for (const auto& f : files) {
    if (std::filesystem::path(f).filename().string().rfind(prefix, 0) == 0) out.insert(f);
  }
  return out;
}

inline std::string listed(const std::set<std::string>& files) {
  std::string out;
  for (const auto& f : files) out += "  " + f + "\n";
  return out;
}

}  // namespace vigor::test
