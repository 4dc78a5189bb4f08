#pragma once
// A GigE Vision camera on this host, served by Aravis' ArvGvFakeCamera (the real GVCP/GVSP
// protocol on UDP port 3956 of `address`), whose frames come from a FrameSource: the diagonal
// ramp test pattern by default, or (gige_sim --cell, source=rig) the scene renderer's view of
// the cell. Free running, each frame is stamped with its exposure instant: the multiple of the
// frame period on this host's system clock that it was made for (one grid for every camera at
// that rate, as a hardware trigger gives).

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

namespace vigor::runtime {
class Parameters;
}

namespace vigor::gige_sim {

// Fills one Mono8 frame of `width` x `height` pixels, `stride` bytes per row. Runs on the fake
// camera's thread: it must be done before the frame period ends for the rate to hold.
using FrameSource = std::function<void(std::uint64_t frame_index, std::uint8_t* data, int width,
                                       int height, std::size_t stride)>;

FrameSource diagonal_ramp_source();

struct SimulatedCameraConfig {
  std::string address = "127.0.0.1";  // an address of a local interface
  std::string serial = "VIGOR-SIM";
  int width = 640;  // sensor width; the client may read a smaller region
  int height = 480;
  std::string pixel_format = "Mono8";
  double frame_rate_hz = 30.0;
  double packet_loss_per_thousand = 0.0;  // GVSP packets dropped on purpose
};

void declare_parameters(runtime::Parameters& parameters, SimulatedCameraConfig& config,
                        const std::string& prefix = "");

class SimulatedGigeCamera {
 public:
  // Starts serving at once; throws std::runtime_error if the address is not local or its GVCP
  // port is taken, or the configuration is out of range.
  SimulatedGigeCamera(SimulatedCameraConfig config, FrameSource source = diagonal_ramp_source());
  ~SimulatedGigeCamera();
  SimulatedGigeCamera(const SimulatedGigeCamera&) = delete;
  SimulatedGigeCamera& operator=(const SimulatedGigeCamera&) = delete;

  const SimulatedCameraConfig& config() const { return config_; }
  std::uint64_t frames_rendered() const { return frames_rendered_.load(); }
  // Free running: instants of the exposure grid with no frame (the previous frame took longer
  // than the period to fill and send).
  std::uint64_t exposures_skipped() const { return exposures_skipped_.load(); }

 private:
  static void fill(void* buffer, void* self, std::uint32_t exposure_us, std::uint32_t gain,
                   std::uint32_t pixel_format);
  // Sets the buffer's timestamp to the exposure instant (see the definition). The fake camera's
  // thread alone.
  void stamp_exposure(void* buffer);

  SimulatedCameraConfig config_;
  FrameSource source_;
  void* gv_fake_camera_ = nullptr;  // ArvGvFakeCamera*, kept out of this header
  std::atomic<std::uint64_t> frames_rendered_{0};
  std::atomic<std::uint64_t> exposures_skipped_{0};
  std::uint64_t last_exposure_ns_ = 0;  // stamp_exposure() alone
};

}  // namespace vigor::gige_sim
