#pragma once
// The figures vigor plot needs from a recording, decoded once: per topic, the samples reduced
// to what the plots draw. Times `t` are seconds since the recording's first message (log time,
// i.e. reception by the recorder); stamps are the messages' own header stamps (ns).
//
// Decoding uses the generated types (idl/vigor_msgs) through Fast CDR, as Fast DDS does; a
// channel whose schema is not the expected type is left out and named in `problems`.
#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace vigor::plot_tool {

// Which topics hold what; the defaults are the cell's topic names (docs/topics.md).
struct TopicNames {
  std::string joint_state = "robot/joint_state";
  std::string status = "robot/status";
  std::string pose = "tracker/pose";
  std::string screw = "robot/cmd_screw";
  std::string health = "health";
  // ImagePoints channels are found by type; a topic whose name contains this is a goal (s*).
  std::string goal_marker = "goal";
};

struct JointSample {
  double t = 0;
  std::vector<double> position;  // rad
};

enum class TrackingState { kInitialising, kOk, kLost };

struct PoseSample {
  double t = 0;
  std::int64_t stamp_ns = 0;
  std::uint64_t image_seq = 0;
  std::optional<Eigen::Isometry3d> camera_from_object;  // when TRACKING_OK and valid
  double residual_px = 0;
  std::uint32_t nodes_sampled = 0;
  std::uint32_t nodes_matched = 0;
  double quality = 0;
  TrackingState state = TrackingState::kInitialising;
  std::string reason;
};

struct ScrewSample {
  double t = 0;
  std::int64_t stamp_ns = 0;               // when the servo sent it
  std::int64_t source_image_stamp_ns = 0;  // 0: derived from no image (an idle zero screw)
  std::uint64_t source_image_seq = 0;
  bool zero = true;
};

struct StatusSample {
  double t = 0;
  int mode = 0;  // vigor::msg::RobotMode
  std::string stop_reason;
  std::uint32_t fault_code = 0;
};

// A health sample that carries the servo's error figures (pose_servo: error_mm, error_deg).
struct ServoErrorSample {
  double t = 0;
  std::string component;
  double error_mm = 0;
  std::optional<double> error_deg;
};

struct ImagePoint {
  std::uint32_t id = 0;
  double u = 0, v = 0;
};

struct PointsSample {
  double t = 0;
  std::vector<ImagePoint> points;  // the valid ones
};

struct PointsStream {
  std::string topic;
  std::string camera_id;
  bool goal = false;
  std::vector<PointsSample> samples;
};

struct Recording {
  std::filesystem::path file;
  std::uint64_t start_ns = 0;  // log time of the first message
  double duration_s = 0;
  std::map<std::string, std::string> topic_types;  // every topic of the file → schema name

  std::vector<std::string> joint_names;
  std::vector<JointSample> joints;
  std::vector<PoseSample> poses;
  std::vector<ScrewSample> screws;
  std::vector<StatusSample> statuses;
  std::vector<ServoErrorSample> servo_errors;
  std::vector<PointsStream> points;  // by topic
  std::map<std::string, std::array<std::uint32_t, 2>>
      image_sizes;                    // camera id (from camera/<id>/info) → width, height
  std::vector<std::string> problems;  // wrong types, undecodable samples, file problems
};

// Reads and decodes `file`. Throws std::runtime_error naming the file if it is not a readable
// MCAP recording.
Recording read_recording(const std::filesystem::path& file, const TopicNames& topics = {});

// Why the plot of `topic` has nothing to draw: "topic robot/joint_state is not in the recording"
// or "topic ... has no samples" or "... is of type X, not Y".
std::string missing_topic(const Recording& recording, const std::string& topic,
                          const std::string& expected_type);

}  // namespace vigor::plot_tool
