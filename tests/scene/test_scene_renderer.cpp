// The scene renderer: rendered edges where the model projects, noise statistics, determinism,
// lens distortion as cv::projectPoints predicts, manufacturing error, disks, occluder, chessboard.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <vigor/scene/renderer.hpp>

#include "test_support.hpp"

namespace vigor::scene {
namespace {

using geometry::CameraIntrinsics;
using geometry::CameraModel;

RenderOptions clean_options() {
  RenderOptions o;
  o.noise_sigma = 0;
  o.background.textured = false;
  o.background.grey = 30;
  return o;
}

double bilinear(const cv::Mat& image, const Eigen::Vector2d& p) {
  const int x = static_cast<int>(std::floor(p.x())), y = static_cast<int>(std::floor(p.y()));
  const double a = p.x() - x, b = p.y() - y;
  auto at = [&](int r, int c) { return static_cast<double>(image.at<std::uint8_t>(std::clamp(r, 0, image.rows - 1), std::clamp(c, 0, image.cols - 1))); };
  return (1 - a) * (1 - b) * at(y, x) + a * (1 - b) * at(y, x + 1) + (1 - a) * b * at(y + 1, x) + a * b * at(y + 1, x + 1);
}

// Signed offset (pixels, along `normal`) of the edge found in the image near `pixel`: the centre
// of mass of the gradient magnitude across the edge (the sub-pixel gradient peak), or NaN if the
// profile is not a single clean step (low contrast, or another edge within 4 px).
double gradient_peak_offset(const cv::Mat& image, const Eigen::Vector2d& pixel, const Eigen::Vector2d& normal) {
  auto I = [&](double t) { return bilinear(image, pixel + t * normal); };
  if (std::abs(I(3) - I(-3)) < 15) return NAN;
  if (std::abs(I(2.5) - I(4.5)) > 1.5 || std::abs(I(-2.5) - I(-4.5)) > 1.5) return NAN;
  constexpr double kStep = 0.02;
  double moment = 0, mass = 0;
  for (double t = -2.5; t <= 2.5 + 1e-9; t += kStep) {
    const double gradient = std::abs(I(t + 0.5 * kStep) - I(t - 0.5 * kStep));
    moment += t * gradient;
    mass += gradient;
  }
  return moment / mass;
}

// Distance from p to the segment a-b.
double distance_to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double t = std::clamp((p - a).dot(d) / std::max(d.squaredNorm(), 1e-12), 0.0, 1.0);
  return (a + t * d - p).norm();
}

struct EdgeCheck {
  int samples = 0;
  double worst = 0, mean = 0;
};

// Samples the visible trackable edges every 10 px and measures the rendered edge's offset from
// the projection (with the camera model's distortion).
EdgeCheck check_edges(const cv::Mat& image, const Model& model, const Eigen::Isometry3d& pose, const CameraModel& camera) {
  const BspTree tree(model);
  EdgeCheck check;
  double sum = 0;
  const auto segments = tree.visible_segments(pose, camera);
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> projected;
  for (const auto& segment : segments) {
    Eigen::Vector2d a, b;
    camera.project(pose * segment.start, a);
    camera.project(pose * segment.end, b);
    projected.emplace_back(a, b);
  }
  // Two model edges closer than this in the image (a face seen nearly edge-on) are one image edge.
  auto near_another_edge = [&](const Eigen::Vector2d& pixel, int edge) {
    for (size_t i = 0; i < segments.size(); ++i)
      if (segments[i].edge != edge && distance_to_segment(pixel, projected[i].first, projected[i].second) < 4) return true;
    return false;
  };
  for (const auto& segment : segments) {
    const Eigen::Vector3d a = pose * segment.start, b = pose * segment.end;
    Eigen::Vector2d ua, ub;
    if (!camera.project(a, ua) || !camera.project(b, ub)) continue;
    const double length = (ub - ua).norm();
    for (double s = 8; s < length - 8; s += 10) {
      const Eigen::Vector3d p = a + (s / length) * (b - a);
      Eigen::Vector2d pixel, ahead;
      camera.project(p, pixel);
      camera.project(p + 1e-4 * (b - a).normalized(), ahead);
      if (!camera.in_image(pixel, 8) || near_another_edge(pixel, segment.edge)) continue;
      const Eigen::Vector2d tangent = (ahead - pixel).normalized();
      const Eigen::Vector2d normal(-tangent.y(), tangent.x());
      const double offset = gradient_peak_offset(image, pixel, normal);
      if (std::isnan(offset)) continue;
      ++check.samples;
      sum += std::abs(offset);
      check.worst = std::max(check.worst, std::abs(offset));
    }
  }
  check.mean = check.samples ? sum / check.samples : 0;
  return check;
}

TEST(SceneRenderer, RenderedEdgesLieWhereTheModelProjects) {
  const Model model = load_obj(test::ship_part_path());
  const CameraModel camera = test::default_camera();
  SceneRenderer renderer(model, camera, clean_options());
  std::mt19937 rng(4);
  int samples = 0;
  for (int view = 0; view < 6; ++view) {
    const Eigen::Isometry3d pose = test::random_view(rng, 0.3, 0.45, 0.6);
    const RenderedFrame frame = renderer.render(pose);
    ASSERT_EQ(frame.image.type(), CV_8UC1);
    ASSERT_EQ(frame.image.cols, 640);
    ASSERT_EQ(frame.image.rows, 480);
    EXPECT_TRUE(frame.camera_from_object.isApprox(pose));
    const EdgeCheck check = check_edges(frame.image, model, pose, camera);
    std::printf("view %d: %d edge samples, mean |offset| %.3f px, worst %.3f px\n", view, check.samples, check.mean, check.worst);
    EXPECT_LT(check.worst, 0.3);
    EXPECT_LT(check.mean, 0.1);
    samples += check.samples;
  }
  EXPECT_GT(samples, 100);
}

TEST(SceneRenderer, EdgesStayAccurateOnTexturedNoisyImages) {
  // With the default texture and noise, edges are still found at the projection on average.
  const Model model = load_obj(test::ship_part_path());
  const CameraModel camera = test::default_camera();
  RenderOptions options;  // textured, noise sigma 2
  options.noise_sigma = 1.0;
  SceneRenderer renderer(model, camera, options);
  const Eigen::Isometry3d pose = test::look_at(Eigen::Vector3d(0.05, -0.15, 0.32), Eigen::Vector3d(0, 0, 0.01));
  const EdgeCheck check = check_edges(renderer.render(pose).image, model, pose, camera);
  std::printf("textured + noise: %d samples, mean |offset| %.3f px\n", check.samples, check.mean);
  EXPECT_GT(check.samples, 20);
  EXPECT_LT(check.mean, 0.15);
}

TEST(SceneRenderer, DistortionCurvesStraightEdgesAsProjectPointsPredicts) {
  const Model model = load_obj(test::ship_part_path());
  CameraIntrinsics k;
  k.distortion_model = geometry::DistortionModel::kPlumbBob;
  k.distortion = {-0.30, 0.08, 0.001, -0.0005, 0.0};
  const CameraModel camera(k);
  SceneRenderer renderer(model, camera, clean_options());
  // Close, so that the part's long edges cross much of the image.
  const Eigen::Isometry3d pose = test::look_at(Eigen::Vector3d(0.0, -0.05, 0.26), Eigen::Vector3d(0, 0, 0));
  const cv::Mat image = renderer.render(pose).image;

  const cv::Mat K = (cv::Mat_<double>(3, 3) << k.fx, 0, k.cx, 0, k.fy, k.cy, 0, 0, 1);
  const cv::Mat D = (cv::Mat_<double>(1, 5) << k.distortion[0], k.distortion[1], k.distortion[2], k.distortion[3], k.distortion[4]);
  const BspTree tree(model);
  int samples = 0, curved_edges = 0;
  double worst = 0;
  for (const auto& segment : tree.visible_segments(pose, camera)) {
    std::vector<cv::Point3d> points;
    const int n = 41;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p = pose * (segment.start + (segment.end - segment.start) * (i / (n - 1.0)));
      points.emplace_back(p.x(), p.y(), p.z());
    }
    std::vector<cv::Point2d> projected;
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, projected);
    const Eigen::Vector2d first(projected.front().x, projected.front().y), last(projected.back().x, projected.back().y);
    if ((last - first).norm() < 150) continue;
    // Deviation of the predicted curve from the straight chord: the distortion bends the edge.
    const Eigen::Vector2d chord = (last - first).normalized();
    double bow = 0;
    for (const auto& q : projected) {
      const Eigen::Vector2d d = Eigen::Vector2d(q.x, q.y) - first;
      bow = std::max(bow, std::abs(d.x() * chord.y() - d.y() * chord.x()));
    }
    curved_edges += bow > 3;
    for (int i = 2; i + 2 < n; ++i) {
      const Eigen::Vector2d pixel(projected[i].x, projected[i].y);
      if (!camera.in_image(pixel, 8)) continue;
      const Eigen::Vector2d tangent = Eigen::Vector2d(projected[i + 1].x - projected[i - 1].x, projected[i + 1].y - projected[i - 1].y).normalized();
      const double offset = gradient_peak_offset(image, pixel, Eigen::Vector2d(-tangent.y(), tangent.x()));
      if (std::isnan(offset)) continue;
      ++samples;
      worst = std::max(worst, std::abs(offset));
      // And our camera model agrees with OpenCV.
      Eigen::Vector2d ours;
      camera.project(Eigen::Vector3d(points[i].x, points[i].y, points[i].z), ours);
      EXPECT_LT((ours - pixel).norm(), 1e-6);
    }
  }
  std::printf("distortion: %d samples on %d curved edges, worst offset %.3f px\n", samples, curved_edges, worst);
  EXPECT_GE(curved_edges, 2);
  EXPECT_GT(samples, 40);
  EXPECT_LT(worst, 0.3);
}

