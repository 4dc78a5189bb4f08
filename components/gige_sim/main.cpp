// gige_sim: a simulated GigE Vision camera on a local address, served through Aravis'
// ArvGvFakeCamera. By default it shows the diagonal ramp test pattern; with --cell (parameter
// source: cell) it subscribes robot/joint_state and every frame is the eye-in-hand camera's view
// of the simulated cell (vigor_sim_camera), so the eye-in-hand demo runs through the real GigE
// Vision stack; with source=rig it is one camera of the fixed stereo rig (rig.camera), and two
// instances on two addresses are the rig through GigE Vision. Flags -i/-s/-r match the stock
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

#include "cell_frame_source.hpp"

namespace {
std::atomic<bool> g_stop{false};
void request_stop(int /*signal*/) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "gige_sim: a GigE Vision camera on a local address (Aravis ArvGvFakeCamera) "
      "serving a Mono8 diagonal ramp test pattern, or with --cell the simulated eye-in-hand "
      "camera's view of the cell rendered from robot/joint_state, or with --set source=rig one "
      "camera of the fixed stereo rig (--set rig.camera=left|right)"};
  std::string config_file;
  std::vector<std::string> overrides;
  bool print_defaults = false;
  bool cell_flag = false;
  std::string address, serial, name = "gige_sim", dds_profiles;
  int width = 0, height = 0, domain = -1;
  double frame_rate = 0.0, loss = -1.0;
  app.add_option("-c,--config", config_file, "YAML parameter file")->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "parameter override key=value (repeatable)");
  app.add_option("-i,--address", address, "local interface address (default 127.0.0.1)");
  app.add_option("-s,--serial", serial, "serial number (default VIGOR-SIM)");
  app.add_option("--width", width,
                 "sensor width (default 640; with --cell the camera_info's, source=rig the rig's)");
  app.add_option(
      "--height", height,
      "sensor height (default 480; with --cell the camera_info's, source=rig the rig's)");
  app.add_option("--frame-rate", frame_rate,
                 "frames per second (default 30); cameras at one rate expose on one grid");
  app.add_option("-r,--packet-loss", loss, "GVSP packets lost per thousand (default 0)");
  app.add_flag("--cell", cell_flag,
               "render the cell from robot/joint_state (same as --set source=cell)");
  app.add_option("--name", name,
                 "instance name (DDS participant and health, with source cell or rig)");
  app.add_option("--domain", domain, "DDS domain id (default: $VIGOR_DOMAIN_ID or 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--dds-profiles", dds_profiles,
                 "Fast DDS XML profiles (default: $VIGOR_DDS_PROFILES or deploy/dds/one-host.xml)");
  app.add_flag("--print-defaults", print_defaults, "print the parameters as YAML, then exit");
  CLI11_PARSE(app, argc, argv);

  vigor::gige_sim::SimulatedCameraConfig config;
  vigor::gige_sim::CellSourceConfig cell;
  vigor::runtime::Parameters parameters("gige_sim");
  std::string chosen;
  try {
    // The source decides which keys exist (see CellSourceConfig::declare): found first.
    chosen = vigor::gige_sim::chosen_source(config_file, overrides, cell_flag);
    vigor::gige_sim::declare_parameters(parameters, config);
    cell.declare(parameters, chosen);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  if (print_defaults) {
    std::cout << parameters.defaults_as_yaml();
    return 0;
  }
  try {
    if (!config_file.empty()) parameters.load_file(config_file);
    for (const auto& o : overrides) parameters.set_override(o);
    if (cell.source != chosen) {
      throw vigor::runtime::ConfigError("source: " + cell.source + " in " + config_file +
                                        " contradicts " + chosen + " on the command line");
    }
    if (!address.empty()) config.address = address;
    if (!serial.empty()) config.serial = serial;
    if (width > 0) config.width = width;
    if (height > 0) config.height = height;
    if (frame_rate > 0.0) config.frame_rate_hz = frame_rate;
    if (loss >= 0.0) config.packet_loss_per_thousand = loss;

    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);

    std::unique_ptr<vigor::gige_sim::CellFrameSource> cell_source;
    vigor::gige_sim::FrameSource source = vigor::gige_sim::diagonal_ramp_source();
    if (cell.renders()) {
      // The sensor is the rendered camera's: a frame of another size would not match it.
      const auto k = cell.intrinsics();
      if ((width > 0 && width != k.width) || (height > 0 && height != k.height)) {
        throw std::runtime_error("--width/--height " + std::to_string(config.width) + "x" +
                                 std::to_string(config.height) +
                                 " differ from the rendered camera's " + std::to_string(k.width) +
                                 "x" + std::to_string(k.height));
      }
      config.width = k.width;
      config.height = k.height;
      cell_source = std::make_unique<vigor::gige_sim::CellFrameSource>(
          cell, vigor::gige_sim::DdsOptions{name, domain, dds_profiles});
      source = cell_source->frame_source();
    }
    vigor::gige_sim::SimulatedGigeCamera camera(config, source);
    std::cout << "gige_sim: serving " << config.serial << " on " << config.address << ":3956, "
              << config.width << "x" << config.height << " " << config.pixel_format << " at "
              << config.frame_rate_hz << " Hz"
              << (cell_source
                      ? ", rendering " + cell_source->describe() + " from " + cell.joint_state_topic
                      : "")
              << std::endl;
    auto next_beat = std::chrono::steady_clock::now();
    while (!g_stop) {
      if (cell_source && std::chrono::steady_clock::now() >= next_beat) {
        cell_source->report(camera.frames_rendered(), camera.exposures_skipped());
        next_beat += std::chrono::seconds(1);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    std::cout << "gige_sim: stopped after " << camera.frames_rendered() << " frames, "
              << camera.exposures_skipped() << " exposures skipped" << std::endl;
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}
