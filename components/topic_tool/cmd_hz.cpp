#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <mutex>

#include "commands.hpp"
#include "vigor/dds_raw/raw_subscriber.hpp"
#include "vigor/idl_reflect/decode.hpp"
#include "vigor/topic_tool/rate_stats.hpp"
#include "wait_topic.hpp"

namespace vigor::topic_tool {

int run_hz(const CommonOptions& common, const HzOptions& options) {
  dds_raw::TopicGraph graph(common.participant());
  const auto topic = wait_for_topic(graph, options.topic, options.timeout_s);
  if (!topic) return runtime::StopSignal::requested() ? 0 : 1;
  warn_if_heavy(*topic);

  std::mutex mutex;
  RateStats stats(options.window);
  dds_raw::RawSubscriber subscriber(
      graph.participant(), *topic, [&](std::span<const uint8_t>, const dds_raw::RawSampleInfo& info) {
        std::lock_guard lock(mutex);
        stats.add(options.source_clock ? info.source_timestamp_ns : info.reception_timestamp_ns);
      });
  uint64_t reports = 0;
  uint64_t reported_total = 0;
  // Once a second, as `ros2 topic hz`; nothing while no sample arrives.
  while (!runtime::StopSignal::wait_for(std::chrono::seconds(1))) {
    std::optional<RateReport> r;
    uint64_t total = 0;
    {
      std::lock_guard lock(mutex);
      total = stats.total();
      if (total != reported_total) r = stats.report();
    }
    if (!r) continue;
    reported_total = total;
    if (options.json) {
      const idl_reflect::Json line{{"topic", topic->name}, {"rate_hz", r->rate_hz},
                               {"min_s", r->min_s},    {"max_s", r->max_s},
                               {"std_s", r->std_s},    {"window", r->intervals},
                               {"received", total},    {"lost", subscriber.lost()}};
      std::cout << line.dump() << std::endl;
    } else {
      char text[256];
      std::snprintf(text, sizeof text,
                    "average rate: %.3f\n\tmin: %.6fs max: %.6fs std dev: %.6fs window: %zu\n",
                    r->rate_hz, r->min_s, r->max_s, r->std_s, r->intervals);
      std::cout << text << std::flush;
    }
    if (options.count && ++reports >= options.count) break;
  }
  return 0;
}

}  // namespace vigor::topic_tool
