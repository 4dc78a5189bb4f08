#include "vigor/ibvs_servo/patch_points.hpp"

#include "vigor/stereo/patch_pose.hpp"
#include "vigor/stereo/triangulation.hpp"

namespace vigor::ibvs_servo {

namespace {
void fill_from_pose(PatchPoints& out, const stereo::PatchLayout& layout,
                    const Eigen::Isometry3d& base_from_flange) {
  out.base_from_flange = base_from_flange;
  for (std::size_t i = 0; i < layout.size(); ++i) {
    out.in_base[stereo::PatchLayout::id_of(i)] = base_from_flange * layout.positions[i];
  }
}
}  // namespace

PatchPoints locate_patches(const std::vector<CameraPatches>& cameras,
                           const stereo::PatchLayout& layout,
                           const std::optional<Eigen::Isometry3d>& last_base_from_flange) {
  PatchPoints out;
  std::vector<std::size_t> indices;
  std::vector<Eigen::Vector3d> points;
  for (std::size_t i = 0; i < layout.size(); ++i) {
    const std::uint32_t id = stereo::PatchLayout::id_of(i);
    std::vector<stereo::CameraView> views;
    std::vector<Eigen::Vector2d> pixels;
    for (const auto& c : cameras) {
      const auto it = c.pixels.find(id);
      if (it == c.pixels.end()) continue;
      views.push_back({c.camera, c.camera_from_base});
      pixels.push_back(it->second);
    }
    if (views.size() < 2) continue;
    if (const auto t = stereo::triangulate(views, pixels)) {
      indices.push_back(i);
      points.push_back(t->point_in_base);
    }
  }
  if (indices.size() >= 3) {
    if (const auto fit = stereo::fit_layout_to_points(layout, indices, points)) {
      fill_from_pose(out, layout, fit->base_from_flange);
      // The triangulated points themselves where there are some: they carry no layout error.
      for (std::size_t k = 0; k < indices.size(); ++k) {
        out.in_base[stereo::PatchLayout::id_of(indices[k])] = points[k];
      }
      out.method = "stereo";
      return out;
    }
  }
  // One camera: the one that sees the most patches.
  std::size_t best = cameras.size();
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    if (best == cameras.size() || cameras[c].pixels.size() > cameras[best].pixels.size()) best = c;
  }
  if (best == cameras.size()) return out;
  const CameraPatches& cam = cameras[best];
  std::vector<std::size_t> seen;
  std::vector<Eigen::Vector2d> pixels;
  for (std::size_t i = 0; i < layout.size(); ++i) {
    const auto it = cam.pixels.find(stereo::PatchLayout::id_of(i));
    if (it == cam.pixels.end()) continue;
    seen.push_back(i);
    pixels.push_back(it->second);
  }
  std::optional<Eigen::Isometry3d> guess;
  if (last_base_from_flange) guess = cam.camera_from_base * *last_base_from_flange;
  const auto pose = stereo::fit_patch_pose(layout, *cam.camera, seen, pixels, guess);
  if (!pose) return out;
  fill_from_pose(out, layout, cam.camera_from_base.inverse() * pose->camera_from_flange);
  out.method = "pnp " + std::to_string(best);
  return out;
}

}  // namespace vigor::ibvs_servo
