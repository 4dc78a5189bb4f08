// Every command the documentation shows runs as written: README.md, docs/*.md and every other
// Markdown file of the repository, each fenced `sh`/`console` block run as one bash script
// (`set -e -o pipefail`) from the repository root. Commands that need hardware or take over
// 2 minutes run as `PROGRAM [SUBCOMMAND] --help` instead; both kinds are listed below, and a
// command in neither list fails the test, so that a new or changed command is looked at.
//
// The blocks run in one scratch copy of the repository root (its folders linked, build/bin linked
// to the build's programs, build/run a real folder), README.md first, then docs/ in name order,
// then the other files: a later block may use what an earlier one made (the plot tool's example
// plots the demo recording of docs/results.md). A block whose commands all ran already is not run
// again. `vigor` and every other program are found in build/bin through PATH as well.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "markdown_commands.hpp"
#include "vigor/runtime/process.hpp"
#include "vigor/test/output_lines.hpp"
#include "vigor/test/test_env.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace vigor::docs {
namespace {

// Commands run as written.
const std::set<std::string> kRunAsWritten = {
    // docs/deployment.md: the cell driven by hand
    "export VIGOR_RUN_DIR=build/run/cell && mkdir -p $VIGOR_RUN_DIR",
    "build/bin/vigor launch deploy/cell-eye-in-hand.yaml & cell=$!",
    "build/bin/vigor op wait --component edge_tracker --stat tracking --timeout 60",
    "build/bin/vigor op status --once",
    "build/bin/vigor op teach",
    "build/bin/vigor op move-to 0.09 -0.37 -2.01 0.10 -0.66 0.16",
    "build/bin/vigor op store-position weld_start",
    "build/bin/vigor op move-to weld_start",
    "build/bin/vigor op arm",
    "build/bin/vigor op stop --reason \"inspection\"; build/bin/vigor op clear",
    "build/bin/vigor topic hz tracker/pose -n 3",
    "kill $cell; wait $cell",
    // docs/fixed-stereo.md: the cell driven by hand, and its demo
    "export VIGOR_RUN_DIR=build/run/stereo && mkdir -p $VIGOR_RUN_DIR",
    "build/bin/vigor launch deploy/cell-fixed-stereo.yaml & cell=$!",
    "build/bin/vigor op wait --component marker_tracker --stat left.visible --at-least 4 "
    "--timeout 60",
    "build/bin/vigor calibrate-rig --patches deploy/models/effector_patches.yaml --poses 8 -o "
    "$VIGOR_RUN_DIR/rig.yaml",
    "build/bin/vigor op move-to 0 -0.8798 -1.7722 0 -0.4896 0 --wait",
    "build/bin/vigor op teach --target goal_transfer",
    "build/bin/vigor op wait --component goal_transfer --stat references_taken --at-least 1 "
    "--timeout 30",
    "build/bin/vigor op move-to 0.05 -0.85 -1.72 0.08 -0.55 0.10 --wait",
    "build/bin/vigor op goal",
    "build/bin/vigor op wait --component goal_transfer --stat goal_ready --at-least 1 --timeout 30",
    "build/bin/vigor op wait --component ibvs_servo --stat converged --timeout 60",
    "mkdir -p build/run/stereo-1",
    "VIGOR_RUN_DIR=build/run/stereo-1 build/bin/vigor launch deploy/cell-fixed-stereo.yaml "
    "deploy/demo-fixed-stereo.yaml",
    // docs/launch.md
    "VIGOR_RUN_DIR=build/run/launch-example vigor launch --summary --show eye_in_hand_demo "
    "--log-dir build/run/launch-example deploy/cell-eye-in-hand.yaml deploy/demo-eye-in-hand.yaml",
    // docs/results.md (and results-history.md, the same commands)
    "build/bin/vigor_bench_transport --json --domain 81",
    "build/bin/vigor_experiment eye_in_hand_repeatability --json",
    "build/bin/vigor_experiment eye_in_hand_turntable --json",
    "mkdir -p build/run/demo-1",
    "VIGOR_RUN_DIR=build/run/demo-1 build/bin/vigor launch deploy/cell-eye-in-hand.yaml "
    "deploy/demo-eye-in-hand.yaml",
    "build/bin/vigor_experiment stop_latency --json",
    "mkdir -p build/run/gige-1",
    "VIGOR_RUN_DIR=build/run/gige-1 build/bin/vigor launch deploy/cell-eye-in-hand-gige.yaml "
    "deploy/demo-eye-in-hand.yaml",
    "build/bin/vigor_experiment tracker_jitter --json",
    "build/bin/vigor_experiment tracker_sequence --json",
    "build/bin/vigor_experiment tracker_intrinsics --json",
    "build/bin/vigor_bench_record --json --duration 20",
    "build/bin/vigor plot build/run/demo-1/demo.mcap --out plots",
    "build/bin/vigor_bench_crc32",
    "build/bin/vigor_experiment fixed_marker_precision --json",
    "build/bin/vigor_experiment fixed_repeatability --json",
    "build/bin/vigor_experiment fixed_stereo_vs_mono --json",
    "build/bin/vigor_experiment fixed_homography_convergence --json",
    "build/bin/vigor_experiment tracker_speed_limit --json",
    // components/plot_tool/README.md
    "vigor plot build/run/demo-*/demo.mcap --out build/run/plots --log-error",
};

// Commands run with --help instead, and why.
const std::map<std::string, std::string> kHelpInstead = {
    // README.md
    {"deploy/demo.sh",
     "installs packages and builds the whole tree first (the tree these tests run from)"},
    {"deploy/test.sh", "builds the tree and runs every test, this one included"},
    // docs/results.md
    {"build/bin/vigor_experiment tracker_vs_visp --json",
     "needs the optional ViSP build (VIGOR_WITH_VISP=1); 2 min 17 s on a loaded machine"},
    {"build/bin/vigor_experiment tracker_groundtruth --json",
     "needs ViSP's reference data (visp-images-data, 225 MB, an opt-in: VIGOR_WITH_VISP=1)"},
    {"build/bin/vigor_experiment tracker_real_video --json",
     "needs ViSP's reference data (visp-images-data, 225 MB, an opt-in: VIGOR_WITH_VISP=1)"},
    {"build/bin/vigor_bench_record --json", "two cases of 60 s each: over 2 minutes"},
    {"build/bin/vigor_bench_camera --json",
     "a benchmark: it exits 1 when a rate it tries is not sustained, which depends on the "
     "machine's load (2048x2048 at 20 Hz once failed beside the other tests)"},
    {"build/bin/vigor_experiment crash_recovery --json",
     "500 kills 3-6 s apart and 20 launcher restarts: about 45 minutes (its short form is "
     "tests/experiments/test_crash_recovery)"},
    {"build/bin/vigor_experiment control_jitter --json", "two cases of 60 s each: over 2 minutes"},
    {"build/bin/vigor_experiment two_host_faults --json --runs 3",
     "nine faults three times on the cell across two network namespaces (root): about 7 "
     "minutes (its short form is tests/two_host_cell/test_two_host_faults)"},
    // docs/topics.md
    {"CYCLONEDDS_URI='<General><Interfaces><NetworkInterface name=\"lo\" multicast=\"true\"/>"
     "</Interfaces></General>' build/bin/vigor_cyclone_echo --domain 0 --topic tracker/pose "
     "--type TrackedPose --count 5",
     "reads a running cell on domain 0 (deploy/cell-eye-in-hand.yaml): "
     "tests/interop/test_cyclone_interop runs it against one"},
    {"build/bin/vigor_bench_two_host --json",
     "makes network namespaces (root) and runs three cases of 10 s; its short form is "
     "tests/bench/two_host/test_bench_two_host"},
    {"build/bin/vigor_experiment fixed_loop_rate --json",
     "three rates of 20 s each with five processes started for each: over a minute, and its "
     "figures depend on the load"},
    {"VIGOR_RUN_DIR=build/run/soak build/bin/vigor launch deploy/cell-eye-in-hand.yaml "
     "deploy/soak-eye-in-hand.yaml",
     "holds the armed cell for 10 minutes"},
    // components/camera_gige/README.md
    {"vigor_camera_probe --list", "searches the network for GigE Vision cameras"},
    {"vigor_camera_probe -d 192.168.10.20 --features -n 0", "needs a camera at that address"},
    {"vigor_camera_probe -d GV01 -n 300 --packet-size 8192 --json", "needs the camera GV01"},
    {"vigor_camera_probe -c camera.yaml --set gev.socket_buffer_bytes=8000000 -F GainAuto=Off",
     "needs the camera of camera.yaml"},
};

constexpr auto kRunTimeout = 300s;  // per command: 2 minutes nominal, slack for a loaded host
constexpr auto kHelpTimeout = 30s;

// README.md, then docs/ by name, then every other Markdown file by path (build trees, .git and
// node_modules left out).
std::vector<fs::path> markdown_files(const fs::path& root) {
  std::vector<fs::path> docs, others;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator();
       ++it) {
    const std::string name = it->path().filename().string();
    if (it->is_directory() &&
        (name.rfind("build", 0) == 0 || name[0] == '.' || name == "node_modules")) {
      it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file() || it->path().extension() != ".md") continue;
    const fs::path relative = fs::relative(it->path(), root);
    if (relative == "README.md") continue;
    (relative.begin()->string() == "docs" ? docs : others).push_back(relative);
  }
  std::sort(docs.begin(), docs.end());
  std::sort(others.begin(), others.end());
  std::vector<fs::path> files = {"README.md"};
  files.insert(files.end(), docs.begin(), docs.end());
  files.insert(files.end(), others.begin(), others.end());
  return files;
}