TEST(SceneRenderer, NoiseHasTheRequestedStatistics) {
  const Model model = load_obj(test::ship_part_path());
  RenderOptions options = clean_options();
  options.background.grey = 100;
  options.noise_sigma = 5;
  SceneRenderer renderer(model, test::default_camera(), options);
  // Looking away from the part: only the uniform background.
  const Eigen::Isometry3d away = test::look_at(Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d::UnitY());
  cv::Scalar mean, stddev;
  cv::meanStdDev(renderer.render(away).image, mean, stddev);
  EXPECT_NEAR(mean[0], 100, 0.1);
  EXPECT_NEAR(stddev[0], 5, 0.15);
  // Pixel-to-pixel independence: neighbours uncorrelated.
  const cv::Mat image = renderer.render(away).image;
  cv::Mat a, b;
  image(cv::Rect(0, 0, 639, 480)).convertTo(a, CV_64F);
  image(cv::Rect(1, 0, 639, 480)).convertTo(b, CV_64F);
  a -= 100;
  b -= 100;
  const double correlation = a.dot(b) / std::sqrt(a.dot(a) * b.dot(b));
  EXPECT_LT(std::abs(correlation), 0.02);

  options.noise_sigma = 0;
  SceneRenderer quiet(model, test::default_camera(), options);
  cv::meanStdDev(quiet.render(away).image, mean, stddev);
  EXPECT_EQ(mean[0], 100);
  EXPECT_EQ(stddev[0], 0);
}

