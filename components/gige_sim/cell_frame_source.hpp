#pragma once
// gige_sim's frames from the simulated cell: the eye-in-hand camera's view (vigor_sim_camera)
// rendered, on the fake camera's thread, from the latest robot/joint_state. Owns the DDS side of
// gige_sim in that mode: the joint state reader and a heartbeat on `health`.

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "vigor/gige_sim/simulated_camera.hpp"
#include "vigor/runtime/health.hpp"
#include "vigor/runtime/participant.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/sim_camera/cell_view_config.hpp"
#include "vigor/sim_camera/eye_in_hand_view.hpp"

namespace vigor::gige_sim {

struct CellSourceConfig {
  std::string source;  // "pattern" (the stock ramp) or "cell"
  std::string joint_state_topic;
  sim_camera::CellViewConfig view;

  void declare(runtime::Parameters& p);
};

struct DdsOptions {
  std::string name;
  int domain_id = -1;
  std::string profiles_file;
};

class CellFrameSource {
 public:
  // Loads the model and the camera, joins the DDS domain; throws std::runtime_error naming the
  // file or the DDS entity that failed.
  CellFrameSource(const CellSourceConfig& config, const DdsOptions& dds);
  ~CellFrameSource();
  CellFrameSource(const CellFrameSource&) = delete;
  CellFrameSource& operator=(const CellFrameSource&) = delete;

  // Valid while this object lives. Until the first joint state every frame is black.
  FrameSource frame_source();
  // Heartbeat with fps and render_ms; call about once a second.
  void report(std::uint64_t frames_served);

 private:
  using Clock = std::chrono::steady_clock;
  void fill(std::uint8_t* data, int width, int height, std::size_t stride);
  void on_joint_state(const msg::JointState& m);

  CellSourceConfig config_;
  sim_camera::EyeInHandView view_;  // the fake camera's thread alone
  runtime::Participant participant_;
  runtime::HealthReporter health_;

  std::mutex mutex_;
  std::optional<sim_camera::CellJoints> latest_;
  Clock::time_point last_rx_{};
  double render_ms_sum_ = 0;
  std::uint64_t rendered_ = 0;
  std::uint64_t frames_at_report_ = 0;
  Clock::time_point last_report_ = Clock::now();

  std::unique_ptr<runtime::Subscriber<msg::JointState>> joint_sub_;  // last: calls into the above
};

}  // namespace vigor::gige_sim
