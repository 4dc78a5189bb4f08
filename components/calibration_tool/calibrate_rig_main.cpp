// vigor_calibrate_rig: the fixed stereo rig's calibration from the robot (paper §3: the servo
// needs each camera's intrinsics and pose in the robot frame). The robot shows its control
// patches at a set of poses around where it stands (MOVE_TO through the gateway, disarmed in
// between); at each, the patches are found in every camera's image and their base-frame
// positions taken from the reported joints and the layout; then each camera is solved
// (stereo::calibrate_fixed_camera) and the rig written with its residuals and uncertainties.
// Progress on stderr, one JSON object per camera on stdout.
#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <filesystem>
#include <iostream>
#include <mutex>
#include <random>

#include "vigor/kinematics/rx90.hpp"
#include "vigor/marker_tracker/patch_identifier.hpp"
#include "vigor/msg_convert/convert.hpp"
#include "vigor/operator_tool/cell_client.hpp"
#include "vigor/runtime/logging.hpp"
#include "vigor/runtime/stop_signal.hpp"
#include "vigor/runtime/subscriber.hpp"
#include "vigor/runtime/time.hpp"
#include "vigor/stereo/calibration_solver.hpp"
#include "vigor/stereo/patch_layout.hpp"
#include "vigor/stereo/rig_calibration.hpp"

using namespace vigor;
using operator_tool::wait_until;

namespace {

// The latest image of one camera, copied out of the DDS callback.
class CameraFeed {
 public:
  CameraFeed(runtime::Participant& p, const std::string& name)
      : name_(name),
        sub_(p, "camera/" + name + "/image", runtime::QosKind::kImage,
             [this](const msg::Image& m, const runtime::SampleMeta&) {
               try {
                 cv::Mat view = msg_convert::view_of(m);
                 if (view.type() != CV_8UC1) return;
                 std::lock_guard lock(mutex_);
                 view.copyTo(image_);
                 stamp_ns_ = m.header().stamp_ns();
               } catch (const std::exception&) {
               }
             }) {}
  // The first image stamped after `after_ns`.
  std::optional<cv::Mat> image_after(std::int64_t after_ns) {
    std::lock_guard lock(mutex_);
    if (image_.empty() || stamp_ns_ <= after_ns) return std::nullopt;
    return image_.clone();
  }
  std::int64_t stamp() {
    std::lock_guard lock(mutex_);
    return stamp_ns_;
  }
  const std::string& name() const { return name_; }

 private:
  std::string name_;
  std::mutex mutex_;
  cv::Mat image_;
  std::int64_t stamp_ns_ = 0;
  runtime::Subscriber<msg::Image> sub_;
};

}  // namespace