// A real sensor integrates the light over each pixel, so an edge's rendered position follows the
// scene at every sub-pixel offset. Sampling the supersampled canvas at pixel centres would move
// it in steps of a third of a pixel (at supersampling 3): a dead zone in which a tracker's pose
// can settle anywhere (0.3 mm at the eye-in-hand cell's view).
TEST(SceneRenderer, EdgesFollowSubPixelMotionWithoutSteps) {
  PolygonSoup soup;
  soup.vertices = {{-0.05, -0.05, 0}, {0.05, -0.05, 0}, {0.05, 0.05, 0}, {-0.05, 0.05, 0}};
  soup.polygons = {{0, 1, 2, 3}};
  const Model plate = build_model(soup, {}, "plate");
  const CameraModel camera = test::default_camera();
  const auto& k = camera.intrinsics();
  SceneRenderer renderer(plate, camera, clean_options());
  constexpr double kDepth = 0.5;
  double worst = 0;
  for (int step = 0; step <= 24; ++step) {
    const double shift_px = step / 24.0;
    Eigen::Isometry3d camera_from_object = Eigen::Isometry3d::Identity();
    camera_from_object.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();  // plate faces the camera
    camera_from_object.translation() = Eigen::Vector3d(shift_px * kDepth / k.fx, 0, kDepth);
    const cv::Mat image = renderer.render(camera_from_object).image;
    const double edge_true = k.fx * (camera_from_object.translation().x() - 0.05) / kDepth + k.cx;
    const double inside = image.at<std::uint8_t>(static_cast<int>(k.cy), static_cast<int>(k.cx));
    const double outside = image.at<std::uint8_t>(static_cast<int>(k.cy), 5);
    ASSERT_GT(inside - outside, 50) << "the plate is not in view";
    // Coverage c of pixel u (spanning u -+ 0.5) by a left edge at e: clamp(u + 0.5 - e, 0, 1),
    // so over a window [u0, u1] around the edge, e = u1 + 0.5 - sum of coverages.
    const int u0 = static_cast<int>(edge_true) - 4, u1 = static_cast<int>(edge_true) + 4;
    double sum = 0;
    int rows = 0;
    for (int v = static_cast<int>(k.cy) - 60; v <= static_cast<int>(k.cy) + 60; ++v, ++rows) {
      for (int u = u0; u <= u1; ++u) sum += (image.at<std::uint8_t>(v, u) - outside) / (inside - outside);
    }
    const double edge_rendered = u1 + 0.5 - sum / rows;
    worst = std::max(worst, std::abs(edge_rendered - edge_true));
  }
  EXPECT_LT(worst, 0.03) << "px";
}

