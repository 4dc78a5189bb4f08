// The workpiece's coded targets in the simulated rig's images: drawn in perspective where the
// layout and the cell put them, hidden by what is in front of them, and found by the detector
// with the right id and a centre within hundredths of a pixel of the truth, from the images
// alone; the effector's patches, the glints and corrupted, duplicated or faint codes never.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <opencv2/imgcodecs.hpp>

#include "stereo_fixture.hpp"
#include "vigor/scene/bsp.hpp"
#include "vigor/stereo/target_detector.hpp"

namespace vigor::stereo {
namespace {

using testing::rig_config;
using testing::working_pose;

struct CameraCheck {
  std::size_t visible = 0;
  std::vector<double> errors;              // px, per visible target found with its id
  std::vector<int> missed;                 // ids visible but not found ...
  std::vector<Eigen::Vector2d> missed_at;  // ... and where they are
  std::vector<int> wrong;                  // ids reported where no visible target of that id is
};

CameraCheck check(const sim_camera::RigView& view, std::size_t camera,
                  const std::vector<DetectedTarget>& found) {
  const auto truth = view.target_pixels(camera);
  const auto& layout = view.targets();
  CameraCheck out;
  std::map<int, const DetectedTarget*> by_id;
  for (const auto& d : found) by_id[d.id] = &d;
  for (std::size_t k = 0; k < layout.size(); ++k) {
    if (!truth[k]) continue;
    ++out.visible;
    const auto it = by_id.find(layout.targets[k].id);
    if (it == by_id.end()) {
      out.missed.push_back(layout.targets[k].id);
      out.missed_at.push_back(*truth[k]);
    } else {
      out.errors.push_back((it->second->centre - *truth[k]).norm());
    }
  }
  for (const auto& d : found) {
    const WorkpieceTarget* t = layout.find(d.id);
    const auto k = t ? static_cast<std::size_t>(t - layout.targets.data()) : 0;
    if (!t || !truth[k] || (d.centre - *truth[k]).norm() > 1.0) out.wrong.push_back(d.id);
  }
  return out;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

double max_of(const std::vector<double>& v) {
  return v.empty() ? 0 : *std::max_element(v.begin(), v.end());
}

std::string ids(const std::vector<int>& v) {
  std::string s;
  for (int i : v) s += std::to_string(i) + " ";
  return s;
}

TEST(CodedTargets, EveryTargetIsFoundWithItsIdInBothCamerasAtTheDefaultRig) {
  auto view = sim_camera::RigView::from_config(rig_config());
  const auto q = working_pose();
  std::vector<double> errors;
  double detect_ms = 0;
  int runs = 0;
  for (std::size_t c = 0; c < view.camera_count(); ++c) {
    const cv::Mat image = view.render(c, q);
    if (std::getenv("VIGOR_SAVE_IMAGES"))
      cv::imwrite("/tmp/targets_" + view.camera(c).name + ".png", image);
    std::vector<DetectedTarget> found;
    for (int r = 0; r < 5; ++r) {
      const auto start = std::chrono::steady_clock::now();
      found = detect_coded_targets(image);
      detect_ms +=
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count();
      ++runs;
    }
    const CameraCheck result = check(view, c, found);
    EXPECT_EQ(result.visible, view.targets().size())
        << view.camera(c).name << ": the layout keeps every target in view";
    EXPECT_TRUE(result.missed.empty())
        << view.camera(c).name << " missed ids " << ids(result.missed);
    EXPECT_TRUE(result.wrong.empty()) << view.camera(c).name << " false ids " << ids(result.wrong);
    errors.insert(errors.end(), result.errors.begin(), result.errors.end());
  }
  EXPECT_LT(median(errors), 0.05);
  EXPECT_LT(max_of(errors), 0.2);
  std::printf(
      "coded targets, default rig, noise 2: %zu centres, error median %.4f px, max %.4f px; "
      "detection %.2f ms per %dx%d image\n",
      errors.size(), median(errors), max_of(errors), detect_ms / runs,
      view.camera(0).intrinsics.width, view.camera(0).intrinsics.height);
}

TEST(CodedTargets, AreStillAllFoundAfterTheBlockMoved) {
  // Without the glints: the simulator keeps them where they are in the base frame, so after the
  // block moved one may lie on a target, which then reads as no code (SpoiltTargets.
  // AGlintOnATargetIsNoCode).
  auto view = sim_camera::RigView::from_config(rig_config({"rig.reflections=[]"}));
  const Eigen::Isometry3d start = view.base_from_part();
  const auto q = working_pose();
  // A few cm and +-10 deg about the vertical: the block placed again for another job.
  const std::vector<std::pair<Eigen::Vector3d, double>> moves = {
      {{0.03, -0.02, 0}, 10}, {{-0.03, 0.03, 0}, -10}, {{0.04, 0.04, 0}, 10}};
  for (const auto& [shift, yaw_deg] : moves) {
    // Turned about its own vertical, then shifted in the base frame.
    view.set_base_from_part(Eigen::Translation3d(shift) * start *
                            Eigen::AngleAxisd(yaw_deg * M_PI / 180, Eigen::Vector3d::UnitZ()));
    std::vector<double> errors;
    for (std::size_t c = 0; c < view.camera_count(); ++c) {
      const cv::Mat image = view.render(c, q);
      if (std::getenv("VIGOR_SAVE_IMAGES")) {
        cv::imwrite("/tmp/targets_moved" + std::to_string(int(yaw_deg)) + "_" +
                        std::to_string(int(shift.y() * 100)) + "_" + view.camera(c).name + ".png",
                    image);
      }
      const CameraCheck result = check(view, c, detect_coded_targets(image));
      for (std::size_t i = 0; i < result.missed.size(); ++i) {
        std::printf("  missed id %d at %.1f %.1f\n", result.missed[i], result.missed_at[i].x(),
                    result.missed_at[i].y());
      }
      EXPECT_EQ(result.visible, view.targets().size()) << view.camera(c).name << " " << yaw_deg;
      EXPECT_TRUE(result.missed.empty())
          << view.camera(c).name << " missed ids " << ids(result.missed);
      EXPECT_TRUE(result.wrong.empty())
          << view.camera(c).name << " false ids " << ids(result.wrong);
      errors.insert(errors.end(), result.errors.begin(), result.errors.end());
    }
    EXPECT_LT(median(errors), 0.05) << yaw_deg;
    EXPECT_LT(max_of(errors), 0.2) << yaw_deg;
    std::printf("block moved %.2f %.2f m, %+.0f deg: error median %.4f px, max %.4f px\n",
                shift.x(), shift.y(), yaw_deg, median(errors), max_of(errors));
  }
}

TEST(CodedTargets, PatchesAndGlintsAreNotTargets) {
  const auto config = rig_config();
  auto view = sim_camera::RigView::from_config(config);
  const auto q = working_pose();
  const auto glints = config.rig.reflection_points();
  ASSERT_FALSE(glints.empty());
  for (std::size_t c = 0; c < view.camera_count(); ++c) {
    const auto found = detect_coded_targets(view.render(c, q));
    std::vector<Eigen::Vector2d> plain;
    for (const auto& p : view.patch_pixels(c, q)) plain.push_back(*p);
    const geometry::CameraModel camera(view.camera(c).intrinsics);
    for (const auto& g : glints) {
      Eigen::Vector2d px;
      ASSERT_TRUE(camera.project(view.camera(c).base_from_camera.inverse() * g, px));
      plain.push_back(px);
    }
    for (const auto& d : found) {
      for (const auto& p : plain)
        EXPECT_GT((d.centre - p).norm(), 5.0) << "id " << d.id << " on a plain disk";
    }
  }
}

// Targets drawn straight through the renderer, some of them spoilt.
class SpoiltTargets : public ::testing::Test {
 protected:
  SpoiltTargets()
      : config_(rig_config()),
        view_(sim_camera::RigView::from_config(config_)),
        model_(scene::load_model(config_.model_file)),
        camera_(view_.camera(0).intrinsics),
        renderer_(model_, camera_, config_.render_options()),
        camera_from_part_(view_.camera(0).base_from_camera.inverse() * view_.base_from_part()) {
    for (const auto& t : view_.targets().targets) {
      scene::PlanarTarget p;
      p.centre = t.centre;
      p.normal = t.normal;
      p.radius = view_.targets().radius;
      p.code = code_of(t.id);
      printed_.push_back(p);
    }
  }

  Eigen::Vector2d pixel(std::size_t k) const {
    Eigen::Vector2d px;
    EXPECT_TRUE(camera_.project(camera_from_part_ * printed_[k].centre, px));
    return px;
  }
  const DetectedTarget* near(const std::vector<DetectedTarget>& found, std::size_t k) const {
    for (const auto& d : found) {
      if ((d.centre - pixel(k)).norm() < 3) return &d;
    }
    return nullptr;
  }

  sim_camera::RigViewConfig config_;
  sim_camera::RigView view_;
  scene::Model model_;
  geometry::CameraModel camera_;
  scene::SceneRenderer renderer_;
  Eigen::Isometry3d camera_from_part_;
  std::vector<scene::PlanarTarget> printed_;
};

TEST_F(SpoiltTargets, CorruptedDuplicatedOrFaintCodesAreNotReported) {
  std::map<std::size_t, std::string> spoilt = {
      {0, "periodic 01010101"}, {3, "one bright sector"}, {6, "seven bright sectors"},
      {9, "same code as 10"},   {10, "same code as 9"},   {18, "faint print"},
      {25, "no code"}};
  printed_[0].code = 0x55;
  printed_[3].code = 0x10;
  printed_[6].code = 0xFE;
  printed_[9].code = printed_[10].code;
  printed_[18].white_albedo = 0.12;  // (0.12 - 0.08) x ~200 grey: contrast 8, below 20
  printed_[25].code = 0;
  // A valid code drawn from another starting sector is the same target.
  printed_[12].code = rotate_code(printed_[12].code, 3);
  const auto found = detect_coded_targets(renderer_.render(camera_from_part_, {}, printed_).image);
  for (std::size_t k = 0; k < printed_.size(); ++k) {
    const DetectedTarget* d = near(found, k);
    if (spoilt.count(k)) {
      EXPECT_EQ(d, nullptr) << spoilt[k] << ": reported as id " << (d ? d->id : -1);
    } else {
      ASSERT_NE(d, nullptr) << "target " << k << " missed";
      EXPECT_EQ(d->id, view_.targets().targets[k].id);
    }
  }
  EXPECT_EQ(found.size(), printed_.size() - spoilt.size());
}

TEST_F(SpoiltTargets, AGlintOnATargetIsNoCode) {
  // Glints (brighter than the white print) on a dark sector of some targets' codes, which would
  // read bright, and on the centre disks of others: none may come out as some other id, or with
  // its centre pulled.
  const auto ring_point = [&](std::size_t k) {
    const scene::PlanarTarget& t = printed_[k];
    int sector = 0;
    while ((t.code >> sector) & 1u) ++sector;  // a dark one
    const double a = (sector + 0.5) * 2 * M_PI / 8;
    const Eigen::Vector3d u = scene::sector_origin(t);
    const Eigen::Vector3d v = t.normal.normalized().cross(u);
    return Eigen::Vector3d(t.centre + 2.5 * t.radius * (std::cos(a) * u + std::sin(a) * v));
  };
  std::vector<scene::BrightDisk> glints;
  const std::vector<std::size_t> on_ring = {1, 4, 15, 20, 26}, on_disk = {7, 22};
  for (std::size_t k : on_ring) glints.push_back({camera_from_part_ * ring_point(k), 0.005, 255});
  for (std::size_t k : on_disk)
    glints.push_back({camera_from_part_ * printed_[k].centre, 0.004, 255});
  const auto found =
      detect_coded_targets(renderer_.render(camera_from_part_, glints, printed_).image);
  for (std::size_t k = 0; k < printed_.size(); ++k) {
    const DetectedTarget* d = near(found, k);
    const bool spoilt = std::count(on_ring.begin(), on_ring.end(), k) ||
                        std::count(on_disk.begin(), on_disk.end(), k);
    if (d) {
      EXPECT_EQ(d->id, view_.targets().targets[k].id) << "target " << k << " misread";
    } else {
      EXPECT_TRUE(spoilt) << "target " << k << " missed";
    }
  }
  for (std::size_t k : on_disk)
    EXPECT_EQ(near(found, k), nullptr) << "a glint on the disk of target " << k;
}

TEST_F(SpoiltTargets, ATargetBehindABracketIsHiddenByIt) {
  // On the plate behind the +y bracket, which stands between it and the rig.
  scene::PlanarTarget hidden;
  hidden.centre = Eigen::Vector3d(-0.19, 0.285, 0);
  hidden.code = code_of(27);
  renderer_.reset_noise(1);
  const cv::Mat without = renderer_.render(camera_from_part_, {}, printed_).image;
  auto with = printed_;
  with.push_back(hidden);
  renderer_.reset_noise(1);
  const cv::Mat image = renderer_.render(camera_from_part_, {}, with).image;
  EXPECT_EQ(cv::norm(image, without, cv::NORM_INF), 0) << "the bracket hides all of it";
  // Lifted off the plate, above the bracket's top: in view, and drawn over everything.
  with.back().centre.z() = 0.35;
  renderer_.reset_noise(1);
  EXPECT_GT(cv::norm(renderer_.render(camera_from_part_, {}, with).image, without, cv::NORM_L1),
            1000);
  // The truth's visibility test (RigView::target_pixels) agrees: the block is in the way.
  const Eigen::Vector3d eye = camera_from_part_.inverse().translation();
  EXPECT_TRUE(scene::segment_crosses_model(model_, eye, hidden.centre + 1e-3 * hidden.normal));
}

TEST_F(SpoiltTargets, CentroidAndEllipseFitCompared) {
  // Both centre estimates on the same images of both cameras, with and without sensor noise.
  for (double noise : {0.0, 2.0}) {
    auto options = config_.render_options();
    options.noise_sigma = noise;
    for (auto method : {TargetCentre::kCentroid, TargetCentre::kEllipseFit}) {
      TargetDetectorOptions o;
      o.centre = method;
      std::vector<double> errors;
      for (std::size_t c = 0; c < view_.camera_count(); ++c) {
        const geometry::CameraModel camera(view_.camera(c).intrinsics);
        scene::SceneRenderer renderer(model_, camera, options);
        const Eigen::Isometry3d camera_from_part =
            view_.camera(c).base_from_camera.inverse() * view_.base_from_part();
        const auto found =
            detect_coded_targets(renderer.render(camera_from_part, {}, printed_).image, o);
        for (const auto& d : found) {
          const WorkpieceTarget* t = view_.targets().find(d.id);
          ASSERT_NE(t, nullptr);
          Eigen::Vector2d px;
          ASSERT_TRUE(camera.project(camera_from_part * t->centre, px));
          errors.push_back((d.centre - px).norm());
        }
      }
      EXPECT_EQ(errors.size(), 2 * printed_.size());
      if (method == TargetCentre::kCentroid) {
        EXPECT_LT(median(errors), 0.05);
        EXPECT_LT(max_of(errors), 0.2);
      }
      std::printf("noise %.0f, %s: error median %.4f px, max %.4f px (%zu centres)\n", noise,
                  method == TargetCentre::kCentroid ? "centroid   " : "ellipse fit", median(errors),
                  max_of(errors), errors.size());
    }
  }
}

TEST(TargetLayoutInView, HasAPoorlySpreadCornerClusterAndAWideSpread) {
  const auto view = sim_camera::RigView::from_config(rig_config());
  const double width = view.camera(0).intrinsics.width;
  for (std::size_t c = 0; c < view.camera_count(); ++c) {
    const auto pixels = view.target_pixels(c);
    double cluster_lo = 1e9, cluster_hi = -1e9, all_lo = 1e9, all_hi = -1e9;
    int cluster = 0;
    for (std::size_t k = 0; k < pixels.size(); ++k) {
      ASSERT_TRUE(pixels[k]);
      const double u = pixels[k]->x();
      all_lo = std::min(all_lo, u);
      all_hi = std::max(all_hi, u);
      if (view.targets().targets[k].id <= 8) {  // the +y bracket and the plate before it
        ++cluster;
        cluster_lo = std::min(cluster_lo, u);
        cluster_hi = std::max(cluster_hi, u);
      }
    }
    EXPECT_GE(cluster, 8);
    EXPECT_LT(cluster_hi - cluster_lo, 0.2 * width) << view.camera(c).name;
    EXPECT_GT(cluster_lo, 0.5 * width) << "the cluster is on one side";
    EXPECT_GT(all_hi - all_lo, 0.6 * width) << view.camera(c).name;
  }
}

}  // namespace
}  // namespace vigor::stereo
