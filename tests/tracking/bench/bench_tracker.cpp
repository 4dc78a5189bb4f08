// One whole tracking step on a 640x480 render of the mock-up (~570 nodes), still and moving, and
// its pieces:
// BSP visibility alone, node sampling, the 1-D searches, the robust solve.
#include <benchmark/benchmark.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdlib>
#include <vector>

#include <vigor/scene/renderer.hpp>
#include <vigor/edge_tracker/bsp_visibility.hpp>
#include <vigor/edge_tracker/edge_tracker.hpp>

#include "../scene_views.hpp"

namespace {

using namespace vigor;

using edge_tracker::testing::look_at;

struct Fixture {
  Fixture()
      : model(scene::load_obj(edge_tracker::testing::ship_part_path())),
        camera(geometry::CameraIntrinsics{}),
        truth(look_at({0.17, -0.24, 0.27}, {0.0, 0.0, 0.01})),
        visibility(std::make_shared<edge_tracker::BspVisibility>(model)) {
    scene::SceneRenderer renderer(model, camera, {});
    image = renderer.render(truth).image;
  }
  scene::Model model;
  geometry::CameraModel camera;
  Eigen::Isometry3d truth;
  std::shared_ptr<edge_tracker::BspVisibility> visibility;
  cv::Mat image;
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_TrackStep(benchmark::State& state) {
  spdlog::set_level(spdlog::level::warn);
  Fixture& f = fixture();
  edge_tracker::EdgeTracker tracker(f.visibility, f.camera);
  tracker.initialise(f.truth);
  edge_tracker::TrackResult r;
  for (auto _ : state) {
    r = tracker.track(f.image);
    benchmark::DoNotOptimize(r);
  }
  state.counters["nodes"] = r.nodes_sampled;
  state.counters["matched"] = r.nodes_matched;
  state.counters["iterations"] = r.iterations;
}
BENCHMARK(BM_TrackStep)->Unit(benchmark::kMillisecond);

// The same step on a moving camera (what the cell sees): 24 frames along an arc around the part,
// 0.4 deg and ~2 mm of camera motion per frame (10 deg/s, 5 cm/s at 25 Hz), played forwards and
// backwards so that the motion never jumps. Every step starts from the previous frame's pose,
// so the solver iterates as it does in the sequence experiment.
struct MovingFixture {
  MovingFixture() {
    Fixture& f = fixture();
    scene::SceneRenderer renderer(f.model, f.camera, {});
    const Eigen::Vector3d target(0.0, 0.0, 0.01);
    const Eigen::Vector3d start(0.17, -0.24, 0.27);
    for (int i = 0; i < kFrames; ++i) {
      const double angle = 0.4 * i * M_PI / 180;
      const Eigen::Vector3d eye =
          target + Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()) * (start - target);
      truths.push_back(look_at(eye, target));
      images.push_back(renderer.render(truths.back()).image);
    }
  }
  static constexpr int kFrames = 24;
  std::vector<Eigen::Isometry3d> truths;
  std::vector<cv::Mat> images;
};

void BM_TrackStepMoving(benchmark::State& state) {
  spdlog::set_level(spdlog::level::warn);
  static MovingFixture m;
  Fixture& f = fixture();
  edge_tracker::EdgeTracker tracker(f.visibility, f.camera);
  tracker.initialise(m.truths.front());
  edge_tracker::TrackResult r;
  int frame = 0, direction = 1;
  double iterations = 0, steps = 0, lost = 0;
  for (auto _ : state) {
    r = tracker.track(m.images[frame]);
    benchmark::DoNotOptimize(r);
    iterations += r.iterations;
    lost += r.status == edge_tracker::TrackStatus::kLost;
    ++steps;
    if (frame + direction < 0 || frame + direction >= MovingFixture::kFrames) direction = -direction;
    frame += direction;
  }
  state.counters["nodes"] = r.nodes_sampled;
  state.counters["iterations"] = iterations / steps;
  state.counters["lost"] = lost;
}
BENCHMARK(BM_TrackStepMoving)->Unit(benchmark::kMillisecond);

void BM_BspVisibility(benchmark::State& state) {
  Fixture& f = fixture();
  size_t segments = 0;
  for (auto _ : state) {
    const auto s = f.visibility->visible_segments(f.truth, f.camera);
    segments = s.size();
    benchmark::DoNotOptimize(s.data());
  }
  state.counters["segments"] = static_cast<double>(segments);
}
BENCHMARK(BM_BspVisibility)->Unit(benchmark::kMicrosecond);

void BM_NodeSampling(benchmark::State& state) {
  Fixture& f = fixture();
  const auto segments = f.visibility->visible_segments(f.truth, f.camera);
  const edge_tracker::NodeSampler sampler;
  size_t nodes = 0;
  for (auto _ : state) {
    const auto n = sampler.sample(segments, f.truth, f.camera);
    nodes = n.size();
    benchmark::DoNotOptimize(n.data());
  }
  state.counters["nodes"] = static_cast<double>(nodes);
}
BENCHMARK(BM_NodeSampling)->Unit(benchmark::kMicrosecond);

void BM_EdgeSearches(benchmark::State& state) {
  Fixture& f = fixture();
  const auto nodes = edge_tracker::NodeSampler().sample(
      f.visibility->visible_segments(f.truth, f.camera), f.truth, f.camera);
  const edge_tracker::EdgeSearch search;
  for (auto _ : state) {
    for (const auto& node : nodes) {
      benchmark::DoNotOptimize(search.search(f.image, node.pixel, node.normal));
    }
  }
  state.counters["nodes"] = static_cast<double>(nodes.size());
}
BENCHMARK(BM_EdgeSearches)->Unit(benchmark::kMicrosecond);

void BM_RobustSolve(benchmark::State& state) {
  Fixture& f = fixture();
  std::vector<edge_tracker::Measurement> measurements;
  const edge_tracker::EdgeSearch search;
  for (const auto& node : edge_tracker::NodeSampler().sample(
           f.visibility->visible_segments(f.truth, f.camera), f.truth, f.camera)) {
    measurements.push_back({node, search.search(f.image, node.pixel, node.normal)});
  }
  const edge_tracker::PoseSolver solver;
  for (auto _ : state) {
    benchmark::DoNotOptimize(solver.solve(measurements, f.truth, f.camera));
  }
}
BENCHMARK(BM_RobustSolve)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
