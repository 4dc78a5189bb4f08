#pragma once
// Core of `vigor bag`: what `vigor bag info FILE` prints (like `ros2 bag info`) and
// `vigor bag recover IN OUT`. The `vigor_bag` executable is a thin front-end over
// run_bag_command(); the `vigor` CLI dispatches `vigor bag ...` to it.

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vigor/mcap/file_info.hpp>
#include <vigor/mcap/recover.hpp>

namespace vigor::recorder {

// Human-readable report: files, size, duration, start/end, message count, per-topic type /
// count / frequency / size, compression, index state and problems. `verbose` adds channel
// metadata (QoS) and schema encodings.
std::string format_bag_info(const mcap::FileInfo& info, bool verbose = false);
// The same as one JSON object (times in nanoseconds), for scripts.
std::string bag_info_json(const mcap::FileInfo& info);
std::string format_recover_report(const mcap::RecoverReport& report,
                                  const std::filesystem::path& in,
                                  const std::filesystem::path& out);

// "12.3 MiB"
std::string format_bytes(double bytes);
// "Mar 14 2025 10:00:00.123456789 UTC (1741946400.123456789)"
std::string format_time(mcap::Timestamp ns);

// `vigor_bag <info|recover> ...` with argv[0] the program name. Returns the exit code:
// 0 success, 1 failure (unreadable file, or problems found by `info --verify`), 2 bad usage.
int run_bag_command(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace vigor::recorder
