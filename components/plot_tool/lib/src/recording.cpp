#include "vigor/plot_tool/recording.hpp"

#include <algorithm>
#include <stdexcept>
#include <vigor/msg_convert/convert.hpp>
#include <vigor/mcap/reader.hpp>
#include <vigor_msgs/from_cdr.hpp>

#include "vigor/runtime/msg_types.hpp"

namespace vigor::plot_tool {

namespace {

constexpr const char* kJointStateType = "vigor::msg::JointState";
constexpr const char* kRobotStatusType = "vigor::msg::RobotStatus";
constexpr const char* kTrackedPoseType = "vigor::msg::TrackedPose";
constexpr const char* kScrewType = "vigor::msg::VelocityScrew";
constexpr const char* kHealthType = "vigor::msg::Health";
constexpr const char* kImagePointsType = "vigor::msg::ImagePoints";
constexpr const char* kCameraInfoType = "vigor::msg::CameraInfo";

TrackingState state_of(msg::TrackingStatus s) {
  switch (s) {
    case msg::TRACKING_OK:
      return TrackingState::kOk;
    case msg::TRACKING_LOST:
      return TrackingState::kLost;
    default:
      return TrackingState::kInitialising;
  }
}

// "camera/<id>/info" → "<id>"; otherwise the topic itself.
std::string camera_of_info_topic(const std::string& topic) {
  const auto first = topic.find('/');
  const auto last = topic.rfind('/');
  if (topic.rfind("camera/", 0) == 0 && last > first)
    return topic.substr(first + 1, last - first - 1);
  return topic;
}

class Decoder {
 public:
  Decoder(Recording& r, const TopicNames& names) : r_(r), names_(names) {}

  // The topics the plots read: the named ones (if of the expected type), every ImagePoints and
  // CameraInfo channel. Images and everything else are not decoded.
  std::vector<std::string> wanted_topics(const mcap::McapReader& reader) {
    std::vector<std::string> topics;
    for (const auto& [id, channel] : reader.channels()) {
      const auto schema = reader.schemas().find(channel.schema_id);
      const std::string type = schema == reader.schemas().end() ? "" : schema->second.name;
      r_.topic_types[channel.topic] = type;
      const std::string expected = expected_type(channel.topic);
      if (!expected.empty()) {
        if (type == expected) {
          topics.push_back(channel.topic);
        } else {
          r_.problems.push_back("topic " + channel.topic + " is of type " +
                                (type.empty() ? "(no schema)" : type) + ", not " + expected +
                                ": left out");
        }
      } else if (type == kImagePointsType || type == kCameraInfoType) {
        topics.push_back(channel.topic);
      }
    }
    return topics;
  }

  void add(const mcap::MessageView& view, double t) {
    const std::string& topic = view.channel->topic;
    const std::string type = view.schema ? view.schema->name : "";
    const mcap::ByteView data = view.message.data;
    bool ok = true;
    if (topic == names_.joint_state) {
      ok = joint_state(data, t);
    } else if (topic == names_.status) {
      ok = status(data, t);
    } else if (topic == names_.pose) {
      ok = pose(data, t);
    } else if (topic == names_.screw) {
      ok = screw(data, t);
    } else if (topic == names_.health) {
      ok = health(data, t);
    } else if (type == kImagePointsType) {
      ok = points(topic, data, t);
    } else if (type == kCameraInfoType) {
      ok = camera_info(topic, data);
    }
    if (!ok) ++undecodable_[topic];
  }

  void finish() {
    for (const auto& [topic, count] : undecodable_) {
      r_.problems.push_back(std::to_string(count) + " sample(s) of " + topic +
                            " could not be decoded: left out");
    }
  }

 private:
  std::string expected_type(const std::string& topic) const {
    if (topic == names_.joint_state) return kJointStateType;
    if (topic == names_.status) return kRobotStatusType;
    if (topic == names_.pose) return kTrackedPoseType;
    if (topic == names_.screw) return kScrewType;
    if (topic == names_.health) return kHealthType;
    return "";
  }

  bool joint_state(mcap::ByteView data, double t) {
    msg::JointState m;
    if (!msg::from_cdr(data, m)) return false;
    if (r_.joint_names.empty()) {
      for (const auto& n : m.name()) r_.joint_names.push_back(n.to_string());
    }
    r_.joints.push_back({t, m.position()});
    return true;
  }

  bool status(mcap::ByteView data, double t) {
    msg::RobotStatus m;
    if (!msg::from_cdr(data, m)) return false;
    r_.statuses.push_back(
        {t, static_cast<int>(m.mode()), m.stop_reason().to_string(), m.fault_code()});
    return true;
  }

