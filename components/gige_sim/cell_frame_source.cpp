#include "cell_frame_source.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstring>

#include "vigor/runtime/parameters.hpp"

namespace vigor::gige_sim {

void CellSourceConfig::declare(runtime::Parameters& p) {
  p.declare("source", source, "pattern",
            "what the frames show: pattern (the stock diagonal ramp) or cell (the eye-in-hand view "
            "rendered from the joint state)",
            {"pattern", "cell"});
  p.declare("topics.joint_state", joint_state_topic, "robot/joint_state",
            "JointState input with source: cell");
  view.declare(p);
}

CellFrameSource::CellFrameSource(const CellSourceConfig& config, const DdsOptions& dds)
    : config_(config),
      view_(sim_camera::EyeInHandView::from_config(config.view)),
      participant_(runtime::ParticipantOptions{dds.name, dds.domain_id, dds.profiles_file,
                                               "vigor_participant"}),
      health_(participant_, dds.name) {
  health_.set(msg::HEALTH_WARNING, "waiting for " + config_.joint_state_topic);
  joint_sub_ = std::make_unique<runtime::Subscriber<msg::JointState>>(
      participant_, config_.joint_state_topic, runtime::QosKind::kState,
      [this](const msg::JointState& m, const runtime::SampleMeta&) { on_joint_state(m); });
}

CellFrameSource::~CellFrameSource() { joint_sub_.reset(); }

FrameSource CellFrameSource::frame_source() {
  return [this](std::uint64_t, std::uint8_t* data, int width, int height, std::size_t stride) {
    fill(data, width, height, stride);
  };
}

void CellFrameSource::on_joint_state(const msg::JointState& m) {
  std::vector<std::string> names;
  for (const auto& n : m.name()) names.push_back(n.to_string());
  std::string why;
  const auto joints = sim_camera::cell_joints_from(names, m.position(), &why);
  if (!joints) {
    spdlog::warn("{}: joint state refused: {}", config_.joint_state_topic, why);
    return;
  }
  std::lock_guard lock(mutex_);
  latest_ = *joints;
  last_rx_ = Clock::now();
}

void CellFrameSource::fill(std::uint8_t* data, int width, int height, std::size_t stride) {
  std::optional<sim_camera::CellJoints> joints;
  {
    std::lock_guard lock(mutex_);
    joints = latest_;
  }
  if (!joints) {
    for (int y = 0; y < height; ++y) std::memset(data + y * stride, 0, static_cast<size_t>(width));
    return;
  }
  const auto start = Clock::now();
  const cv::Mat image =
      view_.render(joints->q, joints->turntable_angle.value_or(config_.view.cell.turntable_angle));
  // A client reading a smaller region gets its top-left part (the sensor is the image's size).
  const int rows = std::min(height, image.rows);
  const auto cols = static_cast<size_t>(std::min(width, image.cols));
  for (int y = 0; y < rows; ++y) std::memcpy(data + y * stride, image.ptr(y), cols);
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  std::lock_guard lock(mutex_);
  render_ms_sum_ += ms;
  ++rendered_;
}

void CellFrameSource::report(std::uint64_t frames_served) {
  const auto now = Clock::now();
  const double dt = std::chrono::duration<double>(now - last_report_).count();
  last_report_ = now;
  bool have_joints = false;
  {
    std::lock_guard lock(mutex_);
    health_.set_stat("render_ms", rendered_ > 0 ? render_ms_sum_ / static_cast<double>(rendered_) : 0);
    render_ms_sum_ = 0;
    rendered_ = 0;
    have_joints = latest_.has_value();
  }
  health_.set_stat("fps", dt > 0 ? static_cast<double>(frames_served - frames_at_report_) / dt : 0);
  health_.set_stat("frames", static_cast<double>(frames_served));
  frames_at_report_ = frames_served;
  if (have_joints) {
    health_.set(msg::HEALTH_OK, "rendering the cell");
  } else {
    health_.set(msg::HEALTH_WARNING, "waiting for " + config_.joint_state_topic);
  }
  health_.beat();
}

}  // namespace vigor::gige_sim
