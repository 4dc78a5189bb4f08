#include <spdlog/spdlog.h>

#include <atomic>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>

#include "commands.hpp"
#include "vigor/dds_raw/raw_subscriber.hpp"
#include "vigor/topic_tool/sample_formatter.hpp"
#include "wait_topic.hpp"

namespace vigor::topic_tool {

namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("--idl: cannot read '" + path + "'");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

int run_echo(const CommonOptions& common, const EchoOptions& options) {
  std::string idl_text;
  try {
    if (!options.idl_file.empty()) idl_text = read_file(options.idl_file);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }

  dds_raw::TopicGraph graph(common.participant());
  const auto topic = wait_for_topic(graph, options.topic, options.timeout_s);
  if (!topic) return runtime::StopSignal::requested() ? 0 : 1;

  std::optional<SampleFormatter> formatter;
  try {
    formatter.emplace(topic->type_name,
                      FormatOptions{options.field, options.full, options.with_info}, idl_text,
                      options.idl_file);
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 2;
  }
  warn_if_heavy(*topic);

  std::mutex out_mutex;
  uint64_t printed = 0;
  uint64_t bad = 0;
  dds_raw::RawSubscriber subscriber(
      graph.participant(), *topic,
      [&](std::span<const uint8_t> payload, const dds_raw::RawSampleInfo& info) {
        std::string line;
        try {
          line = formatter->format(payload, info.source_timestamp_ns, info.reception_timestamp_ns);
        } catch (const idl_reflect::DecodeError& e) {
          std::lock_guard lock(out_mutex);
          if (bad++ < 10) spdlog::error("sample {}: {}", info.writer_sequence, e.what());
          return;
        }
        std::lock_guard lock(out_mutex);
        if (options.count && printed >= options.count) return;
        std::cout << line << '\n' << std::flush;
        if (++printed == options.count) runtime::StopSignal::request();
      });
  while (!runtime::StopSignal::wait_for(std::chrono::milliseconds(200))) {
  }
  return 0;
}

}  // namespace vigor::topic_tool
