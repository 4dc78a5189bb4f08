#include "cell_frame_source.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "vigor/runtime/parameters.hpp"

namespace vigor::gige_sim {

namespace {

// The rig's camera names (cell::StereoRigParameters::cameras()), for rig.camera's allowed values.
std::vector<std::string> rig_camera_names() {
  sim_camera::RigViewConfig defaults;
  runtime::Parameters p("gige_sim");
  defaults.declare(p);
  std::vector<std::string> names;
  for (const auto& c : defaults.rig.cameras()) names.push_back(c.name);
  return names;
}

std::size_t rig_index(const sim_camera::RigViewConfig& rig, const std::string& name) {
  const auto cameras = rig.rig.cameras();
  for (std::size_t i = 0; i < cameras.size(); ++i) {
    if (cameras[i].name == name) return i;
  }
  throw std::runtime_error("rig.camera: '" + name + "' is not a camera of the rig");
}

// Beside the target, then renamed over it: camera_gige, started after us (or restarted while we
// restart), reads the old file or the new one, never half of one.
void write_camera_info(const std::string& path, const geometry::CameraIntrinsics& k,
                       const std::string& name) {
  const std::string tmp = path + ".tmp" + std::to_string(getpid());
  try {
    geometry::save_camera_info_yaml(tmp, k, name);
    std::filesystem::rename(tmp, path);
  } catch (const std::exception& e) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error("camera_info_out: " + std::string(e.what()));
  }
}

}  // namespace

void CellSourceConfig::declare(runtime::Parameters& p, const std::string& chosen) {
  p.declare("source", source, chosen,
            "what the frames show: pattern (the stock diagonal ramp), cell (the eye-in-hand view "
            "rendered from the joint state) or rig (one camera of the fixed stereo rig rendered "
            "from the joint state; the keys of stereo_sim's world file)",
            {"pattern", "cell", "rig"});
  if (chosen == "pattern") return;
  p.declare("topics.joint_state", joint_state_topic, "robot/joint_state",
            "JointState input with source cell or rig");
  p.declare("joint_state_timeout_ms", joint_state_timeout_ms, 500.0,
            "a joint state older than this is reported stale (WARNING; frames go on)",
            {1.0, 60000.0});
  if (chosen == "cell") {
    eye.declare(p);
    return;
  }
  rig.declare(p);
  p.declare("rig.camera", rig_camera, "left",
            "which camera of the rig this one is (source=rig); run one gige_sim per camera, each "
            "on its own address, at one frame rate",
            rig_camera_names());
  p.declare("camera_info_out", camera_info_out, "",
            "source=rig: write this camera's camera_info here at start (its intrinsics from rig.*, "
            "what stereo_sim publishes on camera/<name>/info) for camera_gige's camera_info_file; "
            "empty: not written");
}

geometry::CameraIntrinsics CellSourceConfig::intrinsics() const {
  if (source == "cell") return eye.intrinsics();
  if (source == "rig") return rig.rig.cameras().at(rig_index(rig, rig_camera)).intrinsics;
  throw std::logic_error("gige_sim: no rendered camera with source=" + source);
}

std::string chosen_source(const std::string& config_file, const std::vector<std::string>& overrides,
                          bool cell_flag) {
  std::optional<std::string> from_set;
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos) continue;
    // Read as Parameters::set_override reads it (the value as YAML: source='rig' too); what
    // it refuses, it refuses later with the key named.
    try {
      const YAML::Node key = YAML::Load(o.substr(0, eq));
      if (!key.IsScalar() || key.as<std::string>() != "source") continue;
      const YAML::Node value = YAML::Load(o.substr(eq + 1));
      from_set = value.IsScalar() ? value.as<std::string>() : o.substr(eq + 1);
    } catch (const YAML::Exception&) {
      continue;
    }
  }
  if (from_set) {
    if (cell_flag && *from_set != "cell") {
      throw std::runtime_error("--cell contradicts --set source=" + *from_set);
    }
    return *from_set;  // an unknown value is refused when `source` is declared
  }
  if (cell_flag) return "cell";
  if (!config_file.empty()) {
    YAML::Node file;
    try {
      file = YAML::LoadFile(config_file);
    } catch (const std::exception& e) {
      throw std::runtime_error(config_file + ": " + e.what());
    }
    if (file.IsMap() && file["source"] && file["source"].IsScalar()) {
      return file["source"].as<std::string>();
    }
  }
  return "pattern";
}

