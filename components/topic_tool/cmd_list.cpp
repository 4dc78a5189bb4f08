#include <spdlog/spdlog.h>

#include <chrono>
#include <iostream>

#include "commands.hpp"
#include "vigor/dds_raw/topic_graph.hpp"
#include "vigor/idl_reflect/decode.hpp"
#include "vigor/runtime/stop_signal.hpp"

namespace vigor::topic_tool {

namespace {

idl_reflect::Json endpoints_json(const std::vector<dds_raw::EndpointInfo>& endpoints) {
  idl_reflect::Json out = idl_reflect::Json::array();
  for (const auto& e : endpoints) {
    out.push_back(idl_reflect::Json{{"participant", e.participant_name},
                                {"type", e.type_name},
                                {"qos", e.qos_summary()},
                                {"guid", e.guid}});
  }
  return out;
}

void print_endpoints(const char* role, const std::vector<dds_raw::EndpointInfo>& endpoints,
                     const std::string& topic_type) {
  for (const auto& e : endpoints) {
    std::cout << "    " << role << "  " << (e.participant_name.empty() ? "?" : e.participant_name)
              << "  " << e.qos_summary();
    if (e.type_name != topic_type) std::cout << "  type=" << e.type_name;
    std::cout << "  " << e.guid << "\n";
  }
}

}  // namespace

int run_list(const CommonOptions& common, const ListOptions& options) {
  dds_raw::TopicGraph graph(common.participant());
  // Discovery has no end marker: wait, then print what was heard.
  runtime::StopSignal::wait_for(
      std::chrono::milliseconds(static_cast<int64_t>(options.wait_s * 1000)));
  const auto topics = graph.topics();
  if (topics.empty()) {
    spdlog::warn("no topics on domain {} (waited {} s)", graph.participant().domain_id(),
                 options.wait_s);
  }
  if (options.json) {
    for (const auto& t : topics) {
      idl_reflect::Json line{{"topic", t.name},
                         {"type", t.type_name},
                         {"type_conflict", t.type_conflict},
                         {"writers", endpoints_json(t.writers)},
                         {"readers", endpoints_json(t.readers)}};
      std::cout << line.dump(-1, ' ', false, idl_reflect::Json::error_handler_t::replace) << "\n";
    }
    std::cout << std::flush;
    return 0;
  }
  size_t name_width = 5, type_width = 4;
  for (const auto& t : topics) {
    name_width = std::max(name_width, t.name.size());
    type_width = std::max(type_width, t.type_name.size() + (t.type_conflict ? 1 : 0));
  }
  auto pad = [](const std::string& s, size_t width) {
    return s + std::string(width > s.size() ? width - s.size() : 0, ' ');
  };
  std::cout << pad("TOPIC", name_width) << "  " << pad("TYPE", type_width)
            << "  WRITERS  READERS\n";
  for (const auto& t : topics) {
    std::cout << pad(t.name, name_width) << "  "
              << pad(t.type_name + (t.type_conflict ? "*" : ""), type_width) << "  "
              << pad(std::to_string(t.writers.size()), 7) << "  " << t.readers.size() << "\n";
    if (options.verbose) {
      print_endpoints("writer", t.writers, t.type_name);
      print_endpoints("reader", t.readers, t.type_name);
    }
  }
  if (std::any_of(topics.begin(), topics.end(), [](const auto& t) { return t.type_conflict; })) {
    std::cout << "* endpoints disagree on the type name (see -v)\n";
  }
  std::cout << std::flush;
  return 0;
}

}  // namespace vigor::topic_tool
