#include "vigor/sim_camera/render_config.hpp"

#include "vigor/runtime/parameters.hpp"

namespace vigor::sim_camera {

void RenderConfig::declare_render(runtime::Parameters& p) {
  using runtime::Range;
  p.declare("render.supersampling", supersampling, 3,
            "canvas pixels per image pixel each way (anti-aliasing)", Range{1, 8});
  p.declare("render.noise_sigma", noise_sigma, 2.0, "Gaussian sensor noise, grey levels",
            Range{0, 100});
  p.declare("render.blur_sigma", blur_sigma, 0.0, "Gaussian blur (defocus), pixels", Range{0, 20});
  p.declare("render.clutter", clutter, true,
            "textured table (background clutter) under the part; false: uniform grey");
  p.declare("render.background_grey", background_grey, 60.0,
            "grey of the uniform background and mean of the clutter", Range{0, 255});
  p.declare("render.clutter_seed", clutter_seed, 1, "seed of the clutter texture", Range{0, 2e9});
  p.declare("render.occlusion.fraction", occlusion_fraction, 0.0,
            "fraction of the part's image box hidden by an occluder (0: none)", Range{0, 1});
  p.declare("render.occlusion.ellipse", occlusion_ellipse, false,
            "elliptic occluder instead of a rectangle");
  p.declare("render.manufacturing_error", manufacturing_error, 0.0,
            "each plane of the part shifted by up to this, m: the part differs from its model",
            Range{0, 0.05});
  p.declare("render.seed", seed, 1,
            "seed of the noise, albedo, occluder and manufacturing error (same seed, same images)",
            Range{0, 2e9});
}

scene::RenderOptions RenderConfig::render_options() const {
  scene::RenderOptions o;
  o.supersampling = supersampling;
  o.noise_sigma = noise_sigma;
  o.blur_sigma = blur_sigma;
  o.background.textured = clutter;
  o.background.grey = background_grey;
  o.background.texture_seed = static_cast<std::uint64_t>(clutter_seed);
  o.occlusion.fraction = occlusion_fraction;
  o.occlusion.ellipse = occlusion_ellipse;
  o.manufacturing_error = manufacturing_error;
  o.seed = static_cast<std::uint64_t>(seed);
  return o;
}

}  // namespace vigor::sim_camera
