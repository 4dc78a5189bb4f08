#include <vigor/scene/renderer.hpp>

#include <cmath>
#include <random>

#include "background.hpp"
#include "canvas.hpp"
#include "manufacturing_error.hpp"
#include "planar_target.hpp"

namespace vigor::scene {

struct SceneRenderer::Impl {
  Impl(const Model& input, const geometry::CameraModel& camera, const RenderOptions& opts)
      : options(opts),
        model(detail::with_shifted_planes(input, opts.manufacturing_error, opts.seed ^ 0x9e3779b97f4a7c15ull)),
        tree(model),
        pipeline(camera, opts.supersampling),
        background(opts.background),
        noise_rng(opts.seed) {
    std::mt19937_64 rng(opts.seed * 2654435761ull + 7);
    std::uniform_real_distribution<double> uniform(0, 1);
    // Slightly different albedo per face, so that parallel faces are not exactly the same grey.
    for (size_t f = 0; f < model.faces.size(); ++f) albedo.push_back(1.0 + opts.albedo_variation * (2 * uniform(rng) - 1));
    occluder_center = {0.25 + 0.5 * uniform(rng), 0.25 + 0.5 * uniform(rng)};
    occluder_aspect = 0.5 + 1.5 * uniform(rng);
    light = opts.light_in_object.normalized();
  }

  double shade(const Eigen::Vector3d& normal, double surface_albedo) const {
    return surface_albedo * (options.ambient + options.diffuse * std::max(0.0, normal.dot(light)));
  }

  // The targets that face the camera, projected; those on a face listed under it, the others
  // under -1.
  void project_targets(const std::vector<PlanarTarget>& targets,
                       const Eigen::Isometry3d& camera_from_object) {
    projected.clear();
    on_face.assign(model.faces.size(), {});
    loose.clear();
    const double tolerance = 1e-3 + options.manufacturing_error;
    for (const auto& t : targets) {
      const Eigen::Vector3d n = t.normal.normalized();
      auto p = detail::project_target(t, camera_from_object, pipeline.pinhole(),
                                      shade(n, t.white_albedo), shade(n, t.black_albedo));
      if (!p) continue;
      const int face = detail::face_of_target(model, t, tolerance);
      (face >= 0 ? on_face[face] : loose).push_back(projected.size());
      projected.push_back(std::move(*p));
    }
  }

  void draw_model(const Eigen::Isometry3d& camera_from_object) {
    const Eigen::Vector3d eye = camera_from_object.inverse().translation();
    std::vector<Eigen::Vector3d> points;
    std::vector<Eigen::Vector2d> window;
    for (int index : tree.back_to_front(eye)) {  // painter's order
      const Fragment& fragment = tree.fragments()[index];
      const Eigen::Vector4d& plane = model.faces[fragment.face].plane;
      const double facing = plane.head<3>().dot(eye) + plane[3] >= 0 ? 1.0 : -1.0;
      const double grey = shade(facing * plane.head<3>(), albedo[fragment.face]);
      points.clear();
      for (const auto& p : fragment.points) points.push_back(camera_from_object * p);
      pipeline.fill_polygon(points, grey);
      // The targets printed on this face, clipped to the fragment: what is drawn later (nearer)
      // covers them as it covers the fragment.
      const auto& printed = on_face[fragment.face];
      if (printed.empty()) continue;
      window.clear();
      bool in_front = true;
      for (const auto& p : points) {
        in_front = in_front && p.z() > 1e-3;
        window.push_back(pipeline.pinhole().project(p));
      }
      if (!in_front) continue;  // the camera is among the faces: no target view worth drawing
      for (std::size_t t : printed) detail::draw_target(pipeline, projected[t], &window);
    }
    for (std::size_t t : loose) detail::draw_target(pipeline, projected[t]);
  }

  void draw_occluder() {
    const double fraction = options.occlusion.fraction;
    if (fraction <= 0) return;
    const cv::Rect part = pipeline.drawn_bounds();
    if (part.empty()) return;
    const double area = fraction * part.area();
    const Eigen::Vector2d center(part.x + occluder_center.x() * part.width, part.y + occluder_center.y() * part.height);
    std::vector<Eigen::Vector2d> outline;
    if (options.occlusion.ellipse) {
      const double a = std::sqrt(area * occluder_aspect / M_PI), b = area / (M_PI * a);
      for (int i = 0; i < 64; ++i) {
        const double t = 2 * M_PI * i / 64;
        outline.emplace_back(center + Eigen::Vector2d(a * std::cos(t), b * std::sin(t)));
      }
    } else {
      const double w = std::sqrt(area * occluder_aspect), h = area / w;
      outline = {center + Eigen::Vector2d(-w / 2, -h / 2), center + Eigen::Vector2d(w / 2, -h / 2),
                 center + Eigen::Vector2d(w / 2, h / 2), center + Eigen::Vector2d(-w / 2, h / 2)};
    }
    pipeline.fill_image_polygon(outline, options.occlusion.grey);
  }

  RenderOptions options;
  Model model;
  BspTree tree;
  detail::ImagePipeline pipeline;
  detail::TableBackground background;
  cv::RNG noise_rng;
  std::vector<double> albedo;
  Eigen::Vector2d occluder_center;
  double occluder_aspect = 1;
  Eigen::Vector3d light;
  std::vector<detail::ProjectedTarget> projected;  // this frame's targets
  std::vector<std::vector<std::size_t>> on_face;   // per face: indices into projected
  std::vector<std::size_t> loose;                  // on no face: drawn over the model
};

SceneRenderer::SceneRenderer(const Model& model, const geometry::CameraModel& camera, RenderOptions options)
    : impl_(std::make_unique<Impl>(model, camera, options)) {}
SceneRenderer::~SceneRenderer() = default;
SceneRenderer::SceneRenderer(SceneRenderer&&) noexcept = default;
SceneRenderer& SceneRenderer::operator=(SceneRenderer&&) noexcept = default;

RenderedFrame SceneRenderer::render(const Eigen::Isometry3d& camera_from_object,
                                    const std::vector<BrightDisk>& disks,
                                    const std::vector<PlanarTarget>& targets) {
  Impl& r = *impl_;
  r.project_targets(targets, camera_from_object);
  r.draw_model(camera_from_object);
  for (const auto& disk : disks) r.pipeline.fill_disk(disk.center_in_camera, disk.radius, disk.grey);
  r.draw_occluder();
  const cv::Mat table = r.background.render(camera_from_object, r.pipeline.pinhole());
  const detail::PostProcessing post{r.options.blur_sigma, r.options.noise_sigma};
  return {r.pipeline.compose(table, r.options.background.grey, post, r.noise_rng), camera_from_object};
}

const Model& SceneRenderer::rendered_model() const { return impl_->model; }
const geometry::CameraModel& SceneRenderer::camera() const { return impl_->pipeline.camera(); }
void SceneRenderer::reset_noise(std::uint64_t seed) { impl_->noise_rng = cv::RNG(seed); }

}  // namespace vigor::scene
