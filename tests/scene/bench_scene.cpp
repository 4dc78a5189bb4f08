// Per-frame costs: BSP traversal, visible edges by exact clipping vs the paper's layer map,
// the ray-casting reference, and the scene renderer at 640x480.
//   bench_scene --benchmark_format=console

#include <benchmark/benchmark.h>

#include <random>

#include <vigor/scene/bsp.hpp>
#include <vigor/scene/renderer.hpp>

#include "test_support.hpp"

namespace vigor::scene {
namespace {

std::vector<Eigen::Isometry3d> views(int count, double d0, double d1) {
  std::mt19937 rng(99);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < count; ++i) poses.push_back(test::random_view(rng, d0, d1, 0.3));
  return poses;
}

const Model& model_for(int which) {
  static const Model ship = load_obj(test::ship_part_path());
  static const Model comb = load_obj(test::comb_path());
  return which == 0 ? ship : comb;
}

void BM_BspTraversal(benchmark::State& state) {
  const BspTree tree(model_for(static_cast<int>(state.range(0))));
  const auto poses = views(64, 0.3, 0.5);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(tree.front_to_back(poses[i++ % poses.size()].inverse().translation()));
}
BENCHMARK(BM_BspTraversal)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void visible_edges(benchmark::State& state, VisibilityMethod method) {
  const BspTree tree(model_for(static_cast<int>(state.range(0))));
  const auto camera = test::default_camera();
  const auto poses = views(64, 0.3, 0.5);
  VisibilityOptions options;
  options.method = method;
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(tree.visible_segments(poses[i++ % poses.size()], camera, options));
}
void BM_VisibleEdgesExactClipping(benchmark::State& state) { visible_edges(state, VisibilityMethod::kExactClipping); }
void BM_VisibleEdgesLayerMap(benchmark::State& state) { visible_edges(state, VisibilityMethod::kLayerMap); }
BENCHMARK(BM_VisibleEdgesExactClipping)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_VisibleEdgesLayerMap)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_VisibleEdgesRayCasting(benchmark::State& state) {
  const Model& model = model_for(static_cast<int>(state.range(0)));
  const auto poses = views(64, 0.3, 0.5);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(visible_segments_raycast(model, poses[i++ % poses.size()], 2e-4));
}
BENCHMARK(BM_VisibleEdgesRayCasting)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// range(0): 0 plain (uniform background, no noise), 1 default (texture, noise), 2 default +
// radial distortion, 3 default + distortion + blur + occluder + manufacturing error.
void BM_RenderShipPart(benchmark::State& state) {
  geometry::CameraIntrinsics k;
  RenderOptions options;
  const int variant = static_cast<int>(state.range(0));
  if (variant == 0) {
    options.background.textured = false;
    options.noise_sigma = 0;
  }
  if (variant >= 2) {
    k.distortion_model = geometry::DistortionModel::kPlumbBob;
    k.distortion = {-0.2, 0.05, 0, 0, 0};
  }
  if (variant == 3) {
    options.blur_sigma = 0.8;
    options.occlusion.fraction = 0.15;
    options.manufacturing_error = 5e-4;
  }
  options.supersampling = static_cast<int>(state.range(1));
  SceneRenderer renderer(model_for(0), geometry::CameraModel(k), options);
  const auto poses = views(16, 0.3, 0.4);
  size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(renderer.render(poses[i++ % poses.size()]));
}
BENCHMARK(BM_RenderShipPart)
    ->Args({0, 3})->Args({1, 3})->Args({2, 3})->Args({3, 3})->Args({1, 2})->Args({1, 4})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace vigor::scene

BENCHMARK_MAIN();
