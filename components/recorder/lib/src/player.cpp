#include "vigor/recorder/player.hpp"

#include <spdlog/spdlog.h>
#include <vigor_msgs/TrackedPose.h>

#include <memory>
#include <thread>
#include <vigor/mcap/reader.hpp>
#include <vigor_msgs/from_cdr.hpp>
#include <vigor_msgs/idl_schemas.hpp>

#include "vigor/dds_raw/raw_publisher.hpp"
#include "vigor/dds_raw/raw_subscriber.hpp"
#include "vigor/recorder/command_policy.hpp"
#include "vigor/recorder/lockstep.hpp"
#include "vigor/recorder/qos_metadata.hpp"
#include "vigor/recorder/topic_filter.hpp"

namespace vigor::recorder {

namespace {

bool selected(const std::vector<std::string>& patterns, const std::string& topic) {
  if (patterns.empty()) return true;
  for (const auto& p : patterns) {
    if (glob_match(p, topic)) return true;
  }
  return false;
}

bool named_explicitly(const std::vector<std::string>& patterns, const std::string& topic) {
  for (const auto& p : patterns) {
    if (p == topic) return true;
  }
  return false;
}

std::string gateway_list(const std::vector<dds_raw::EndpointInfo>& readers) {
  std::string s;
  for (const auto& r : readers) {
    s += (s.empty() ? "" : ", ") + r.participant_name + " reading " + r.topic_name;
  }
  return s;
}

// Sleeps until `when` in slices so that a stop request is seen; false if stopped.
bool sleep_until(std::chrono::steady_clock::time_point when, const std::function<bool()>& stop) {
  for (;;) {
    if (stop()) return false;
    const auto now = std::chrono::steady_clock::now();
    if (now >= when) return true;
    std::this_thread::sleep_until(std::min(when, now + std::chrono::milliseconds(100)));
  }
}

}  // namespace

std::pair<std::string, std::string> parse_remap(const std::string& text) {
  const auto at = text.find(":=");
  if (at == std::string::npos || at == 0 || at + 2 >= text.size()) {
    throw std::invalid_argument("--remap '" + text + "': expected RECORDED:=PUBLISHED");
  }
  return {text.substr(0, at), text.substr(at + 2)};
}

PlayPlan plan_playback(const std::map<std::uint16_t, mcap::Channel>& channels,
                       const std::map<std::uint16_t, mcap::Schema>& schemas,
                       const PlayOptions& options) {
  PlayPlan plan;
  const std::string origin = options.file.string();
  for (const auto& [id, channel] : channels) {
    if (!selected(options.topics, channel.topic)) continue;
    std::string type_name;
    if (auto s = schemas.find(channel.schema_id); channel.schema_id != 0 && s != schemas.end()) {
      type_name = s->second.name;
    } else if (auto t = channel.metadata.find("dds_type"); t != channel.metadata.end()) {
      type_name = t->second;
    }
    if (channel.message_encoding != "cdr") {
      plan.skipped.push_back(channel.topic + ": message encoding '" + channel.message_encoding +
                             "', not cdr");
      continue;
    }
    if (type_name.empty()) {
      plan.skipped.push_back(channel.topic + ": no type name (no schema, no dds_type metadata)");
      continue;
    }
    PlannedChannel p;
    p.channel_id = id;
    p.recorded_topic = channel.topic;
    auto r = options.remap.find(channel.topic);
    p.topic = r == options.remap.end() ? channel.topic : r->second;
    p.type_name = type_name;
    if (options.lockstep && p.topic == options.lockstep_answer_topic) {
      plan.skipped.push_back(channel.topic +
                             ": the answer topic of --lockstep (the tracker under test "
                             "publishes it)");
      continue;
    }
    p.command = is_robot_command(channel.topic, type_name) || is_robot_command(p.topic, type_name);
    if (p.command && !options.allow_commands) {
      if (named_explicitly(options.topics, channel.topic)) {
        throw PlayRefused("refusing to republish robot commands on '" + channel.topic + "' (" +
                              type_name + ") from " + origin + ": add --allow-commands",
                          2);
      }
      plan.skipped.push_back(channel.topic + ": robot commands (" + type_name +
                             ") are not republished without --allow-commands");
      continue;
    }
    p.qos = endpoint_from_metadata(channel.metadata, p.topic, type_name, origin);
    plan.channels.push_back(std::move(p));
  }
  return plan;
}

PlayReport play(const PlayOptions& options, const std::function<bool()>& stop) {
  if (!(options.rate > 0)) throw std::invalid_argument("--rate must be > 0");
  mcap::McapReader reader(options.file);
  PlayReport report;
  report.plan = plan_playback(reader.channels(), reader.schemas(), options);
  for (const auto& s : report.plan.skipped) spdlog::warn("not playing {}", s);
  if (report.plan.channels.empty()) {
    spdlog::warn("{}: nothing to play", options.file.string());
    return report;
  }
  const bool commands = std::any_of(report.plan.channels.begin(), report.plan.channels.end(),
                                    [](const PlannedChannel& c) { return c.command; });

  dds_raw::TopicGraph graph(options.participant);
  const auto check_gateway = [&] {
    if (!commands || options.force) return;
    const auto gateways = live_gateway_readers(graph.topics());
    if (!gateways.empty()) {
      throw PlayRefused("refusing to republish robot commands: a live robot gateway listens (" +
                            gateway_list(gateways) + "); add --force to play them anyway",
                        3);
    }
  };
  if (commands && !options.force) {
    // Discovery of the others takes a moment; a gateway must be seen before the first command.
    if (!sleep_until(std::chrono::steady_clock::now() + std::chrono::seconds(3), stop)) {
      return report;
    }
    check_gateway();
  }

  std::map<std::uint16_t, std::unique_ptr<dds_raw::RawPublisher>> writers;
  std::map<std::uint16_t, bool> is_command;
  std::map<std::uint16_t, SequenceField> image_seq;  // lockstep: the image channels
  std::vector<std::string> topics;
  for (const auto& c : report.plan.channels) {
    if (options.lockstep) {
      if (const auto path = image_sequence_path(c.type_name)) {
        const auto& channel = reader.channels().at(c.channel_id);
        const auto schema = reader.schemas().find(channel.schema_id);
        const std::string idl =
            schema != reader.schemas().end()
                ? std::string(schema->second.data.begin(), schema->second.data.end())
                : msg::idl_schemas().at(c.type_name);
        image_seq.emplace(c.channel_id, SequenceField(c.type_name, idl, *path));
      }
    }
    writers[c.channel_id] = std::make_unique<dds_raw::RawPublisher>(
        graph.participant(), c.topic, c.type_name, dds_raw::writer_qos_like(c.qos));
    is_command[c.channel_id] = c.command;
    topics.push_back(c.recorded_topic);
    spdlog::info("playing {}{} ({}, {})", c.recorded_topic,
                 c.topic == c.recorded_topic ? "" : " as " + c.topic, c.type_name,
                 c.qos.qos_summary());
  }
  const auto readers_deadline = std::chrono::steady_clock::now() + options.wait_for_readers;

  // Lockstep: the tracker's answers, from its TrackedPose topic.
  AnswerBoard answers;
  std::unique_ptr<dds_raw::RawSubscriber> answer_reader;
  if (options.lockstep) {
    if (image_seq.empty()) {
      spdlog::warn("--lockstep: no image topic (Image, ImageFrame) selected; playing untimed");
    }
    // Discovered, the reader takes the tracker's QoS; otherwise best effort matches any writer.
    auto topic = graph.wait_for_writer(
        options.lockstep_answer_topic,
        std::max(options.wait_for_readers, std::chrono::milliseconds(1)), stop);
    if (!topic) {
      spdlog::warn("--lockstep: no writer on {} yet; listening anyway",
                   options.lockstep_answer_topic);
      topic = dds_raw::TopicInfo{options.lockstep_answer_topic, kTrackedPoseType, false, {}, {}};
    }
    dds_raw::RawReaderOptions answer_options;
    answer_options.history_depth = 64;
    answer_reader = std::make_unique<dds_raw::RawSubscriber>(
        graph.participant(), *topic,
        [&answers](std::span<const std::uint8_t> payload, const dds_raw::RawSampleInfo&) {
          msg::TrackedPose pose;
          if (msg::from_cdr(payload, pose)) answers.answered(pose.image_seq());
        },
        answer_options);
    spdlog::info("lockstep: each image waits for an answer on {} (timeout {} ms)",
                 options.lockstep_answer_topic, options.lockstep_timeout.count());
  }
  // Lockstep waits only for the image readers and the answer: a tracker reads no camera info.
  while (std::chrono::steady_clock::now() < readers_deadline && !stop()) {
    bool all = !answer_reader || answer_reader->matched() > 0;
    for (const auto& [id, w] : writers) {
      if (!options.lockstep || image_seq.contains(id)) all = all && w->matched() > 0;
    }
    if (all) {
      // The writer sees the match before the reader has matched back; a best-effort image sent
      // in between is lost, and in lockstep that is a missed answer (seen under load).
      if (options.lockstep) std::this_thread::sleep_for(std::chrono::milliseconds(300));
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }

  const auto info = reader.info();
  mcap::MessageFilter filter;
  filter.topics = topics;
  filter.start_time = info.start_time + static_cast<mcap::Timestamp>(options.start_offset_s * 1e9);
  std::uint64_t seen_generation = graph.generation();
  // Lockstep: waits for the answer to the image published last; false if stopped.
  std::optional<std::uint64_t> unanswered;
  const auto await_answer = [&] {
    if (!unanswered) return true;
    if (answers.wait_for(*unanswered, options.lockstep_timeout, stop)) {
      ++report.lockstep_answered;
    } else {
      if (stop()) return false;
      ++report.lockstep_missed;
      spdlog::warn("lockstep: no answer to image {} on {} within {} ms; going on", *unanswered,
                   options.lockstep_answer_topic, options.lockstep_timeout.count());
    }
    unanswered.reset();
    return true;
  };
  do {
    auto cursor = reader.messages(filter);
    const auto wall_start = std::chrono::steady_clock::now();
    std::optional<mcap::Timestamp> first_log_time;
    answers.clear();
    while (auto view = cursor.next()) {
      const auto& m = view->message;
      auto w = writers.find(m.channel_id);
      if (w == writers.end()) continue;
      if (!first_log_time) first_log_time = m.log_time;
      if (options.lockstep) {
        if (const auto image = image_seq.find(m.channel_id); image != image_seq.end()) {
          if (!await_answer()) return report;
          unanswered = image->second.read(m.data);
          if (!unanswered) {
            spdlog::warn(
                "lockstep: an image on {} has no readable sequence number; not waiting "
                "for its answer",
                view->channel->topic);
          } else {
            answers.forget(*unanswered);
          }
        }
      } else {
        const double offset_s = static_cast<double>(m.log_time - *first_log_time) * 1e-9;
        const auto when = wall_start + std::chrono::nanoseconds(
                                           static_cast<int64_t>(offset_s / options.rate * 1e9));
        if (!sleep_until(when, stop)) return report;
      }
      if (is_command[m.channel_id]) {
        if (const auto g = graph.generation(); g != seen_generation) {
          seen_generation = g;
          check_gateway();
        }
      }
      const std::optional<int64_t> stamp =
          m.publish_time > 0 ? std::optional<int64_t>(static_cast<int64_t>(m.publish_time))
                             : std::nullopt;
      if (w->second->publish(m.data, stamp)) {
        ++report.published;
      } else {
        ++report.failed;
      }
    }
    if (!await_answer()) return report;  // the last image's answer
    ++report.passes;
  } while (options.loop && !stop());

  // Let reliable readers fetch what was just written before the writers go away.
  for (const auto& [id, w] : writers) {
    w->dds()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(1, 0));
  }
  return report;
}

}  // namespace vigor::recorder