int main(int argc, char** argv) {
  runtime::StopSignal::install();
  CLI::App app{"Calibrate the fixed stereo rig from the robot: show the effector's control patches "
               "at a set of poses, find them in every camera, solve each camera's intrinsics and "
               "pose in the robot base frame, write the rig calibration (with residuals).",
               "vigor calibrate-rig"};
  std::string output = "rig_calibration.yaml", patches_file, cameras_arg = "left,right";
  int poses = 16, seed = 1, frames = 3, domain = -1;
  double max_residual = 0.5, nominal_focal = 1800, settle_s = 0.4, move_timeout_s = 60;
  std::vector<double> spread_deg = {12, 8, 8, 20, 12, 20};
  std::string log_level = "info", dds_profiles, distortion = "k1";
  app.add_option("-o,--output", output, "rig calibration file to write")->capture_default_str();
  app.add_option("--patches", patches_file, "the effector's patch layout file")->required()
      ->check(CLI::ExistingFile);
  app.add_option("--cameras", cameras_arg, "cameras, comma-separated")->capture_default_str();
  app.add_option("--poses", poses, "poses the robot shows the patches at")
      ->capture_default_str()->check(CLI::Range(4, 1000));
  app.add_option("--spread-deg", spread_deg,
                 "largest joint offsets from the current pose, deg (uniform in +-)")
      ->expected(6)->capture_default_str();
  app.add_option("--frames", frames, "images averaged per pose and camera")
      ->capture_default_str()->check(CLI::Range(1, 100));
  app.add_option("--nominal-focal-px", nominal_focal,
                 "the lenses' focal length from their datasheet, px (only to tell the patches "
                 "apart; the solve estimates the real one)")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--distortion", distortion,
                 "lens distortion estimated: none, k1, k1k2 (the patches cover little of the "
                 "image: more terms are poorly determined)")
      ->capture_default_str()->check(CLI::IsMember({"none", "k1", "k1k2"}));
  app.add_option("--settle", settle_s, "seconds to wait after each move")->capture_default_str();
  app.add_option("--max-residual", max_residual,
                 "refuse to write a calibration whose rms residual is above this, px")
      ->capture_default_str()->check(CLI::PositiveNumber);
  app.add_option("--seed", seed, "seed of the pose set")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_option("--dds-profiles", dds_profiles, "Fast DDS XML profiles file");
  app.add_option("--log-level", log_level, "log level")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  runtime::setup_logging("calibrate-rig", log_level);

  try {
    const stereo::PatchLayout layout = stereo::load_patch_layout(patches_file);
    const std::vector<std::string> names = stereo::camera_names(cameras_arg);
    runtime::Participant participant(
        runtime::ParticipantOptions{"vigor_calibrate_rig", domain, dds_profiles, "vigor_participant"});
    operator_tool::CellClient cell(participant, "vigor_calibrate_rig");
    std::vector<std::unique_ptr<CameraFeed>> feeds;
    for (const auto& n : names) feeds.push_back(std::make_unique<CameraFeed>(participant, n));
    const auto arm = kinematics::rx90_model();

    if (!wait_until("robot connected and disarmed", 30, [&] {
          return cell.mode() == msg::ROBOT_DISARMED && cell.joints() && cell.command_readers() >= 1;
        }))
      return 1;
    for (auto& f : feeds) {
      if (!wait_until("camera/" + f->name() + "/image", 20, [&] { return f->stamp() > 0; })) return 1;
    }
    const kinematics::JointVector home = *cell.joints();
    std::mt19937 rng(static_cast<unsigned>(seed));
    std::uniform_real_distribution<double> u(-1, 1);
    std::vector<std::vector<stereo::PatchCorrespondence>> sightings(feeds.size());
    std::vector<int> identified(feeds.size(), 0);

    auto move_to = [&](const kinematics::JointVector& q) {
      cell.send(msg::OP_MOVE_TO, "robot_gateway", std::vector<double>(q.data(), q.data() + 6));
      wait_until("move started", 3, [&] { return cell.mode() == msg::ROBOT_MOVING; });
      return wait_until("move finished", move_timeout_s,
                        [&] { return cell.mode() == msg::ROBOT_DISARMED; });
    };

    for (int k = 0; k < poses; ++k) {
      kinematics::JointVector q = home;
      for (int j = 0; j < 6; ++j) q(j) += spread_deg[static_cast<std::size_t>(j)] * M_PI / 180 * u(rng);
      if (!arm.within_limits(q)) continue;
      if (!move_to(q)) {
        spdlog::error("pose {}: the move did not finish: {}", k + 1, cell.stop_reason());
        return 1;
      }
      if (runtime::StopSignal::wait_for(std::chrono::milliseconds(static_cast<int>(settle_s * 1e3))))
        return 1;
      const kinematics::JointVector reached = *cell.joints();
      const Eigen::Isometry3d base_from_flange = arm.base_from_flange(reached);
      int seen_in = 0;
      for (std::size_t c = 0; c < feeds.size(); ++c) {
        std::vector<Eigen::Vector2d> sum(layout.size(), Eigen::Vector2d::Zero());
        int good = 0;
        std::int64_t after = runtime::now_ns();
        for (int f = 0; f < frames; ++f) {
          std::optional<cv::Mat> image;
          if (!wait_until("an image of " + feeds[c]->name(), 5, [&] {
                image = feeds[c]->image_after(after);
                return image.has_value();
              }))
            return 1;
          after = feeds[c]->stamp();
          geometry::CameraIntrinsics nominal;
          nominal.width = image->cols;
          nominal.height = image->rows;
          nominal.fx = nominal.fy = nominal_focal;
          nominal.cx = 0.5 * (image->cols - 1);
          nominal.cy = 0.5 * (image->rows - 1);
          marker_tracker::IdentifyOptions loose;
          loose.max_rms_px = 40;  // a nominal lens: only the ordering must be right
          loose.ambiguity_ratio = 1.5;
          const auto blobs =
              marker_tracker::detect_blobs(*image, cv::Rect(0, 0, image->cols, image->rows), {});
          const auto id = marker_tracker::identify_patches(blobs, layout, geometry::CameraModel(nominal), loose);
          if (!id) continue;
          for (std::size_t i = 0; i < layout.size(); ++i) {
            sum[i] += blobs[static_cast<std::size_t>(id->blob_of_patch[i])].centre;
          }
          ++good;
        }
        if (good < frames) continue;  // the patches were not all identified in every image
        ++identified[c];
        ++seen_in;
        for (std::size_t i = 0; i < layout.size(); ++i) {
          sightings[c].push_back({base_from_flange * layout.positions[i], sum[i] / good, k});
        }
      }
      spdlog::info("pose {}/{}: patches identified in {} of {} cameras", k + 1, poses, seen_in,
                   feeds.size());
    }
    spdlog::info("back to the starting pose");
    move_to(home);

    stereo::RigCalibration rig;
    for (std::size_t c = 0; c < feeds.size(); ++c) {
      const auto image = feeds[c]->image_after(0);
      const auto fit = distortion == "none" ? stereo::DistortionFit::kNone
                       : distortion == "k1k2" ? stereo::DistortionFit::kK1K2
                                              : stereo::DistortionFit::kK1;
      const auto cal = stereo::calibrate_fixed_camera(feeds[c]->name(), image->cols, image->rows,
                                                      sightings[c], fit);
      std::cout << "{\"camera\":\"" << cal.name << "\",\"poses\":" << identified[c]
                << ",\"points\":" << cal.points << ",\"rejected\":" << cal.rejected
                << ",\"residual_rms_px\":" << cal.residual_rms_px
                << ",\"fx\":" << cal.intrinsics.fx << ",\"fy\":" << cal.intrinsics.fy
                << ",\"std_focal_px\":" << cal.std_focal.x()
                << ",\"std_translation_mm\":" << cal.std_translation.norm() * 1e3 << "}"
                << std::endl;
      if (cal.residual_rms_px > max_residual) {
        spdlog::error("{}: residual {:.3f} px is above --max-residual {} px: not written",
                      cal.name, cal.residual_rms_px, max_residual);
        return 1;
      }
      rig.cameras.push_back(cal);
    }
    stereo::save_rig_calibration(
        output, rig,
        "Fixed stereo rig calibration written by vigor calibrate-rig (" + std::to_string(poses) +
            " poses, patches " + std::filesystem::path(patches_file).filename().string() +
            ", distortion " + distortion + ")");
    spdlog::info("wrote {}", output);
    return 0;
  } catch (const std::exception& e) {
    spdlog::critical("{}", e.what());
    return 1;
  }
}
