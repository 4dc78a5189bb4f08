// vigor-gige-sim: a simulated GigE Vision camera on a local address, served through Aravis'
// ArvGvFakeCamera, showing the diagonal ramp test pattern. Flags -i/-s/-r match the stock
// arv-fake-gv-camera so that either can be the protocol peer of a test.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>
#include <thread>
#include <vigor/gige_sim/simulated_camera.hpp>
#include <vigor/runtime/parameters.hpp>

namespace {
std::atomic<bool> g_stop{false};
void request_stop(int /*signal*/) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  vigor::gige_sim::SimulatedCameraConfig config;
  vigor::runtime::Parameters parameters("gige_sim");
  vigor::gige_sim::declare_parameters(parameters, config);

  CLI::App app{
      "vigor-gige-sim: a GigE Vision camera on a local address (Aravis ArvGvFakeCamera) "
      "serving a Mono8 diagonal ramp test pattern"};
  std::string config_file;
  std::vector<std::string> overrides;
  bool print_defaults = false;
  std::string address, serial;
  int width = 0, height = 0;
  double frame_rate = 0.0, loss = -1.0;
  app.add_option("-c,--config", config_file, "YAML parameter file")->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "parameter override key=value (repeatable)");
  app.add_option("-i,--address", address, "local interface address (default 127.0.0.1)");
  app.add_option("-s,--serial", serial, "serial number (default VIGOR-SIM)");
  app.add_option("--width", width, "sensor width (default 640)");
  app.add_option("--height", height, "sensor height (default 480)");
  app.add_option("--frame-rate", frame_rate, "frames per second (default 30)");
  app.add_option("-r,--packet-loss", loss, "GVSP packets lost per thousand (default 0)");
  app.add_flag("--print-defaults", print_defaults, "print the parameters as YAML, then exit");
  CLI11_PARSE(app, argc, argv);

  if (print_defaults) {
    std::cout << parameters.defaults_as_yaml();
    return 0;
  }
  try {
    if (!config_file.empty()) parameters.load_file(config_file);
    for (const auto& o : overrides) parameters.set_override(o);
    if (!address.empty()) config.address = address;
    if (!serial.empty()) config.serial = serial;
    if (width > 0) config.width = width;
    if (height > 0) config.height = height;
    if (frame_rate > 0.0) config.frame_rate_hz = frame_rate;
    if (loss >= 0.0) config.packet_loss_per_thousand = loss;

    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
    vigor::gige_sim::SimulatedGigeCamera camera(config);
    std::cout << "vigor-gige-sim: serving " << config.serial << " on " << config.address
              << ":3956, " << config.width << "x" << config.height << " " << config.pixel_format
              << " at " << config.frame_rate_hz << " Hz" << std::endl;
    while (!g_stop) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    std::cout << "vigor-gige-sim: stopped after " << camera.frames_rendered() << " frames"
              << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
