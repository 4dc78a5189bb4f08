// `vigor`: the one command of VIGOR-DDS. `vigor launch` is built in; every other subcommand
// `vigor NAME ...` runs the program `vigor_NAME` (dashes as underscores) from the same folder, so
// each tool stays a small program of its own (eCAL's tools are split the same way).
#include <CLI/CLI.hpp>
#include <spdlog/sinks/basic_file_sink.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>

#include "vigor/launch/launcher.hpp"
#include "vigor/runtime/logging.hpp"
#include "vigor/runtime/parameters.hpp"
#include "vigor/runtime/stop_signal.hpp"

namespace fs = std::filesystem;

namespace {

fs::path self_dir() { return fs::canonical("/proc/self/exe").parent_path(); }

// The program a subcommand runs: `vigor calibrate-camera` runs vigor_calibrate_camera.
fs::path tool_program(std::string command) {
  for (char& c : command) {
    if (c == '-') c = '_';
  }
  return self_dir() / ("vigor_" + command);
}

// The subcommands whose programs are installed beside this one, with a one-line description.
std::map<std::string, std::string> external_tools() {
  static const std::map<std::string, std::string> known = {
      {"topic", "list topics, echo samples, measure rates"},
      {"record", "record topics into an MCAP file"},
      {"play", "replay an MCAP recording"},
      {"bag", "inspect and repair recordings (info, recover)"},
      {"plot", "draw convergence, residual and latency plots from a recording"},
      {"op", "operator commands: status, arm, disarm, stop, clear, jog, move-to, teach"},
      {"track", "track a CAD model through a folder of images (offline)"},
      {"calibrate-camera", "camera intrinsics from chessboard images"},
      {"calibrate-rig", "the fixed stereo rig from the robot's control patches"},
      {"camera-probe", "list GigE Vision cameras and their features"},
  };
  std::map<std::string, std::string> found;
  for (const auto& [name, description] : known) {
    if (fs::exists(tool_program(name))) found[name] = description;
  }
  return found;
}

int launch_main(int argc, char** argv) {
  vigor::runtime::StopSignal::install();
  CLI::App app{"Start the processes of a launch file; stop them all on Ctrl-C or when a required "
               "one dies. Exit code 0 only if every process stopped cleanly.",
               "vigor launch"};
  std::vector<std::string> files;
  vigor::launch::LaunchOptions options;
  std::string log_level = "info";
  app.add_option("files", files,
                 "Launch files (YAML, see docs/launch.md); several are joined in order")
      ->required();
  app.add_option("--domain", options.domain_id, "DDS domain id, overriding the file's")
      ->check(CLI::Range(0, 232));
  app.add_option("--dds-profiles", options.dds_profiles, "Fast DDS XML profiles for every process");
  app.add_option("--log-level", log_level, "Launcher log level")->capture_default_str();
  app.add_option("--log-dir", options.log_dir,
                 "Also write each process's output to DIR/NAME.log and the launcher's own log to "
                 "DIR/launcher.log");
  // One value per --show (comma-separated names), so that the launch files after it stay files.
  app.add_option("--show", options.shown,
                 "Print the output of these processes only (comma-separated names; default: "
                 "every process)")
      ->expected(1)
      ->allow_extra_args(false)
      ->take_all()
      ->delimiter(',');
  app.add_flag("--summary", options.summary,
               "Print the launch's progress, one line per step, instead of the launcher's log "
               "(warnings and errors still shown; the whole log goes to --log-dir)");
  app.add_option("--max-restarts", options.max_restarts,
                 "Every process's max_restarts, overriding the file's (a soak, a crash test)")
      ->check(CLI::Range(0, 100000));
  app.add_option("--takeover-wait", options.takeover_wait_s,
                 "Seconds to wait for this cell's processes still running on the domain (another "
                 "launch, or a killed launcher's children stopping) before refusing to start")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 600.0));
  CLI11_PARSE(app, argc, argv);
  vigor::runtime::setup_logging("launch", log_level);
  options.bin_dir = self_dir().string();
  try {
    auto lf = vigor::launch::load_launch_file(files[0], options.bin_dir);
    for (size_t i = 1; i < files.size(); ++i) {
      vigor::launch::append(lf, vigor::launch::load_launch_file(files[i], options.bin_dir));
    }
    for (const auto& name : options.shown) {
      if (std::none_of(lf.processes.begin(), lf.processes.end(),
                       [&](const auto& p) { return p.name == name; })) {
        throw vigor::runtime::ConfigError("--show: no process '" + name + "' in the launch");
      }
    }
    auto& sinks = spdlog::default_logger()->sinks();
    if (options.summary) sinks.front()->set_level(spdlog::level::warn);
    if (!options.log_dir.empty()) {
      fs::create_directories(options.log_dir);
      auto file = std::make_shared<spdlog::sinks::basic_file_sink_mt>(
          (fs::path(options.log_dir) / "launcher.log").string());
      file->set_pattern(vigor::runtime::kLogPattern);
      sinks.push_back(file);
    }
    return vigor::launch::run_launch(lf, options);
  } catch (const vigor::runtime::ConfigError& e) {
    spdlog::error("{}", e.what());
    return 2;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}

void print_usage() {
  std::cout << "VIGOR-DDS: visually guided robots over DDS.\n\n"
               "Usage: vigor <command> [args...]   (vigor <command> --help for details)\n\n"
               "Commands:\n  launch              start the processes of a launch file\n";
  for (const auto& [name, description] : external_tools()) {
    std::cout << "  " << name << std::string(name.size() < 20 ? 20 - name.size() : 1, ' ')
              << description << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    print_usage();
    return argc < 2 ? 2 : 0;
  }
  const std::string command = argv[1];
  if (command == "launch") return launch_main(argc - 1, argv + 1);
  if (!external_tools().count(command)) {
    std::cerr << "vigor: unknown command '" << command << "'\n\n";
    print_usage();
    return 2;
  }
  const fs::path tool = tool_program(command);
  std::vector<char*> args{const_cast<char*>(tool.c_str())};
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  args.push_back(nullptr);
  execv(tool.c_str(), args.data());
  std::cerr << "vigor: cannot run " << tool << ": " << strerror(errno) << "\n";
  return 1;
}