  bool pose(mcap::ByteView data, double t) {
    msg::TrackedPose m;
    if (!msg::from_cdr(data, m)) return false;
    PoseSample s;
    s.t = t;
    s.stamp_ns = m.header().stamp_ns();
    s.image_seq = m.image_seq();
    s.state = state_of(m.status());
    if (s.state == TrackingState::kOk) s.camera_from_object = msg_convert::pose_of(m);
    s.residual_px = m.residual_px();
    s.nodes_sampled = m.nodes_sampled();
    s.nodes_matched = m.nodes_matched();
    s.quality = m.quality();
    s.reason = m.reason().to_string();
    r_.poses.push_back(std::move(s));
    return true;
  }

  bool screw(mcap::ByteView data, double t) {
    msg::VelocityScrew m;
    if (!msg::from_cdr(data, m)) return false;
    ScrewSample s;
    s.t = t;
    s.stamp_ns = m.header().stamp_ns();
    s.source_image_stamp_ns = m.source_image_stamp_ns();
    s.source_image_seq = m.source_image_seq();
    for (int i = 0; i < 3; ++i) s.zero = s.zero && m.linear()[i] == 0 && m.angular()[i] == 0;
    r_.screws.push_back(s);
    return true;
  }

  bool health(mcap::ByteView data, double t) {
    msg::Health m;
    if (!msg::from_cdr(data, m)) return false;
    std::optional<double> mm, deg;
    for (const auto& kv : m.stats()) {
      const std::string key = kv.key().to_string();
      if (key == "error_mm") mm = kv.value();
      if (key == "error_deg") deg = kv.value();
    }
    if (mm) r_.servo_errors.push_back({t, m.name().to_string(), *mm, deg});
    return true;
  }

  bool points(const std::string& topic, mcap::ByteView data, double t) {
    msg::ImagePoints m;
    if (!msg::from_cdr(data, m)) return false;
    auto stream = std::find_if(r_.points.begin(), r_.points.end(),
                               [&](const PointsStream& s) { return s.topic == topic; });
    if (stream == r_.points.end()) {
      PointsStream s;
      s.topic = topic;
      s.camera_id = m.camera_id().to_string();
      s.goal = !names_.goal_marker.empty() && topic.find(names_.goal_marker) != std::string::npos;
      r_.points.push_back(std::move(s));
      stream = std::prev(r_.points.end());
    }
    PointsSample sample{t, {}};
    for (const auto& p : m.points()) {
      if (p.valid()) sample.points.push_back({p.id(), p.u(), p.v()});
    }
    stream->samples.push_back(std::move(sample));
    return true;
  }

  bool camera_info(const std::string& topic, mcap::ByteView data) {
    msg::CameraInfo m;
    if (!msg::from_cdr(data, m)) return false;
    r_.image_sizes[camera_of_info_topic(topic)] = {m.width(), m.height()};
    return true;
  }

  Recording& r_;
  const TopicNames& names_;
  std::map<std::string, std::uint64_t> undecodable_;
};

}  // namespace

Recording read_recording(const std::filesystem::path& file, const TopicNames& topics) {
  if (!std::filesystem::exists(file)) throw std::runtime_error(file.string() + ": no such file");
  if (std::filesystem::is_directory(file))
    throw std::runtime_error(file.string() + ": is a folder, not an MCAP file");
  Recording r;
  r.file = file;
  try {
    mcap::ReaderOptions options;
    options.on_corrupt_chunk = mcap::CorruptChunkPolicy::kSkip;  // plot what is readable
    mcap::McapReader reader(file, options);
    const mcap::FileInfo info = reader.info();
    r.start_ns = info.start_time;
    r.duration_s = info.duration_seconds();
    Decoder decoder(r, topics);
    mcap::MessageFilter filter;
    filter.topics = decoder.wanted_topics(reader);
    if (!filter.topics.empty()) {
      auto cursor = reader.messages(filter);
      while (auto view = cursor.next()) {
        const double t =
            (static_cast<double>(view->message.log_time) - static_cast<double>(r.start_ns)) * 1e-9;
        decoder.add(*view, t);
      }
    }
    decoder.finish();
    for (const auto& p : reader.problems()) r.problems.push_back(p);
  } catch (const std::exception& e) {
    throw std::runtime_error(file.string() + ": not a readable MCAP recording: " + e.what());
  }
  return r;
}

std::string missing_topic(const Recording& recording, const std::string& topic,
                          const std::string& expected_type) {
  const auto found = recording.topic_types.find(topic);
  if (found == recording.topic_types.end()) return "topic " + topic + " is not in the recording";
  if (found->second != expected_type)
    return "topic " + topic + " is of type " + found->second + ", not " + expected_type;
  return "topic " + topic + " has no usable samples";
}

}  // namespace vigor::plot_tool
