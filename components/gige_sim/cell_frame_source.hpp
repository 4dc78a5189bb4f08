#pragma once
// gige_sim's frames from the simulated cell, rendered on the fake camera's thread from the latest
// robot/joint_state (sim_camera::JointInbox): with source=cell the eye-in-hand camera's view
// (EyeInHandView, the keys of the eye-in-hand world file), with source=rig one camera of the fixed
// stereo rig (RigView, the keys of stereo_sim's world file, rig.camera naming which). Owns the DDS
// side of gige_sim in those modes: the joint state reader and a heartbeat on `health`.

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "vigor/geometry/camera_model.hpp"
#include "vigor/gige_sim/simulated_camera.hpp"
#include "vigor/runtime/health.hpp"
#include "vigor/runtime/participant.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/sim_camera/cell_view_config.hpp"
#include "vigor/sim_camera/eye_in_hand_view.hpp"
#include "vigor/sim_camera/joint_inbox.hpp"
#include "vigor/sim_camera/rig_view.hpp"
#include "vigor/sim_camera/world_displacements.hpp"

namespace vigor::gige_sim {

struct CellSourceConfig {
  std::string source;  // "pattern" (the stock ramp), "cell" or "rig"
  std::string joint_state_topic;
  double joint_state_timeout_ms = 500;
  sim_camera::CellViewConfig eye;  // source=cell
  sim_camera::RigViewConfig rig;   // source=rig
  std::string rig_camera;          // source=rig: which of the rig's cameras this one is
  std::string camera_info_out;     // source=rig: where its camera_info is written ("": nowhere)

  // Declares `source` and the keys of `chosen` (the value main() found on the command line):
  // the eye-in-hand view and the rig both declare cell.*, model_file and render.*, and a key
  // of the other mode must be refused as unknown, not taken silently.
  void declare(runtime::Parameters& p, const std::string& chosen);

  bool renders() const { return source == "cell" || source == "rig"; }
  // The rendered camera: the camera_info file's (cell) or the rig's (rig). Throws
  // std::runtime_error naming the file or the key.
  geometry::CameraIntrinsics intrinsics() const;
};

// The source chosen before any parameter is declared: the last `--set source=...`, else --cell,
// else a top-level `source:` of the config file, else "pattern". Throws std::runtime_error if
// --cell contradicts `--set source` or the file cannot be read.
std::string chosen_source(const std::string& config_file, const std::vector<std::string>& overrides,
                          bool cell_flag);

struct DdsOptions {
  std::string name;
  int domain_id = -1;
  std::string profiles_file;
};

class CellFrameSource {
 public:
  // Loads the model (and the patch layout) and the camera, writes the rig camera's camera_info
  // when asked, joins the DDS domain; throws std::runtime_error naming the file, the key or the
  // DDS entity that failed.
  CellFrameSource(const CellSourceConfig& config, const DdsOptions& dds);
  ~CellFrameSource();
  CellFrameSource(const CellFrameSource&) = delete;
  CellFrameSource& operator=(const CellFrameSource&) = delete;

  // Valid while this object lives. Until the first joint state every frame is black.
  FrameSource frame_source();
  // Heartbeat with fps, render_ms and the exposures skipped; call about once a second.
  void report(std::uint64_t frames_served, std::uint64_t exposures_skipped);
  // "the eye-in-hand view" or "rig camera left", for the start-up line.
  std::string describe() const;

 private:
  using Clock = std::chrono::steady_clock;
  void fill(std::uint8_t* data, int width, int height, std::size_t stride);
  cv::Mat render(const sim_camera::CellJoints& joints);  // the fake camera's thread alone

  CellSourceConfig config_;
  std::optional<sim_camera::EyeInHandView> eye_;  // source=cell
  std::optional<sim_camera::RigView> rig_;        // source=rig
  std::size_t rig_index_ = 0;
  runtime::Participant participant_;
  runtime::HealthReporter health_;
  sim_camera::JointInbox joints_;

  std::mutex mutex_;
  double render_ms_sum_ = 0;
  std::uint64_t rendered_ = 0;
  std::uint64_t frames_at_report_ = 0;
  Clock::time_point last_report_ = Clock::now();

  std::optional<sim_camera::WorldDisplacements> world_;  // source=rig: OP_SIM_DISPLACE

  std::unique_ptr<runtime::Subscriber<msg::JointState>> joint_sub_;  // last: calls into the above
  std::unique_ptr<runtime::Subscriber<msg::OperatorCommand>> command_sub_;
};

}  // namespace vigor::gige_sim
