// vigor plot on synthetic recordings of known content (real serialized samples written with the
// project's MCAP writer): the PNGs exist with their sizes, the data lies where it should (a
// joint step, a fault on the mode band, a residual step, the image points and their goals), the
// printed p50 latency is the synthetic one, and missing or mistyped topics are reported.
#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <vigor/msg_convert/convert.hpp>
#include <vigor/plot_tool/plot_cli.hpp>
#include <vigor/plot_tool/plots.hpp>
#include <vigor/pose_servo/pose_servo_law.hpp>

#include "synthetic_recording.hpp"
#include "vigor/test/run_command.hpp"
#include "vigor/test/test_env.hpp"

namespace vigor::plot_tool::test {
namespace {

namespace fs = std::filesystem;

constexpr double kDuration = 10.0;
constexpr double kJointStepEnd = 4.0;  // joint 1 is 10 deg off its final value before this
constexpr double kFaultAt = 7.0;
constexpr double kResidualStepAt = 6.0;
constexpr int kLostFrom = 125, kLostTo = 138;  // poses 5.00 s to 5.48 s are LOST
const std::vector<double> kFinalJoints = {0.1, -0.5, 1.2, 0.0, 0.3, 0.0};
const Color kFaultColour{40, 40, 220};
const Color kArmedColour{60, 170, 60};

// Synthetic latency of the i-th image's command: 30, 35, 40, 45, 50 ms in turn, so p50 = 40.
double latency_ms(int i) { return 30.0 + 5.0 * (i % 5); }

fs::path scratch_root() {
  return fs::temp_directory_path() / ("vigor_plot_test_" + std::to_string(::getpid()));
}

// Removes the scratch folders at the end, unless a test failed or VIGOR_PLOT_KEEP is set (the
// PNGs are then worth a look).
class ScratchCleanup : public ::testing::Environment {
 public:
  void TearDown() override {
    if (::testing::UnitTest::GetInstance()->Failed() || std::getenv("VIGOR_PLOT_KEEP")) {
      std::printf("figures kept in %s\n", scratch_root().c_str());
      return;
    }
    fs::remove_all(scratch_root());
  }
};
const auto* const kCleanup = ::testing::AddGlobalTestEnvironment(new ScratchCleanup);

fs::path scratch(const std::string& name) {
  const fs::path dir = scratch_root() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

Eigen::Isometry3d final_pose() {
  Eigen::Isometry3d e = Eigen::Isometry3d::Identity();
  e.translation() << 0.01, -0.02, 0.40;
  return e;
}

// The tracked pose converges to final_pose(): 20 mm and 5 deg off at t = 0, halving every 1.4 s.
Eigen::Isometry3d pose_at(double t) {
  const double decay = std::exp(-t / 2.0);
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();
  offset.translation() << 0.020 * decay, 0, 0;
  offset.linear() =
      Eigen::AngleAxisd(5.0 * M_PI / 180 * decay, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return offset * final_pose();
}

struct Event {
  double t;
  std::function<void(SyntheticRecording&)> write;
};

void write_full_recording(const fs::path& file) {
  std::vector<Event> events;
  for (int i = 0; i <= 1000; ++i) {  // joint states, 100 Hz
    const double t = i * 0.01;
    events.push_back({t, [t](SyntheticRecording& rec) {
                        msg::JointState m;
                        m.header().stamp_ns(at(t));
                        m.name({"j1", "j2", "j3", "j4", "j5", "j6"});
                        std::vector<double> q = kFinalJoints;
                        if (t < kJointStepEnd) q[0] += 10.0 * M_PI / 180.0;
                        m.position(q);
                        rec.write("robot/joint_state", "vigor::msg::JointState", t, m);
                      }});
  }
  for (int i = 0; i <= 200; ++i) {  // robot status, 20 Hz
    const double t = i * 0.05;
    events.push_back({t, [t](SyntheticRecording& rec) {
                        msg::RobotStatus m;
                        m.header().stamp_ns(at(t));
                        m.mode(t < 2.0        ? msg::ROBOT_DISARMED
                               : t < kFaultAt ? msg::ROBOT_ARMED
                                              : msg::ROBOT_FAULT);
                        if (t >= kFaultAt) m.stop_reason("command deadline missed");
                        rec.write("robot/status", "vigor::msg::RobotStatus", t, m);
                      }});
  }
  for (int i = 0; i <= 250; ++i) {  // tracked poses at 25 Hz, each with its commands
    const double t = i * 0.04;
    const std::int64_t image_stamp = at(t) - 20'000'000;  // exposure 20 ms before reception
    events.push_back({t, [=](SyntheticRecording& rec) {
                        msg::TrackedPose m;
                        m.header().stamp_ns(image_stamp);
                        m.header().seq(i);
                        m.image_seq(i);
                        msg_convert::set_pose(m, pose_at(t));
                        const bool lost = i >= kLostFrom && i < kLostTo;
                        m.status(lost ? msg::TRACKING_LOST : msg::TRACKING_OK);
                        if (lost) m.reason("too few nodes matched");
                        m.residual_px(i < 150 ? 1.0 : 3.0);  // kResidualStepAt
                        m.nodes_sampled(200);
                        m.nodes_matched(i < 150 ? 150 : 100);
                        m.quality(0.8);
                        rec.write("tracker/pose", "vigor::msg::TrackedPose", t, m);
                      }});
    // The command from this image, then two repeats of it (the servo's idle ticks), which the
    // latency must leave out.
    for (int repeat = 0; repeat < 3; ++repeat) {
      const double ts = t + 0.001 + 0.01 * repeat;
      events.push_back({ts, [=](SyntheticRecording& rec) {
                          msg::VelocityScrew s;
                          s.header().stamp_ns(
                              image_stamp +
                              static_cast<std::int64_t>((latency_ms(i) + 10.0 * repeat) * 1e6));
                          s.source_image_stamp_ns(image_stamp);
                          s.source_image_seq(i);
                          s.linear({0.01, 0, 0});
                          rec.write("robot/cmd_screw", "vigor::msg::VelocityScrew", ts, s);
                        }});
    }
  }
  for (int i = 0; i < 20; ++i) {  // idle zero screws from no image
    const double t = 0.0025 + i * 0.002;
    events.push_back({t, [t](SyntheticRecording& rec) {
                        msg::VelocityScrew s;
                        s.header().stamp_ns(at(t));
                        rec.write("robot/cmd_screw", "vigor::msg::VelocityScrew", t, s);
                      }});
  }
  for (int i = 0; i <= 10; ++i) {  // health at 1 Hz: the servo's error and another component
    const double t = i * 1.0 + 0.5 * (i == 10 ? -1 : 1) * 0.01;
    events.push_back({t, [t](SyntheticRecording& rec) {
                        msg::Health h;
                        h.name("pose_servo");
                        msg::KeyValue mm, deg;
                        mm.key("error_mm");
                        mm.value(20.0 * std::exp(-t / 2.0));
                        deg.key("error_deg");
                        deg.value(5.0 * std::exp(-t / 2.0));
                        h.stats({mm, deg});
                        rec.write("health", "vigor::msg::Health", t, h);
                        msg::Health other;
                        other.name("edge_tracker");
                        msg::KeyValue tracking;
                        tracking.key("tracking");
                        tracking.value(1);
                        other.stats({tracking});
                        rec.write("health", "vigor::msg::Health", t, other);
                      }});
  }
  for (int i = 0; i <= 250; ++i) {  // observed image points at 25 Hz, goals at 1 Hz
    const double t = i * 0.04;
    events.push_back({t, [t, i](SyntheticRecording& rec) {
                        msg::ImagePoints m;
                        m.camera_id("left");
                        m.image_seq(i);
                        const double decay = std::exp(-t);
                        for (std::uint32_t k = 1; k <= 4; ++k) {
                          msg::ImagePoint p;
                          p.id(k);
                          p.u(150.0 + 100.0 * k + 60.0 * decay);
                          p.v(240.0 - 40.0 * decay);
                          p.valid(true);
                          m.points().push_back(p);
                        }
                        rec.write("markers/points", "vigor::msg::ImagePoints", t, m);
                        if (i % 25 != 0) return;
                        msg::ImagePoints goal;
                        goal.camera_id("left");
                        for (std::uint32_t k = 1; k <= 4; ++k) {
                          msg::ImagePoint p;
                          p.id(k);
                          p.u(150.0 + 100.0 * k);
                          p.v(240.0);
                          p.valid(true);
                          goal.points().push_back(p);
                        }
                        rec.write("goal/points", "vigor::msg::ImagePoints", t, goal);
                      }});
  }
  events.push_back({0.0, [](SyntheticRecording& rec) {
                      msg::CameraInfo info;
                      info.width(640);
                      info.height(480);
                      rec.write("camera/left/info", "vigor::msg::CameraInfo", 0.0, info);
                    }});
  events.push_back({0.5, [](SyntheticRecording& rec) {  // an image the plots must just skip
                      msg::Image image;
                      image.width(8);
                      image.height(8);
                      image.encoding("mono8");
                      image.step(8);
                      image.data(std::vector<std::uint8_t>(64, 128));
                      rec.write("camera/eye/image", "vigor::msg::Image", 0.5, image);
                    }});
  std::stable_sort(events.begin(), events.end(),
                   [](const Event& a, const Event& b) { return a.t < b.t; });
  SyntheticRecording rec(file);
  for (const auto& e : events) e.write(rec);
  rec.close();
}

struct CommandOutput {
  int code;
  std::string out, err;
};

CommandOutput run_plot(std::vector<std::string> args) {
  args.insert(args.begin(), "vigor_plot");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  std::ostringstream out, err;
  const int code = run_plot_command(static_cast<int>(argv.size()), argv.data(), out, err);
  return {code, out.str(), err.str()};
}

// A pixel within `radius` of (x, y) close to `c` (anti-aliasing blends the edges).
bool near_colour(const cv::Mat& image, double x, double y, const Color& c, int radius = 2) {
  for (int dy = -radius; dy <= radius; ++dy) {
    for (int dx = -radius; dx <= radius; ++dx) {
      const cv::Point p(static_cast<int>(std::lround(x)) + dx,
                        static_cast<int>(std::lround(y)) + dy);
      if (p.x < 0 || p.y < 0 || p.x >= image.cols || p.y >= image.rows) continue;
      const cv::Vec3b v = image.at<cv::Vec3b>(p);
      if (std::abs(v[0] - c[0]) + std::abs(v[1] - c[1]) + std::abs(v[2] - c[2]) < 60) return true;
    }
  }
  return false;
}

// Columns of the plot area where the row at data value `y` shows colour `c`.
std::vector<int> columns_with(const cv::Mat& image, const Axes& a, double y, const Color& c) {
  std::vector<int> columns;
  const int row = static_cast<int>(std::lround(a.to_px_y(y)));
  for (int x = a.plot.x + 1; x < a.plot.x + a.plot.width - 1; ++x) {
    if (near_colour(image, x, row, c, 0)) columns.push_back(x);
  }
  return columns;
}

class PlotTool : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = scratch("full");
    file_ = dir_ / "synthetic.mcap";
    write_full_recording(file_);
  }
  static fs::path dir_, file_;
};
fs::path PlotTool::dir_, PlotTool::file_;

TEST_F(PlotTool, DecodesEveryTopicOfTheRecording) {
  const Recording r = read_recording(file_);
  EXPECT_TRUE(r.problems.empty()) << r.problems.front();
  EXPECT_NEAR(r.duration_s, kDuration, 0.05);
  EXPECT_EQ(r.joints.size(), 1001u);
  EXPECT_EQ(r.joint_names.at(0), "j1");
  EXPECT_EQ(r.poses.size(), 251u);
  EXPECT_EQ(r.screws.size(), 251u * 3 + 20);
  EXPECT_EQ(r.statuses.size(), 201u);
  EXPECT_EQ(r.servo_errors.size(), 11u);  // edge_tracker's health carries no error
  ASSERT_EQ(r.points.size(), 2u);
  EXPECT_EQ(r.image_sizes.at("left")[0], 640u);
  const auto latencies = screw_latencies(r);
  EXPECT_EQ(latencies.size(), 251u);  // one per image: repeats and idle screws left out
  std::vector<double> ms;
  for (const auto& l : latencies) ms.push_back(l.ms);
  EXPECT_NEAR(percentile(ms, 0.5), 40.0, 1e-6);
}

TEST_F(PlotTool, WritesEveryFigureAndPrintsOneLineEach) {
  const fs::path out = dir_ / "cli";
  const CommandOutput c = run_plot({file_.string(), "--out", out.string()});
  ASSERT_EQ(c.code, 0) << c.err;
  std::istringstream lines(c.out);
  std::vector<std::string> printed;
  for (std::string l; std::getline(lines, l);) printed.push_back(l);
  ASSERT_EQ(printed.size(), 4u) << c.out;
  EXPECT_EQ(printed[0].rfind((out / "fig7_convergence.png").string() + ": ", 0), 0u) << printed[0];
  EXPECT_EQ(printed[1].rfind((out / "fig8_points_left.png").string() + ": ", 0), 0u) << printed[1];
  EXPECT_EQ(printed[2].rfind((out / "tracker.png").string() + ": ", 0), 0u) << printed[2];
  EXPECT_EQ(printed[3].rfind((out / "latency.png").string() + ": ", 0), 0u) << printed[3];
  EXPECT_NE(printed[0].find("FAULT at 7.00 s (command deadline missed)"), std::string::npos)
      << printed[0];
  EXPECT_NE(printed[1].find("goal/points"), std::string::npos) << printed[1];
  EXPECT_NE(printed[3].find("p50 40.0 ms"), std::string::npos) << printed[3];
  EXPECT_NE(printed[3].find("251 commands"), std::string::npos) << printed[3];

  const std::map<std::string, cv::Size> sizes = {{"fig7_convergence.png", {1400, 1150}},
                                                 {"fig8_points_left.png", {1400, 700}},
                                                 {"tracker.png", {1400, 1050}},
                                                 {"latency.png", {1400, 650}}};
  for (const auto& [name, size] : sizes) {
    const cv::Mat image = cv::imread((out / name).string());
    ASSERT_FALSE(image.empty()) << name;
    EXPECT_EQ(image.size(), size) << name;
  }
}

TEST_F(PlotTool, Fig7ShowsTheJointStepAndTheFaultOnTheTimeAxis) {
  PlotOptions options;
  options.out_dir = dir_ / "fig7";
  const Recording r = read_recording(file_);
  const PlotResult result = plot_convergence(r, options);
  ASSERT_TRUE(result.written()) << result.summary;
  const cv::Mat image = cv::imread(result.file.string());
  ASSERT_EQ(result.axes.size(), 3u);
  const Axes& joints = result.axes[0];
  // Joint 1 (palette 0) is 10 deg off before 4 s, on its final value after: half-way up, its
  // curve crosses only at the step.
  const auto crossing = columns_with(image, joints, 5.0, palette(0));
  ASSERT_FALSE(crossing.empty());
  for (int x : crossing) EXPECT_NEAR(x, joints.to_px_x(kJointStepEnd), 3.0);
  EXPECT_TRUE(near_colour(image, joints.to_px_x(2.0), joints.to_px_y(10.0), palette(0)));
  EXPECT_FALSE(near_colour(image, joints.to_px_x(6.0), joints.to_px_y(10.0), palette(0)));
  // The mode strip under the axis: ARMED at 4 s, FAULT at 8.5 s; the fault's marker at 7 s.
  const int strip = joints.plot.y + joints.plot.height + 6;
  EXPECT_TRUE(near_colour(image, joints.to_px_x(4.0), strip, kArmedColour, 0));
  EXPECT_TRUE(near_colour(image, joints.to_px_x(8.5), strip, kFaultColour, 0));
  EXPECT_FALSE(near_colour(image, joints.to_px_x(6.0), strip, kFaultColour, 1));
  bool marker = false;
  for (int y = joints.plot.y + 60; y < joints.plot.y + joints.plot.height - 2; ++y) {
    marker = marker || near_colour(image, joints.to_px_x(kFaultAt), y, kFaultColour, 1);
  }
  EXPECT_TRUE(marker);
  // Cartesian error against the last tracked pose (eqs. 13-15), where the health reports are not.
  const Axes& translation = result.axes[1];
  const Axes& rotation = result.axes[2];
  for (double t : {0.52, 2.52, 4.52}) {
    const pose_servo::PoseError e = pose_servo::pose_error(pose_at(t), pose_at(kDuration));
    EXPECT_TRUE(near_colour(image, translation.to_px_x(t),
                            translation.to_px_y(e.translation_m() * 1e3), palette(0), 2))
        << t;
    EXPECT_TRUE(near_colour(image, rotation.to_px_x(t),
                            rotation.to_px_y(e.rotation_rad() * 180 / M_PI), palette(0), 2))
        << t;
  }
  // 20 mm off at the start less the last pose's own 0.13 mm: 19.87 mm.
  EXPECT_NE(result.summary.find("peak 19.87 mm at 0.00 s"), std::string::npos) << result.summary;
  EXPECT_NE(result.summary.find("last 0.000 mm, 0.000 deg"), std::string::npos) << result.summary;
  EXPECT_NE(result.summary.find("11 servo health reports"), std::string::npos) << result.summary;
}

TEST_F(PlotTool, TrackerPlotShowsTheResidualStep) {
  PlotOptions options;
  options.out_dir = dir_ / "tracker";
  const PlotResult result = plot_tracker(read_recording(file_), options);
  ASSERT_TRUE(result.written()) << result.summary;
  const cv::Mat image = cv::imread(result.file.string());
  const Axes& residual = result.axes.at(0);
  const auto crossing = columns_with(image, residual, 2.0, palette(0));
  ASSERT_FALSE(crossing.empty());
  for (int x : crossing) EXPECT_NEAR(x, residual.to_px_x(kResidualStepAt), 4.0);
  EXPECT_NE(result.summary.find(
                "2 tracking state change(s): TRACKING_LOST at 5.00 s, TRACKING_OK at 5.52 s"),
            std::string::npos)
      << result.summary;
}

TEST_F(PlotTool, Fig8DrawsEachPointAgainstItsGoal) {
  PlotOptions options;
  options.out_dir = dir_ / "fig8";
  const auto results = plot_image_points(read_recording(file_), options);
  ASSERT_EQ(results.size(), 1u);  // goal/points is a goal stream, not a figure of its own
  const PlotResult& result = results[0];
  ASSERT_TRUE(result.written()) << result.summary;
  const cv::Mat image = cv::imread(result.file.string());
  const Axes& plane = result.axes.at(0);
  EXPECT_DOUBLE_EQ(plane.x_max, 640);  // the camera's size from camera/left/info
  for (int k = 1; k <= 4; ++k) {
    EXPECT_TRUE(near_colour(image, plane.to_px_x(150.0 + 100 * k), plane.to_px_y(240.0), kBlack, 1))
        << "goal of point " << k;
    EXPECT_TRUE(near_colour(image, plane.to_px_x(210.0 + 100 * k), plane.to_px_y(200.0), kGrey, 2))
        << "start of point " << k;
  }
  const Axes& error = result.axes.at(1);
  const double start_error = std::hypot(60.0, 40.0);
  EXPECT_TRUE(near_colour(image, error.to_px_x(0.0), error.to_px_y(start_error), palette(3), 3));
  EXPECT_NE(result.summary.find("72.1 -> 0.00 px"), std::string::npos) << result.summary;
}

TEST(PlotToolReports, MissingTopicsAreNamed) {
  const fs::path dir = scratch("missing");
  const fs::path file = dir / "joints_only.mcap";
  {
    SyntheticRecording rec(file);
    for (int i = 0; i <= 100; ++i) {
      msg::JointState m;
      m.position(kFinalJoints);
      rec.write("robot/joint_state", "vigor::msg::JointState", i * 0.01, m);
    }
    msg::JointState wrong;  // a named topic with the wrong type
    rec.write("tracker/pose", "vigor::msg::JointState", 0.5, wrong);
  }
  const CommandOutput c = run_plot({file.string(), "--out", (dir / "out").string()});
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_NE(c.out.find("fig7_convergence.png: 6 joints"), std::string::npos) << c.out;
  EXPECT_NE(c.out.find("fig8_points: skipped: no topic of type vigor::msg::ImagePoints"),
            std::string::npos)
      << c.out;
  EXPECT_NE(c.out.find("tracker: skipped: topic tracker/pose is of type vigor::msg::JointState, "
                       "not vigor::msg::TrackedPose"),
            std::string::npos)
      << c.out;
  EXPECT_NE(c.out.find("latency: skipped: topic robot/cmd_screw is not in the recording"),
            std::string::npos)
      << c.out;
  EXPECT_NE(c.err.find("warning: topic tracker/pose is of type vigor::msg::JointState"),
            std::string::npos)
      << c.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "tracker.png"));
}

