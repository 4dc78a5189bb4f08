#include "vigor/gige_sim/simulated_camera.hpp"

#include <arpa/inet.h>
#include <arv.h>
#include <ifaddrs.h>
#include <netinet/in.h>
#include <spdlog/spdlog.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <vigor/runtime/parameters.hpp>

#include "vigor/gige_sim/test_pattern.hpp"

namespace vigor::gige_sim {

namespace {

// Largest sensor served; the fake camera's GenICam takes Width/Height up to SensorWidth/Height.
constexpr int kMaxSide = 8192;

void write_register(ArvFakeCamera* camera, guint32 address, guint32 value, const char* what) {
  if (!arv_fake_camera_write_register(camera, address, value)) {
    throw std::runtime_error(std::string("gige_sim: cannot set the fake camera's ") + what +
                             " register to " + std::to_string(value));
  }
}

void validate(const SimulatedCameraConfig& c) {
  const auto fail = [](const std::string& what) { throw std::runtime_error("gige_sim: " + what); };
  if (c.width < 1 || c.width > kMaxSide || c.height < 1 || c.height > kMaxSide) {
    fail("width x height " + std::to_string(c.width) + "x" + std::to_string(c.height) +
         " out of range, expected 1.." + std::to_string(kMaxSide));
  }
  if (c.pixel_format != "Mono8")
    fail("pixel_format '" + c.pixel_format + "': only Mono8 is served");
  // The fake camera's frame period register is in microseconds, at least 1000 (GenICam Min).
  if (!(c.frame_rate_hz >= 0.1 && c.frame_rate_hz <= 1000.0)) {
    fail("frame_rate " + std::to_string(c.frame_rate_hz) + " Hz out of range, expected 0.1..1000");
  }
  if (!(c.packet_loss_per_thousand >= 0.0 && c.packet_loss_per_thousand <= 1000.0)) {
    fail("packet_loss_per_thousand " + std::to_string(c.packet_loss_per_thousand) +
         " out of range, expected 0..1000");
  }
  if (c.serial.empty() || c.serial.size() >= 16) {
    fail("serial '" + c.serial + "': expected 1 to 15 characters (GigE Vision bootstrap field)");
  }
}

// Aravis binds its GVCP socket with SO_REUSEADDR, so a second camera on the same address would
// start and the two would share the port's traffic: look in /proc/net/udp first.
bool gvcp_port_taken(const std::string& address) {
  in_addr parsed{};
  if (inet_pton(AF_INET, address.c_str(), &parsed) != 1) return false;
  char local[32];
  // The kernel prints the address as the hex of its in-memory (network order) 32-bit value.
  std::snprintf(local, sizeof local, " %08X:0F74 ", parsed.s_addr);
  std::ifstream in("/proc/net/udp");
  std::string line;
  while (std::getline(in, line)) {
    if (line.find(local) != std::string::npos) return true;
  }
  return false;
}

// Whether an interface of this host has `address` as its own (Aravis' own check fails without
// saying why). Linux routes all of 127.0.0.0/8 to lo, but only 127.0.0.1 is lo's address unless
// more are added, and the fake camera binds an interface's address (Aravis 0.8.26 looks the
// interface up by it).
bool interface_has_address(const std::string& address) {
  in_addr wanted{};
  // Not an IPv4 address: an interface name ("lo"), which Aravis looks up itself.
  if (inet_pton(AF_INET, address.c_str(), &wanted) != 1) return true;
  ifaddrs* list = nullptr;
  if (getifaddrs(&list) != 0) return true;  // cannot tell: let Aravis decide
  bool found = false;
  for (const ifaddrs* i = list; i != nullptr && !found; i = i->ifa_next) {
    if (i->ifa_addr == nullptr || i->ifa_addr->sa_family != AF_INET) continue;
    found = reinterpret_cast<const sockaddr_in*>(i->ifa_addr)->sin_addr.s_addr == wanted.s_addr;
  }
  freeifaddrs(list);
  return found;
}

}  // namespace

FrameSource diagonal_ramp_source() {
  return [](std::uint64_t frame_index, std::uint8_t* data, int width, int height,
            std::size_t stride) { fill_diagonal_ramp(frame_index, data, width, height, stride); };
}

void declare_parameters(runtime::Parameters& p, SimulatedCameraConfig& c,
                        const std::string& prefix) {
  const auto key = [&](const char* name) { return prefix + name; };
  p.declare(key("address"), c.address, "127.0.0.1",
            "local interface address to serve on (GVCP port 3956)");
  p.declare(key("serial"), c.serial, "VIGOR-SIM", "serial number the camera reports");
  p.declare(key("width"), c.width, 640, "sensor width in pixels", {1, kMaxSide});
  p.declare(key("height"), c.height, 480, "sensor height in pixels", {1, kMaxSide});
  p.declare(key("pixel_format"), c.pixel_format, "Mono8", "pixel format served", {"Mono8"});
  p.declare(key("frame_rate"), c.frame_rate_hz, 30.0, "frames per second", {0.1, 1000.0});
  p.declare(key("packet_loss_per_thousand"), c.packet_loss_per_thousand, 0.0,
            "GVSP packets dropped on purpose, per thousand", {0.0, 1000.0});
}

SimulatedGigeCamera::SimulatedGigeCamera(SimulatedCameraConfig config, FrameSource source)
    : config_(std::move(config)), source_(std::move(source)) {
  validate(config_);
  if (!source_) throw std::runtime_error("gige_sim: no frame source");
  if (!interface_has_address(config_.address)) {
    std::string hint;
    if (config_.address.rfind("127.", 0) == 0) {
      hint =
          " (127.0.0.0/8 is routed to lo, but only the addresses lo carries can be served: add "
          "it with `ip addr add " +
          config_.address + "/8 dev lo` as root, or run in a network namespace that has it)";
    }
    throw std::runtime_error("gige_sim: cannot serve on '" + config_.address +
                             "': no interface of this host has that address" + hint);
  }
  if (gvcp_port_taken(config_.address)) {
    throw std::runtime_error("gige_sim: cannot serve on '" + config_.address +
                             "': another camera already listens on its GVCP port 3956");
  }
  ArvGvFakeCamera* gv =
      arv_gv_fake_camera_new_full(config_.address.c_str(), config_.serial.c_str(), nullptr);
  if (gv == nullptr || !arv_gv_fake_camera_is_running(gv)) {
    if (gv != nullptr) g_object_unref(gv);
    throw std::runtime_error("gige_sim: cannot serve a GigE Vision camera on '" + config_.address +
                             "': no local interface has that address, or another camera already "
                             "listens on its GVCP port 3956");
  }
  gv_fake_camera_ = gv;
  g_object_set(gv, "gvsp-lost-ratio", config_.packet_loss_per_thousand / 1000.0, nullptr);

  ArvFakeCamera* camera = arv_gv_fake_camera_get_fake_camera(gv);
  const auto w = static_cast<guint32>(config_.width);
  const auto h = static_cast<guint32>(config_.height);
  write_register(camera, ARV_FAKE_CAMERA_REGISTER_SENSOR_WIDTH, w, "SensorWidth");
  write_register(camera, ARV_FAKE_CAMERA_REGISTER_SENSOR_HEIGHT, h, "SensorHeight");
  write_register(camera, ARV_FAKE_CAMERA_REGISTER_WIDTH, w, "Width");
  write_register(camera, ARV_FAKE_CAMERA_REGISTER_HEIGHT, h, "Height");
  write_register(camera, ARV_FAKE_CAMERA_REGISTER_ACQUISITION_FRAME_PERIOD_US,
                 static_cast<guint32>(1e6 / config_.frame_rate_hz + 0.5), "AcquisitionFramePeriod");
  arv_fake_camera_set_fill_pattern(
      camera, reinterpret_cast<ArvFakeCameraFillPattern>(&SimulatedGigeCamera::fill), this);
  spdlog::info("gige_sim: serving '{}' on {}:3956, {}x{} {} at {} Hz, {} per thousand packets lost",
               config_.serial, config_.address, config_.width, config_.height, config_.pixel_format,
               config_.frame_rate_hz, config_.packet_loss_per_thousand);
}

SimulatedGigeCamera::~SimulatedGigeCamera() {
  auto* gv = static_cast<ArvGvFakeCamera*>(gv_fake_camera_);
  // Back to the built-in pattern before `this` goes, then stop the camera's thread.
  arv_fake_camera_set_fill_pattern(arv_gv_fake_camera_get_fake_camera(gv), nullptr, nullptr);
  g_object_unref(gv);
}

// The frame's GigE Vision timestamp is its exposure instant. Free running, the fake camera
// wakes for each frame at the next multiple of its frame period on the system clock
// (g_get_real_time in Aravis 0.8.26) and stamps the buffer with the time it woke, which is that
// multiple plus the scheduler's delay. The multiple itself is the exposure instant: it is the
// same instant in every process of this host (and across hosts whose clocks PTP keeps together),
// so two simulated cameras at one frame rate expose on one grid and stamp a pair alike, as a
// hardware-triggered pair of PTP cameras does. Triggered frames keep the time of their trigger.
void SimulatedGigeCamera::stamp_exposure(void* buffer_ptr) {
  auto* buffer = static_cast<ArvBuffer*>(buffer_ptr);
  ArvFakeCamera* camera =
      arv_gv_fake_camera_get_fake_camera(static_cast<ArvGvFakeCamera*>(gv_fake_camera_));
  guint32 trigger_mode = 0, period_us = 0;
  if (!arv_fake_camera_read_register(camera, ARV_FAKE_CAMERA_REGISTER_TRIGGER_MODE,
                                     &trigger_mode) ||
      !arv_fake_camera_read_register(camera, ARV_FAKE_CAMERA_REGISTER_ACQUISITION_FRAME_PERIOD_US,
                                     &period_us) ||
      trigger_mode != 0 || period_us == 0) {
    return;
  }
  const guint64 period_ns = static_cast<guint64>(period_us) * 1000;
  const guint64 woke_ns = arv_buffer_get_timestamp(buffer);
  const guint64 exposure_ns = woke_ns - woke_ns % period_ns;
  arv_buffer_set_timestamp(buffer, exposure_ns);
  // A frame that took longer than the period (its fill, on a busy host) makes the fake camera
  // miss the next instants: counted, since the other camera of a pair exposes at them alone. A
  // gap of a second or more is the acquisition stopped and started again, not a skip.
  if (last_exposure_ns_ != 0 && exposure_ns > last_exposure_ns_ + period_ns &&
      exposure_ns < last_exposure_ns_ + 1'000'000'000) {
    exposures_skipped_.fetch_add((exposure_ns - last_exposure_ns_) / period_ns - 1);
  }
  last_exposure_ns_ = exposure_ns;
}

void SimulatedGigeCamera::fill(void* buffer_ptr, void* self_ptr, std::uint32_t /*exposure_us*/,
                               std::uint32_t /*gain*/, std::uint32_t pixel_format) {
  auto* self = static_cast<SimulatedGigeCamera*>(self_ptr);
  auto* buffer = static_cast<ArvBuffer*>(buffer_ptr);
  if (buffer == nullptr || pixel_format != ARV_PIXEL_FORMAT_MONO_8) return;
  // Inside this callback arv_buffer_get_data reports size 0 (Aravis 0.8.26): the image is
  // width x height Mono8 bytes, checked by the fake camera against its buffer before calling us.
  const int width = arv_buffer_get_image_width(buffer);
  const int height = arv_buffer_get_image_height(buffer);
  auto* data = static_cast<std::uint8_t*>(const_cast<void*>(arv_buffer_get_data(buffer, nullptr)));
  if (data == nullptr || width <= 0 || height <= 0) return;
  self->stamp_exposure(buffer);
  try {
    self->source_(arv_buffer_get_frame_id(buffer), data, width, height,
                  static_cast<std::size_t>(width));
  } catch (const std::exception& e) {
    spdlog::error("gige_sim: frame source failed on frame {}: {}", arv_buffer_get_frame_id(buffer),
                  e.what());
  }
  self->frames_rendered_.fetch_add(1);
}

}  // namespace vigor::gige_sim