TEST(SceneRenderer, DeterministicGivenASeed) {
  const Model model = load_obj(test::ship_part_path());
  RenderOptions options;
  options.manufacturing_error = 5e-4;
  options.occlusion.fraction = 0.1;
  const Eigen::Isometry3d pose = test::look_at(Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(0, 0, 0.01));
  SceneRenderer a(model, test::default_camera(), options), b(model, test::default_camera(), options);
  const cv::Mat a1 = a.render(pose).image, a2 = a.render(pose).image;
  const cv::Mat b1 = b.render(pose).image, b2 = b.render(pose).image;
  EXPECT_EQ(cv::norm(a1, b1, cv::NORM_INF), 0);
  EXPECT_EQ(cv::norm(a2, b2, cv::NORM_INF), 0);
  EXPECT_GT(cv::norm(a1, a2, cv::NORM_L1), 0) << "noise must change from frame to frame";
  options.seed = 2;
  SceneRenderer c(model, test::default_camera(), options);
  EXPECT_GT(cv::norm(a1, c.render(pose).image, cv::NORM_L1), 0);
  a.reset_noise(1);
  EXPECT_EQ(cv::norm(a.render(pose).image, a1, cv::NORM_INF), 0) << "reset_noise restarts the sequence";
}

TEST(SceneRenderer, ManufacturingErrorShiftsPlanesByUpToHalfAMillimetre) {
  const Model model = load_obj(test::ship_part_path());
  RenderOptions options = clean_options();
  options.manufacturing_error = 5e-4;
  SceneRenderer renderer(model, test::default_camera(), options);
  const Model& built = renderer.rendered_model();
  ASSERT_EQ(built.vertices.size(), model.vertices.size());
  double largest = 0;
  for (size_t v = 0; v < model.vertices.size(); ++v) largest = std::max(largest, (built.vertices[v] - model.vertices[v]).norm());
  EXPECT_GT(largest, 1e-4);
  EXPECT_LE(largest, 5e-4 * std::sqrt(3.0) + 1e-12);
  // Every face's vertices lie on its shifted plane; shifts are within bounds.
  for (size_t f = 0; f < built.faces.size(); ++f) {
    const Face& face = built.faces[f];
    EXPECT_LE(std::abs(face.plane[3] - model.faces[f].plane[3]), 5e-4 + 1e-12);
    for (int v : face.vertices) EXPECT_NEAR(face.plane.head<3>().dot(built.vertices[v]) + face.plane[3], 0, 1e-9);
  }
  // The image differs from the nominal part's.
  SceneRenderer nominal(model, test::default_camera(), clean_options());
  const Eigen::Isometry3d pose = test::look_at(Eigen::Vector3d(0.1, -0.2, 0.3), Eigen::Vector3d(0, 0, 0.01));
  EXPECT_GT(cv::norm(renderer.render(pose).image, nominal.render(pose).image, cv::NORM_L1), 1000);
}