CellFrameSource::CellFrameSource(const CellSourceConfig& config, const DdsOptions& dds)
    : config_(config),
      participant_(runtime::ParticipantOptions{dds.name, dds.domain_id, dds.profiles_file,
                                               "vigor_participant"}),
      health_(participant_, dds.name),
      joints_(config.joint_state_topic) {
  if (config_.source == "cell") {
    eye_.emplace(sim_camera::EyeInHandView::from_config(config_.eye));
  } else if (config_.source == "rig") {
    rig_index_ = rig_index(config_.rig, config_.rig_camera);
    rig_.emplace(sim_camera::RigView::from_config(config_.rig));
    if (!config_.camera_info_out.empty()) {
      const auto& camera = rig_->camera(rig_index_);
      write_camera_info(config_.camera_info_out, camera.intrinsics, camera.name);
    }
  } else {
    throw std::logic_error("gige_sim: CellFrameSource with source=" + config_.source);
  }
  health_.set(msg::HEALTH_WARNING, "waiting for " + config_.joint_state_topic);
  joint_sub_ = std::make_unique<runtime::Subscriber<msg::JointState>>(
      participant_, config_.joint_state_topic, runtime::QosKind::kState,
      [this](const msg::JointState& m, const runtime::SampleMeta&) {
        std::vector<std::string> names;
        for (const auto& n : m.name()) names.push_back(n.to_string());
        joints_.put(names, m.position());
      });
  if (rig_) {
    // As stereo_sim: the world moved by command, the same for every camera of the rig.
    world_.emplace(rig_->camera_names());
    command_sub_ = std::make_unique<runtime::Subscriber<msg::OperatorCommand>>(
        participant_, "operator/command", runtime::QosKind::kEvent,
        [this, name = dds.name](const msg::OperatorCommand& m, const runtime::SampleMeta&) {
          if (m.action() != msg::OP_SIM_DISPLACE) return;
          const std::string target = m.target().to_string();
          if (!target.empty() && target != name) return;
          const std::string why = world_->post(m.text().to_string(), m.values());
          if (!why.empty()) spdlog::warn("gige_sim: OP_SIM_DISPLACE refused: {}", why);
        });
  }
}

CellFrameSource::~CellFrameSource() {
  command_sub_.reset();
  joint_sub_.reset();
}

std::string CellFrameSource::describe() const {
  return eye_ ? "the eye-in-hand view" : "rig camera " + rig_->camera(rig_index_).name;
}

FrameSource CellFrameSource::frame_source() {
  return [this](std::uint64_t, std::uint8_t* data, int width, int height, std::size_t stride) {
    fill(data, width, height, stride);
  };
}

cv::Mat CellFrameSource::render(const sim_camera::CellJoints& joints) {
  if (eye_) {
    return eye_->render(joints.q,
                        joints.turntable_angle.value_or(config_.eye.cell.turntable_angle));
  }
  // The rig and the part stand still unless moved by command (a turntable stays at its angle,
  // as in stereo_sim).
  world_->apply(*rig_);
  return rig_->render(rig_index_, joints.q);
}

void CellFrameSource::fill(std::uint8_t* data, int width, int height, std::size_t stride) {
  // The joints of this exposure: the latest received when the fake camera woke for it, as
  // stereo_sim takes them at its exposure instant.
  const std::optional<sim_camera::CellJoints> joints = joints_.latest();
  if (!joints) {
    for (int y = 0; y < height; ++y) std::memset(data + y * stride, 0, static_cast<size_t>(width));
    return;
  }
  const auto start = Clock::now();
  const cv::Mat image = render(*joints);
  // A client reading a smaller region gets its top-left part (the sensor is the image's size).
  const int rows = std::min(height, image.rows);
  const auto cols = static_cast<size_t>(std::min(width, image.cols));
  for (int y = 0; y < rows; ++y) std::memcpy(data + y * stride, image.ptr(y), cols);
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  std::lock_guard lock(mutex_);
  render_ms_sum_ += ms;
  ++rendered_;
}

void CellFrameSource::report(std::uint64_t frames_served, std::uint64_t exposures_skipped) {
  const auto now = Clock::now();
  const double dt = std::chrono::duration<double>(now - last_report_).count();
  last_report_ = now;
  {
    std::lock_guard lock(mutex_);
    if (world_) health_.set_stat("displacements", static_cast<double>(world_->applied()));
    health_.set_stat("render_ms",
                     rendered_ > 0 ? render_ms_sum_ / static_cast<double>(rendered_) : 0);
    render_ms_sum_ = 0;
    rendered_ = 0;
  }
  health_.set_stat("fps", dt > 0 ? static_cast<double>(frames_served - frames_at_report_) / dt : 0);
  health_.set_stat("frames", static_cast<double>(frames_served));
  health_.set_stat("skipped", static_cast<double>(exposures_skipped));
  frames_at_report_ = frames_served;
  const sim_camera::JointInbox::Status joints = joints_.status();
  health_.set_stat("rejected_joint_states", static_cast<double>(joints.rejected));
  if (!joints.have) {
    health_.set(msg::HEALTH_WARNING, "waiting for " + config_.joint_state_topic);
  } else if (joints.age_ms > config_.joint_state_timeout_ms) {
    health_.set(msg::HEALTH_WARNING, config_.joint_state_topic + " stale: last one " +
                                         std::to_string(static_cast<int>(joints.age_ms)) +
                                         " ms ago");
  } else {
    health_.set(msg::HEALTH_OK, "rendering " + describe());
  }
  health_.beat();
}

}  // namespace vigor::gige_sim