TEST(PlotToolReports, BadFilesAndHelp) {
  const fs::path dir = scratch("bad");
  const fs::path text = dir / "notes.mcap";
  std::ofstream(text) << "not a recording\n";
  CommandOutput c = run_plot({text.string()});
  EXPECT_EQ(c.code, 1);
  EXPECT_NE(c.err.find(text.string() + ": not a readable MCAP recording"), std::string::npos)
      << c.err;

  c = run_plot({(dir / "absent.mcap").string()});
  EXPECT_EQ(c.code, 1);
  EXPECT_NE(c.err.find("absent.mcap: no such file"), std::string::npos) << c.err;

  c = run_plot({"--help"});
  EXPECT_EQ(c.code, 0);
  EXPECT_NE(c.out.find("--out"), std::string::npos);

  c = run_plot({text.string(), "--only", "fig9"});
  EXPECT_EQ(c.code, 2);
}

TEST_F(PlotTool, TheProgramIsWiredToTheCommand) {
  const fs::path out = dir_ / "program";
  const std::string command = vigor::test::bin("vigor_plot") + " '" + file_.string() + "' --out '" +
                              out.string() + "' --only latency 2>/dev/null";
  const vigor::test::CommandResult run = vigor::test::run_shell(command);
  const std::string& output = run.output;
  EXPECT_EQ(run.exit_code(), 0);
  EXPECT_NE(output.find("latency.png: 251 commands"), std::string::npos) << output;
  EXPECT_NE(output.find("p50 40.0 ms"), std::string::npos) << output;
  EXPECT_TRUE(fs::exists(out / "latency.png"));
}

}  // namespace
}  // namespace vigor::plot_tool::test