TEST(SceneRenderer, BrightDisksAppearAtTheirProjection) {
  const Model model = load_obj(test::ship_part_path());
  const CameraModel camera = test::default_camera();
  SceneRenderer renderer(model, camera, clean_options());
  const Eigen::Isometry3d pose = test::look_at(Eigen::Vector3d(0.0, -0.1, 0.4), Eigen::Vector3d(0, 0, 0));
  const std::vector<BrightDisk> disks = {{Eigen::Vector3d(0.03, -0.02, 0.25), 0.004, 250},
                                         {Eigen::Vector3d(-0.05, 0.04, 0.3), 0.003, 250}};
  const cv::Mat image = renderer.render(pose, disks).image;
  for (const auto& disk : disks) {
    Eigen::Vector2d center;
    ASSERT_TRUE(camera.project(disk.center_in_camera, center));
    const double radius = camera.intrinsics().fx * disk.radius / disk.center_in_camera.z();
    // Intensity-weighted centroid of the bright pixels around the projection.
    double sx = 0, sy = 0, sw = 0;
    const int r = static_cast<int>(radius) + 3;
    for (int y = static_cast<int>(center.y()) - r; y <= static_cast<int>(center.y()) + r; ++y)
      for (int x = static_cast<int>(center.x()) - r; x <= static_cast<int>(center.x()) + r; ++x) {
        const double w = std::max(0, image.at<std::uint8_t>(y, x) - 235);
        sx += w * x;
        sy += w * y;
        sw += w;
      }
    ASSERT_GT(sw, 0);
    EXPECT_NEAR(sx / sw, center.x(), 0.2);
    EXPECT_NEAR(sy / sw, center.y(), 0.2);
    EXPECT_EQ(image.at<std::uint8_t>(static_cast<int>(std::lround(center.y())), static_cast<int>(std::lround(center.x()))), 250);
  }
}

TEST(SceneRenderer, OccluderCoversTheRequestedFraction) {
  const Model model = load_obj(test::ship_part_path());
  const CameraModel camera = test::default_camera();
  const Eigen::Isometry3d pose = test::look_at(Eigen::Vector3d(0.0, -0.15, 0.45), Eigen::Vector3d(0, 0, 0));
  for (bool ellipse : {false, true}) {
    RenderOptions options = clean_options();
    options.occlusion.fraction = 0.2;
    options.occlusion.ellipse = ellipse;
    options.occlusion.grey = 7;  // a grey the part and background never have
    SceneRenderer renderer(model, camera, options);
    const cv::Mat image = renderer.render(pose).image;
    // The part's image bounding box, from its projected vertices.
    cv::Rect2d box(1e9, 1e9, 0, 0);
    double x1 = -1e9, y1 = -1e9;
    for (const auto& v : model.vertices) {
      Eigen::Vector2d p;
      camera.project(pose * v, p);
      box.x = std::min(box.x, p.x());
      box.y = std::min(box.y, p.y());
      x1 = std::max(x1, p.x());
      y1 = std::max(y1, p.y());
    }
    const double part_area = (x1 - box.x) * (y1 - box.y);
    const double covered = cv::countNonZero(image == 7);
    EXPECT_NEAR(covered / part_area, 0.2, 0.02) << (ellipse ? "ellipse" : "rectangle");
  }
}

