#pragma once
// The subcommands of vigor_topic. Exit codes: 0 done, 1 runtime failure (no such topic in time,
// DDS error), 2 bad command line (field path, missing IDL).
#include <cstdint>
#include <string>

#include "vigor/runtime/participant.hpp"

namespace vigor::topic_tool {

struct CommonOptions {
  int domain_id = -1;
  std::string dds_profiles;
  std::string name = "vigor_topic";
  std::string log_level = "warn";

  runtime::ParticipantOptions participant() const {
    return runtime::ParticipantOptions{name, domain_id, dds_profiles, "vigor_participant"};
  }
};

struct ListOptions {
  double wait_s = 2.0;
  bool verbose = false;
  bool json = false;
};

struct EchoOptions {
  std::string topic;
  uint64_t count = 0;  // 0: until stopped
  std::string field;
  bool full = false;
  bool with_info = false;
  std::string idl_file;
  double timeout_s = 0;  // 0: wait for a writer forever
};

struct HzOptions {
  std::string topic;
  size_t window = 10000;
  uint64_t count = 0;  // reports; 0: until stopped
  bool json = false;
  bool source_clock = false;
  double timeout_s = 0;
};

int run_list(const CommonOptions& common, const ListOptions& options);
int run_echo(const CommonOptions& common, const EchoOptions& options);
int run_hz(const CommonOptions& common, const HzOptions& options);

}  // namespace vigor::topic_tool
