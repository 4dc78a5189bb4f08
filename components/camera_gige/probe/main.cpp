// vigor_camera_probe: commission a GigE Vision camera. Opens it by address, serial number or
// Aravis id, prints its features, captures N frames and reports frame rate, bandwidth and losses.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <iostream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>
#include <vigor/camera_gige/gige_camera.hpp>
#include <vigor/runtime/parameters.hpp>

namespace {

using vigor::camera_gige::CameraConfig;
using vigor::camera_gige::GigeCamera;

struct Measurement {
  std::mutex mutex;
  std::condition_variable done;
  std::size_t frames = 0;
  std::size_t bytes = 0;
  std::int64_t first_ns = 0;
  std::int64_t last_ns = 0;
  std::vector<double> latency_us;
  std::string last_format;
  int width = 0;
  int height = 0;
};

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

void print_devices() {
  const auto devices = vigor::camera_gige::discover_cameras();
  if (devices.empty()) std::cout << "no GigE Vision camera discovered\n";
  for (const auto& d : devices) {
    std::cout << d.id << "  vendor=" << d.vendor << " model=" << d.model << " serial=" << d.serial
              << " address=" << d.address << "\n";
  }
}

void print_features(const GigeCamera& camera) {
  for (const auto& f : camera.features()) {
    std::cout << std::string(static_cast<std::size_t>(2 * f.depth), ' ') << f.type << " " << f.name;
    if (f.type != "Category") {
      std::cout << " [" << f.access << "]";
      if (!f.available) std::cout << " (not available)";
      if (!f.value.empty()) std::cout << " = " << f.value;
    }
    std::cout << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "vigor_camera_probe: open a GigE Vision camera (IP address, serial number or Aravis id), "
      "print its features, capture N frames and report frames/s, MB/s and failed frames."};
  CameraConfig config;
  vigor::runtime::Parameters parameters("vigor_camera_probe");
  vigor::camera_gige::declare_parameters(parameters, config);

  std::string device;
  std::string config_file;
  std::vector<std::string> overrides;
  std::vector<std::string> features;
  int frames = 100;
  double timeout_s = 0.0;
  bool list = false;
  bool show_features = false;
  bool json = false;
  bool print_defaults = false;
  bool verbose = false;
  app.add_option("-d,--device", device, "IPv4 address, serial number or Aravis device id");
  app.add_flag("-l,--list", list, "list the cameras Aravis discovers, then exit");
  app.add_flag("-f,--features", show_features, "print the camera's GenICam feature tree");
  app.add_option("-n,--frames", frames, "frames to capture (0: none)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("-t,--timeout", timeout_s,
                 "give up capturing after this many seconds (default: 5 s + 2 s per frame)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("-c,--config", config_file, "YAML file with camera parameters")
      ->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "parameter override key=value (repeatable)");
  app.add_option("-F,--feature", features, "GenICam feature Name=Value set last (repeatable)");
  app.add_option("--pixel-format", config.pixel_format, "PixelFormat (Mono8, Mono16, BayerRG8...)");
  app.add_option("--width", config.width, "region of interest width");
  app.add_option("--height", config.height, "region of interest height");
  app.add_option("--frame-rate", config.frame_rate_hz, "AcquisitionFrameRate in Hz");
  app.add_option("--exposure", config.exposure_us, "exposure time in microseconds");
  app.add_option("--packet-size", config.packet_size, "GVSP packet size; 0 negotiates");
  app.add_flag("--json", json, "print the result as one JSON object");
  app.add_flag("--print-defaults", print_defaults,
               "print the camera parameters as YAML, then exit");
  app.add_flag("-v,--verbose", verbose, "debug logging");
  CLI11_PARSE(app, argc, argv);

  spdlog::set_level(verbose ? spdlog::level::debug : spdlog::level::warn);
  if (print_defaults) {
    std::cout << parameters.defaults_as_yaml();
    return 0;
  }
  try {
    if (list) {
      print_devices();
      return 0;
    }
    // Command-line shortcuts win over the file: keep them while the file loads.
    const CameraConfig from_flags = config;
    if (!config_file.empty()) parameters.load_file(config_file);
    for (const auto& o : overrides) parameters.set_override(o);
    if (!from_flags.pixel_format.empty()) config.pixel_format = from_flags.pixel_format;
    if (from_flags.width != 0) config.width = from_flags.width;
    if (from_flags.height != 0) config.height = from_flags.height;
    if (from_flags.frame_rate_hz != 0.0) config.frame_rate_hz = from_flags.frame_rate_hz;
    if (from_flags.exposure_us != 0.0) config.exposure_us = from_flags.exposure_us;
    if (from_flags.packet_size != 0) config.packet_size = from_flags.packet_size;
    if (!device.empty()) config.device = device;
    for (const auto& f : features) config.features += (config.features.empty() ? "" : " ") + f;

    GigeCamera camera(config);
    const auto info = camera.device_info();
    if (!json) {
      std::cout << "camera " << info.id << ": " << info.vendor << " " << info.model << ", serial "
                << info.serial << ", address " << info.address << ", packet size "
                << camera.packet_size() << " B, payload " << camera.payload_bytes() << " B\n";
    }
    if (show_features) print_features(camera);
    if (frames == 0) return 0;

    Measurement m;
    m.latency_us.reserve(static_cast<std::size_t>(frames));
    camera.start([&](const vigor::camera_gige::FrameView& frame) {
      const std::int64_t now = now_ns();
      std::lock_guard lock(m.mutex);
      if (m.frames >= static_cast<std::size_t>(frames)) return;
      if (m.frames == 0) m.first_ns = now;
      m.last_ns = now;
      ++m.frames;
      m.bytes += frame.size;
      m.latency_us.push_back(static_cast<double>(now - frame.host_timestamp_ns) / 1e3);
      m.width = frame.width;
      m.height = frame.height;
      m.last_format = frame.encoding;
      if (m.frames == static_cast<std::size_t>(frames)) m.done.notify_all();
    });
    const double limit = timeout_s > 0.0 ? timeout_s : 5.0 + 2.0 * frames;
    {
      std::unique_lock lock(m.mutex);
      m.done.wait_for(lock, std::chrono::duration<double>(limit),
                      [&] { return m.frames >= static_cast<std::size_t>(frames); });
    }
    // Let the statistics catch up with the last frames before reading them.
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const auto stats = camera.statistics();
    camera.stop();

    std::lock_guard lock(m.mutex);
    // Rate over the intervals between frames: N frames span N-1 periods.
    const double span_s = static_cast<double>(m.last_ns - m.first_ns) / 1e9;
    const double fps =
        m.frames > 1 && span_s > 0 ? static_cast<double>(m.frames - 1) / span_s : 0.0;
    const double mbps = m.frames > 1 && span_s > 0 ? static_cast<double>(m.bytes) * (m.frames - 1) /
                                                         m.frames / span_s / 1e6
                                                   : 0.0;
    nlohmann::json result = {{"camera", info.id},
                             {"width", m.width},
                             {"height", m.height},
                             {"encoding", m.last_format},
                             {"frames", m.frames},
                             {"fps", fps},
                             {"MBps", mbps},
                             {"completed", stats.completed},
                             {"failed_frames", stats.failed},
                             {"underruns", stats.underruns},
                             {"resent_packets", stats.resent_packets},
                             {"missing_packets", stats.missing_packets},
                             {"rejected", stats.rejected},
                             {"latency_p50_us", percentile(m.latency_us, 0.5)},
                             {"latency_p99_us", percentile(m.latency_us, 0.99)}};
    if (json) {
      std::cout << result.dump() << "\n";
    } else {
      std::cout << "captured " << m.frames << "/" << frames << " frames " << m.width << "x"
                << m.height << " " << m.last_format << ": " << fps << " frames/s, " << mbps
                << " MB/s; completed " << stats.completed << ", failed " << stats.failed
                << ", underruns " << stats.underruns << ", resent packets " << stats.resent_packets
                << ", missing packets " << stats.missing_packets << "; host latency p50 "
                << result["latency_p50_us"].get<double>() << " us, p99 "
                << result["latency_p99_us"].get<double>() << " us\n";
    }
    if (m.frames < static_cast<std::size_t>(frames)) {
      std::cerr << "error: only " << m.frames << " of " << frames << " frames within " << limit
                << " s\n";
      return 2;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
