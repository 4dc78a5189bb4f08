#pragma once
// Shared by echo and hz: wait for a writer of the topic, with a clear message when none comes.
#include <spdlog/spdlog.h>

#include <optional>

#include "vigor/dds_raw/topic_graph.hpp"
#include "vigor/runtime/stop_signal.hpp"

namespace vigor::topic_tool {

// nullopt if stopped or timed out (then the reason was logged).
inline std::optional<dds_raw::TopicInfo> wait_for_topic(const dds_raw::TopicGraph& graph,
                                                    const std::string& name, double timeout_s) {
  const auto timeout = std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
  auto topic =
      graph.wait_for_writer(name, timeout, [] { return runtime::StopSignal::requested(); });
  if (!topic && !runtime::StopSignal::requested()) {
    std::string known;
    for (const auto& t : graph.topics()) {
      if (!t.writers.empty()) known += (known.empty() ? "" : ", ") + t.name;
    }
    spdlog::error("no writer on topic '{}' within {} s (topics with writers: {})", name, timeout_s,
                  known.empty() ? "none" : known);
  }
  if (topic && topic->type_conflict) {
    spdlog::warn("endpoints of '{}' disagree on the type; reading it as {}", name,
                 topic->type_name);
  }
  return topic;
}

// Large samples of a raw reader go through the transport (no data sharing): say so.
inline void warn_if_heavy(const dds_raw::TopicInfo& topic) {
  uint32_t largest = 0;
  for (const auto& w : topic.writers) largest = std::max(largest, w.type_max_serialized);
  if (largest > (1u << 20)) {
    spdlog::warn(
        "'{}' ({}) carries samples of up to {:.1f} MB; a raw reader gets each copied "
        "through the transport, which loads the writer: do not leave it running",
        topic.name, topic.type_name, largest / 1e6);
  }
}

}  // namespace vigor::topic_tool
