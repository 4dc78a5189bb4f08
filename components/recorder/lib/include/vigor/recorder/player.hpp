#pragma once
// `vigor play`: republishes a recording's CDR payloads through raw writers, with the recorded
// timing (log-time deltas divided by --rate), QoS (channel metadata) and source stamps (publish
// time). Robot commands (robot/cmd_screw, operator/command, VelocityScrew, OperatorCommand) are
// never republished unless allowed, and even then not while a robot_gateway listens, unless
// forced: a replay must not move a real robot by surprise.
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>
#include <vigor/mcap/records.hpp>

#include "vigor/dds_raw/topic_graph.hpp"

namespace vigor::recorder {

// Playback refused; exit_code 2 (command topics not allowed) or 3 (a live gateway listens).
class PlayRefused : public std::runtime_error {
 public:
  PlayRefused(const std::string& what, int exit_code)
      : std::runtime_error(what), exit_code_(exit_code) {}
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

struct PlayOptions {
  std::filesystem::path file;
  double rate = 1.0;
  bool loop = false;
  std::vector<std::string> topics;           // recorded topics or globs; empty: every topic
  double start_offset_s = 0;                 // skip this much of the recording's start
  std::map<std::string, std::string> remap;  // recorded topic → published topic
  bool allow_commands = false;
  bool force = false;  // with allow_commands: even while a robot_gateway listens
  // Before the first message, wait until every writer has a reader, at most this long.
  std::chrono::milliseconds wait_for_readers{2000};
  runtime::ParticipantOptions participant{"vigor_play", -1, "", "vigor_participant"};
  // --lockstep (see lockstep.hpp): images (Image, ImageFrame) wait for the tracker's answer to
  // the previous image on `lockstep_answer_topic` (TrackedPose.image_seq), at most
  // `lockstep_timeout` (then a miss); the recorded timing and --rate are ignored, other topics
  // go out in recorded order between the images. The answer topic itself is not played.
  bool lockstep = false;
  std::string lockstep_answer_topic = "tracker/pose";
  std::chrono::milliseconds lockstep_timeout{2000};
};

// What will be republished from one channel.
struct PlannedChannel {
  std::uint16_t channel_id = 0;
  std::string recorded_topic;
  std::string topic;  // after remapping
  std::string type_name;
  dds_raw::EndpointInfo qos;  // the writer to imitate
  bool command = false;
};

struct PlayPlan {
  std::vector<PlannedChannel> channels;
  std::vector<std::string> skipped;  // "topic: why"
};

// Chooses the channels (no DDS). Throws PlayRefused(2) when --topics names a command topic
// without allow_commands, std::runtime_error for unusable metadata.
PlayPlan plan_playback(const std::map<std::uint16_t, mcap::Channel>& channels,
                       const std::map<std::uint16_t, mcap::Schema>& schemas,
                       const PlayOptions& options);

struct PlayReport {
  std::uint64_t published = 0;
  std::uint64_t failed = 0;             // write() refused by the middleware
  int passes = 0;                       // times through the recording (--loop)
  std::uint64_t lockstep_answered = 0;  // images the tracker answered in time
  std::uint64_t lockstep_missed = 0;    // images not answered within the timeout
  PlayPlan plan;
};

// Plays until the end (or forever with loop) or until `stop()`. Throws PlayRefused, McapError.
PlayReport play(const PlayOptions& options, const std::function<bool()>& stop);

// "a:=b" → {a, b}; throws std::invalid_argument.
std::pair<std::string, std::string> parse_remap(const std::string& text);

}  // namespace vigor::recorder