MarkdownCode all_code() {
  const fs::path root = test::source_dir();
  MarkdownCode all;
  for (const auto& file : markdown_files(root)) {
    std::ifstream in(root / file);
    std::stringstream text;
    text << in.rdbuf();
    auto code = extract_code(file.string(), text.str());
    all.problems.insert(all.problems.end(), code.problems.begin(), code.problems.end());
    all.blocks.insert(all.blocks.end(), code.blocks.begin(), code.blocks.end());
  }
  return all;
}

std::vector<CodeBlock> blocks_with_commands() {
  if (!std::getenv("VIGOR_SOURCE_DIR")) return {};  // listed without ctest: nothing to run
  std::vector<CodeBlock> blocks;
  for (auto& b : all_code().blocks) {
    if (!b.commands.empty()) blocks.push_back(std::move(b));
  }
  return blocks;
}

// The repository root with build/bin pointing at the programs under test and a build/run of its
// own, so that what the commands write stays out of the source tree.
class Scratch : public ::testing::Environment {
 public:
  static fs::path dir() { return dir_; }
  void SetUp() override {
    if (!std::getenv("VIGOR_SOURCE_DIR")) return;
    dir_ = fs::temp_directory_path() / ("vigor_doc_commands_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "build" / "run");
    for (const auto& entry : fs::directory_iterator(test::source_dir())) {
      const std::string name = entry.path().filename().string();
      if (name.rfind("build", 0) == 0 || name == ".git") continue;
      fs::create_directory_symlink(entry.path(), dir_ / name);
    }
    fs::create_directory_symlink(test::bin_dir(), dir_ / "build" / "bin");
  }
  void TearDown() override {
    if (dir_.empty()) return;
    if (::testing::UnitTest::GetInstance()->Passed()) {
      fs::remove_all(dir_);  // links are removed, not followed
    } else {
      std::printf("doc commands: scratch folder kept in %s\n", dir_.c_str());
    }
  }

 private:
  static inline fs::path dir_;
};
[[maybe_unused]] const auto* const kScratch = ::testing::AddGlobalTestEnvironment(new Scratch);

std::set<std::string>& commands_run() {
  static std::set<std::string> done;
  return done;
}

// Ends whatever the block left running in its process group (a cell started with `&`): SIGTERM,
// so that a launcher stops its own processes, then SIGKILL.
void end_process_group(pid_t group) {
  if (::kill(-group, SIGTERM) != 0) return;
  for (int i = 0; i < 200 && ::kill(-group, 0) == 0; ++i) std::this_thread::sleep_for(100ms);
  ::kill(-group, SIGKILL);
}

std::string tail(const std::string& text, size_t lines) {
  size_t pos = text.size();
  for (size_t n = 0; n <= lines && pos != std::string::npos && pos > 0; ++n) {
    pos = text.rfind('\n', pos - 1);
  }
  return pos == std::string::npos || pos >= text.size() ? text : text.substr(pos + 1);
}

TEST(DocCommands, EveryCodeBlockIsFencedWithALanguage) {
  const auto code = all_code();
  for (const auto& p : code.problems) ADD_FAILURE() << p;
  EXPECT_FALSE(code.blocks.empty());
}

TEST(DocCommands, EveryCommandIsListedAndEveryListedCommandIsShown) {
  std::set<std::string> shown;
  for (const auto& block : all_code().blocks) {
    for (const auto& c : block.commands) {
      shown.insert(c.text);
      EXPECT_TRUE(kRunAsWritten.count(c.text) + kHelpInstead.count(c.text) == 1)
          << block.file << ":" << c.line << ": `" << c.text
          << "` is in neither list of tests/docs/test_doc_commands.cpp: add it to kRunAsWritten "
             "or, if it needs hardware or takes over 2 minutes, to kHelpInstead with the reason";
    }
  }
  for (const auto& c : kRunAsWritten) {
    EXPECT_TRUE(shown.count(c)) << "kRunAsWritten: `" << c << "` is shown in no Markdown file";
  }
  for (const auto& [c, why] : kHelpInstead) {
    EXPECT_TRUE(shown.count(c)) << "kHelpInstead: `" << c << "` is shown in no Markdown file";
  }
}

class DocBlock : public ::testing::TestWithParam<CodeBlock> {};

}  // namespace