TEST(SceneRenderer, BlurWidensEdges) {
  const Model model = load_obj(test::ship_part_path());
  RenderOptions sharp = clean_options(), blurred = clean_options();
  blurred.blur_sigma = 1.5;
  const Eigen::Isometry3d pose = test::look_at(Eigen::Vector3d(0.0, -0.15, 0.35), Eigen::Vector3d(0, 0, 0));
  SceneRenderer a(model, test::default_camera(), sharp), b(model, test::default_camera(), blurred);
  cv::Mat ga, gb;
  cv::Sobel(a.render(pose).image, ga, CV_32F, 1, 0);
  cv::Sobel(b.render(pose).image, gb, CV_32F, 1, 0);
  double max_a, max_b;
  cv::minMaxLoc(cv::abs(ga), nullptr, &max_a);
  cv::minMaxLoc(cv::abs(gb), nullptr, &max_b);
  EXPECT_LT(max_b, 0.6 * max_a);
}

TEST(SceneRenderer, TexturedBackgroundIsClutteredAndMovesWithTheTable) {
  const Model model = load_obj(test::ship_part_path());
  RenderOptions options;
  options.noise_sigma = 0;
  SceneRenderer renderer(model, test::default_camera(), options);
  const Eigen::Isometry3d pose = test::look_at(Eigen::Vector3d(0.25, 0.3, 0.3), Eigen::Vector3d(0.2, 0.3, 0), Eigen::Vector3d::UnitY());
  const cv::Mat image = renderer.render(pose).image;
  cv::Scalar mean, stddev;
  cv::meanStdDev(image, mean, stddev);
  EXPECT_GT(stddev[0], 10) << "clutter";
  // Moving the camera by 1 cm along x moves the texture by fx * 0.01 / 0.3 = 26.7 px.
  Eigen::Isometry3d moved = pose;
  moved.translation() -= pose.linear() * Eigen::Vector3d(0.01, 0, 0);
  const cv::Mat shifted = renderer.render(moved).image;
  const int dx = static_cast<int>(std::lround(800 * 0.01 / 0.3));
  const cv::Mat left = image(cv::Rect(dx + 50, 50, 400, 300)), right = shifted(cv::Rect(50, 50, 400, 300));
  cv::Mat diff;
  cv::absdiff(left, right, diff);
  EXPECT_LT(cv::mean(diff)[0], 4.0) << "texture shifted by the camera motion";
  cv::absdiff(image(cv::Rect(50, 50, 400, 300)), right, diff);
  EXPECT_GT(cv::mean(diff)[0], 4.0);
}

TEST(Chessboard, CornersAreFoundWhereTheyProject) {
  CameraIntrinsics k;
  k.distortion_model = geometry::DistortionModel::kPlumbBob;
  k.distortion = {-0.15, 0.03, 0, 0, 0};
  const CameraModel camera(k);
  ChessboardSpec spec;  // 9 x 6 squares of 25 mm
  // Board frame z points away from the camera (OpenCV's convention).
  const Eigen::Vector3d centre(4.5 * spec.square, 3 * spec.square, 0);
  const Eigen::Isometry3d camera_from_board =
      test::look_at(centre + Eigen::Vector3d(0.08, -0.05, -0.45), centre, -Eigen::Vector3d::UnitY());
  RenderOptions options;
  options.noise_sigma = 1.5;
  const cv::Mat image = render_chessboard(spec, camera_from_board, camera, options);
  std::vector<cv::Point2f> found;
  ASSERT_TRUE(cv::findChessboardCorners(image, cv::Size(spec.cols - 1, spec.rows - 1), found));
  cv::cornerSubPix(image, found, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 50, 1e-3));
  const auto corners = chessboard_inner_corners(spec);
  ASSERT_EQ(found.size(), corners.size());
  double worst = 0;
  for (const auto& corner : corners) {
    Eigen::Vector2d expected;
    ASSERT_TRUE(camera.project(camera_from_board * corner, expected));
    double nearest = 1e9;
    for (const auto& f : found) nearest = std::min(nearest, std::hypot(f.x - expected.x(), f.y - expected.y()));
    worst = std::max(worst, nearest);
  }
  std::printf("chessboard: worst corner error %.3f px\n", worst);
  EXPECT_LT(worst, 0.25);
}

}  // namespace
}  // namespace vigor::scene
