// `vigor track` as a separate process on a folder of rendered frames of the mock-up: the CSV it
// writes must follow the ground truth, and bad input must give exit code 2 naming the culprit.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <vigor/geometry/se3.hpp>
#include <vigor/scene/model.hpp>
#include <vigor/scene/renderer.hpp>

#include "run_process.hpp"
#include "scenes.hpp"

namespace vigor::experiments {
namespace {

namespace fs = std::filesystem;

constexpr int kFrames = 20;
constexpr int kWarmUp = 3;  // frames_to_confirm: INITIALISING first, by design

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  return fields;
}

class TrackCli : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() /
              ("vigor_track_cli_" + std::to_string(::getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(folder_);
    fs::create_directories(folder_ / "images");
    const scene::Model model = scene::load_model(source_path("deploy/models/ship_part.obj"));
    const geometry::CameraModel camera{geometry::CameraIntrinsics{}};
    scene::SceneRenderer renderer(model, camera, {});
    // Small motion: the camera slides 1 mm and turns 0.1 deg per frame around a mid view.
    for (int i = 0; i < kFrames; ++i) {
      const Eigen::Vector3d eye(0.17 + 0.001 * i, -0.24 + 0.0005 * i, 0.27);
      truth_.push_back(look_at(eye, {0.0, 0.0, 0.01}, 0.1 * i * std::numbers::pi / 180));
      char name[32];
      std::snprintf(name, sizeof name, "frame_%03d.png", i);
      ASSERT_TRUE(
          cv::imwrite((folder_ / "images" / name).string(), renderer.render(truth_.back()).image));
    }
    std::ofstream(folder_ / "images" / "notes.txt") << "not an image\n";
    start_ = offset_pose(truth_.front(), 5.0, 2.0);
  }
  void TearDown() override { fs::remove_all(folder_); }

  std::string pose_arguments() const {
    const Eigen::Vector3d t = start_.translation();
    const Eigen::Vector3d w = geometry::so3_log(start_.linear());
    std::ostringstream s;
    s.precision(12);
    s << t.x() << ' ' << t.y() << ' ' << t.z() << ' ' << w.x() << ' ' << w.y() << ' ' << w.z();
    return s.str();
  }
  // Empty model, camera, images: the mock-up, the eye camera, the rendered folder.
  std::string command(const std::string& pose, const std::string& extra = "",
                      std::string model = "", std::string camera = "",
                      std::string images = "") const {
    if (model.empty()) model = source_path("deploy/models/ship_part.obj");
    if (camera.empty()) camera = source_path("deploy/config/eye_camera.yaml");
    if (images.empty()) images = (folder_ / "images").string();
    return bin_dir() + "/vigor_track --model " + model + " --camera " + camera + " --init-pose " +
           pose + " --images " + images + " " + extra;
  }
  std::vector<std::vector<std::string>> read_csv(const fs::path& file) const {
    std::ifstream in(file);
    std::vector<std::vector<std::string>> rows;
    for (std::string line; std::getline(in, line);) rows.push_back(split(line));
    return rows;
  }

  fs::path folder_;
  std::vector<Eigen::Isometry3d> truth_;
  Eigen::Isometry3d start_;
};

TEST_F(TrackCli, FollowsTheRenderedSequence) {
  const fs::path csv = folder_ / "poses.csv";
  const ProcessResult run = run_process(
      command(pose_arguments(), "--out " + csv.string() + " --overlay " +
                                    (folder_ / "overlay").string() + " --progress-every 5 2>&1"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("20/20 frames"), std::string::npos) << run.output;
  const auto rows = read_csv(csv);
  ASSERT_EQ(rows.size(), kFrames + 1u);  // header + one per image; notes.txt ignored
  EXPECT_EQ(rows[0][0], "frame");
  ASSERT_EQ(rows[0].size(), 11u);
  double worst_mm = 0;
  for (int i = 0; i < kFrames; ++i) {
    const auto& row = rows[i + 1];
    ASSERT_GE(row.size(), 10u);
    char name[32];
    std::snprintf(name, sizeof name, "frame_%03d.png", i);
    EXPECT_EQ(row[0], name);
    if (i < kWarmUp) continue;
    EXPECT_EQ(row[1], "TRACKING") << row[0];
    const Eigen::Vector3d t(std::stod(row[5]), std::stod(row[6]), std::stod(row[7]));
    const double mm = 1e3 * (t - truth_[i].translation()).norm();
    const Eigen::Vector3d w(std::stod(row[2]), std::stod(row[3]), std::stod(row[4]));
    const double deg =
        geometry::so3_log(geometry::so3_exp(w) * truth_[i].linear().transpose()).norm() * 180 /
        std::numbers::pi;
    worst_mm = std::max(worst_mm, mm);
    EXPECT_LT(mm, 0.5) << row[0];
    EXPECT_LT(deg, 0.1) << row[0];
    EXPECT_GT(std::stoi(row[9]), 100) << row[0];
  }
  std::printf("{\"test\":\"track_cli\",\"worst_translation_mm\":%.5f}\n", worst_mm);
  EXPECT_TRUE(fs::exists(folder_ / "overlay" / "frame_000.png"));
  EXPECT_TRUE(fs::exists(folder_ / "overlay" / "frame_019.png"));
}

TEST_F(TrackCli, MatrixFileAndUnreadableImage) {
  const fs::path pose_file = folder_ / "start.txt";
  {
    std::ofstream out(pose_file);
    out.precision(15);
    out << "# camera_from_object\n" << start_.matrix() << "\n";
  }
  std::ofstream(folder_ / "images" / "frame_010.png", std::ios::trunc) << "garbage";
  const fs::path csv = folder_ / "poses.csv";
  const ProcessResult run =
      run_process(command(pose_file.string(), "--out " + csv.string() + " 2>&1"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const auto rows = read_csv(csv);
  ASSERT_EQ(rows.size(), kFrames + 1u);
  EXPECT_EQ(rows[11][1], "LOST");
  EXPECT_NE(rows[11].back().find("frame_010.png"), std::string::npos);
  EXPECT_EQ(rows[12][1], "TRACKING") << "the next good frame tracks on";
  EXPECT_EQ(rows[kFrames][1], "TRACKING");
}

TEST_F(TrackCli, BadInputExitsTwoNamingTheCulprit) {
  struct Case {
    std::string command, expected;
  };
  const std::vector<Case> cases = {
      {command(pose_arguments(), "", "/nonexistent/m.obj"), "/nonexistent/m.obj"},
      {command("0.1 0.2 0.3"), "six numbers"},
      {command("0 0 0.3 0 0 nan"), "rz"},
      {command("/nonexistent/pose.txt"), "/nonexistent/pose.txt"},
      {command(pose_arguments(), "", "", "/nonexistent/cam.yaml"), "/nonexistent/cam.yaml"},
      {command(pose_arguments(), "", "", "", "/nonexistent/dir"), "/nonexistent/dir"},
  };
  for (const auto& c : cases) {
    const ProcessResult run = run_process(c.command + " 2>&1");
    EXPECT_EQ(run.exit_code, 2) << c.command << "\n" << run.output;
    EXPECT_NE(run.output.find(c.expected), std::string::npos) << c.command << "\n" << run.output;
  }
  // A malformed model: refused with its file and line.
  const fs::path bad_model = folder_ / "bad.obj";
  std::ofstream(bad_model) << "v 0 0 0\nv 1 0 0\nf 1 2 7\n";
  const ProcessResult run = run_process(command(pose_arguments(), "2>&1", bad_model.string()));
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("bad.obj"), std::string::npos) << run.output;
  const ProcessResult help = run_process(bin_dir() + "/vigor_track --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("--init-pose"), std::string::npos);
}

}  // namespace
}  // namespace vigor::experiments