// How gtest names a block in its output.
void PrintTo(const CodeBlock& block, std::ostream* out) { *out << block.file << ":" << block.line; }

namespace {

TEST_P(DocBlock, RunsAsWritten) {
  const CodeBlock& block = GetParam();
  std::string script = "set -e -o pipefail\n";
  std::chrono::seconds timeout{0};
  bool all_ran_before = true;
  for (const auto& c : block.commands) {
    if (!commands_run().count(c.text)) all_ran_before = false;
    if (kHelpInstead.count(c.text)) {
      script += help_form(c.text) + "\n";
      timeout += kHelpTimeout;
    } else if (kRunAsWritten.count(c.text)) {
      script += c.text + "\n";
      timeout += kRunTimeout;
    } else {
      FAIL() << block.file << ":" << c.line << ": `" << c.text << "` is in neither list";
    }
  }
  if (all_ran_before) GTEST_SKIP() << "every command of this block ran in an earlier block";
  for (const auto& c : block.commands) commands_run().insert(c.text);

  test::OutputLines output;
  runtime::ProcessSpec spec;
  spec.argv = {"/bin/bash", "-c", script};
  spec.working_directory = Scratch::dir().string();
  spec.env = {{"PATH", test::bin_dir() + ":" + std::string(std::getenv("PATH"))},
              // a controller port of this test's own, as its DDS domain
              {"VIGOR_CONTROLLER_PORT", std::to_string(31000 + test::domain_id())}};
  spec.on_line = output.sink();
  runtime::ChildProcess shell(std::move(spec));
  const auto status = shell.wait_for(timeout);
  end_process_group(shell.pid());
  ASSERT_TRUE(status.has_value()) << block.file << ":" << block.line << ": still running after "
                                  << timeout.count() << " s\n"
                                  << script << "--- its output, last lines:\n"
                                  << tail(output.dump(), 60);
  EXPECT_TRUE(status->success()) << block.file << ":" << block.line << ": " << status->describe()
                                 << "\n"
                                 << script << "--- its output, last lines:\n"
                                 << tail(output.dump(), 60);
}

std::string block_name(const ::testing::TestParamInfo<CodeBlock>& info) {
  std::string name = info.param.file + "_" + std::to_string(info.param.line);
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

INSTANTIATE_TEST_SUITE_P(Markdown, DocBlock, ::testing::ValuesIn(blocks_with_commands()),
                         block_name);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(DocBlock);

}  // namespace
}  // namespace vigor::docs
