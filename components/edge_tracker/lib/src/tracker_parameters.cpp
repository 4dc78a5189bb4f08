#include "vigor/edge_tracker/tracker_parameters.hpp"

namespace vigor::edge_tracker {

void declare_tracker_parameters(runtime::Parameters& p, EdgeTrackerConfig& c,
                                const std::string& prefix) {
  const EdgeTrackerConfig d;  // the defaults live in the structs
  auto key = [&prefix](const char* name) { return prefix + name; };

  p.declare(key("sampling.spacing_px"), c.sampling.spacing_px, d.sampling.spacing_px,
            "image distance between tracking nodes along an edge (px)", {1.0, 200.0});
  p.declare(key("sampling.min_spacing_px"), c.sampling.min_spacing_px, d.sampling.min_spacing_px,
            "finest spacing for a small object in the image (px)", {0.5, 200.0});
  p.declare(key("sampling.min_nodes"), c.sampling.min_nodes, d.sampling.min_nodes,
            "fewer nodes at spacing_px: the spacing shrinks towards min_spacing_px (0: never)",
            {0.0, 100000.0});
  p.declare(key("sampling.max_nodes"), c.sampling.max_nodes, d.sampling.max_nodes,
            "more nodes at spacing_px: the spacing grows (the time budget; 0: never)",
            {0.0, 100000.0});
  p.declare(key("sampling.border_margin_px"), c.sampling.border_margin_px,
            d.sampling.border_margin_px, "nodes nearer the border are dropped (px)", {0.0, 200.0});
  p.declare(key("sampling.min_segment_px"), c.sampling.min_segment_px, d.sampling.min_segment_px,
            "visible edge pieces shorter than this get no node (px)", {0.0, 1000.0});
  p.declare(key("sampling.min_edge_separation_px"), c.sampling.min_edge_separation_px,
            d.sampling.min_edge_separation_px,
            "nodes on two nearly parallel edges closer than this in the image are dropped on both "
            "(the search cannot tell them apart; 0: keep)",
            {0.0, 50.0});

  p.declare(key("search.range_px"), c.search.range_px, d.search.range_px,
            "1-D search range either side of a node along the normal (px)", {1.0, 100.0});
  p.declare(key("search.gradient_threshold"), c.search.gradient_threshold,
            d.search.gradient_threshold, "smoothed intensity derivative for an edge (grey/px)",
            {0.0, 255.0});
  p.declare(key("search.max_hypotheses"), c.search.max_hypotheses, d.search.max_hypotheses,
            "edge hypotheses kept per node", {1.0, 10.0});
  p.declare(key("search.smoothing_sigma_px"), c.search.smoothing_sigma_px,
            d.search.smoothing_sigma_px, "derivative-of-Gaussian sigma along the normal (px)",
            {0.3, 5.0});
  p.declare(key("search.tangent_half_width"), c.search.tangent_half_width,
            d.search.tangent_half_width, "profile averaged over +-this along the edge (px)",
            {0.0, 5.0});

  p.declare(key("solver.max_iterations"), c.solver.max_iterations, d.solver.max_iterations,
            "Gauss-Newton iterations per pass", {1.0, 100.0});
  p.declare(key("solver.min_sigma_px"), c.solver.min_sigma_px, d.solver.min_sigma_px,
            "floor of the robust scale (1.4826 MAD) of the residuals (px)", {0.01, 10.0});
  p.declare(key("solver.initial_min_sigma_px"), c.solver.initial_min_sigma_px,
            d.solver.initial_min_sigma_px,
            "floor of the robust scale at a solve's first iteration, halved at each next one "
            "down to min_sigma_px (px; 0: none): image motion seen along a few edges only still "
            "counts",
            {0.0, 20.0});
  p.declare(key("solver.convergence_step"), c.solver.convergence_step, d.solver.convergence_step,
            "Gauss-Newton stops when the update is below this (m, rad)", {1e-12, 1e-3});
  p.declare(key("solver.tukey_c"), c.solver.tukey_c, d.solver.tukey_c,
            "Tukey constant in units of the robust scale", {1.0, 20.0});
  p.declare(key("solver.estimate_intrinsics"), c.solver.estimate_intrinsics,
            d.solver.estimate_intrinsics, "estimate fx, fy, cx, cy on line (paper §2.6)");
  p.declare(key("solver.intrinsics_prior_px"), c.solver.intrinsics_prior_px,
            d.solver.intrinsics_prior_px, "prior std of each intrinsic around the calibration (px)",
            {0.01, 1000.0});
  p.declare(key("intrinsics_memory_frames"), c.intrinsics_memory_frames, d.intrinsics_memory_frames,
            "on-line intrinsics: frames over which the images' information fades", {1.0, 1e6});

  p.declare(key("quality.min_nodes"), c.quality.min_nodes, d.quality.min_nodes,
            "fewer visible nodes: LOST", {7.0, 100000.0});
  p.declare(key("quality.min_inliers"), c.quality.min_inliers, d.quality.min_inliers,
            "fewer inliers: LOST", {7.0, 100000.0});
  p.declare(key("quality.min_inlier_fraction"), c.quality.min_inlier_fraction,
            d.quality.min_inlier_fraction, "smaller inlier fraction: LOST", {0.0, 1.0});
  p.declare(key("quality.max_residual_px"), c.quality.max_residual_px, d.quality.max_residual_px,
            "larger inlier RMS residual: LOST (px)", {0.01, 100.0});
  p.declare(key("quality.max_translation_per_frame_m"), c.quality.max_translation_per_frame_m,
            d.quality.max_translation_per_frame_m, "larger jump in one frame: LOST (m)",
            {0.0001, 10.0});
  p.declare(key("quality.max_rotation_per_frame_rad"), c.quality.max_rotation_per_frame_rad,
            d.quality.max_rotation_per_frame_rad, "larger rotation in one frame: LOST (rad)",
            {0.0001, 3.2});
  p.declare(key("quality.max_projection_angle_deg"), c.quality.max_projection_angle_deg,
            d.quality.max_projection_angle_deg, "mean gradient/normal angle above this: LOST (deg)",
            {1.0, 90.0});

  p.declare(key("initialisation.range_px"), c.initialisation.range_px, d.initialisation.range_px,
            "search range while INITIALISING (px)", {1.0, 100.0});
  p.declare(key("initialisation.passes"), c.initialisation.passes, d.initialisation.passes,
            "sample + search + solve passes per INITIALISING image", {1.0, 20.0});
  p.declare(key("initialisation.hypotheses"), c.initialisation.hypotheses,
            d.initialisation.hypotheses,
            "starts tried on the first image after a (re)start: the start, shifted +-range_px in "
            "x and y, turned +-roll_deg (1..7)",
            {1.0, 7.0});
  p.declare(key("initialisation.roll_deg"), c.initialisation.roll_deg, d.initialisation.roll_deg,
            "turn of the roll hypotheses about the line of sight (deg)", {0.0, 89.0});
  p.declare(key("verification.min_contour_explained"), c.verification.min_contour_explained,
            d.verification.min_contour_explained,
            "before TRACKING: fraction of the visible-edge nodes that must match an image edge",
            {0.0, 1.0});
  p.declare(key("verification.min_gradient_agreement"), c.verification.min_gradient_agreement,
            d.verification.min_gradient_agreement,
            "before TRACKING: fraction of the nodes on an image gradient aligned with the edge "
            "normal",
            {0.0, 1.0});
  p.declare(key("verification.agreement_angle_deg"), c.verification.agreement_angle_deg,
            d.verification.agreement_angle_deg, "gradient within this of the normal: aligned (deg)",
            {1.0, 89.0});
  p.declare(key("verification.max_jump_px"), c.verification.max_jump_px, d.verification.max_jump_px,
            "before TRACKING: RMS image motion of the nodes beyond the predicted motion between "
            "consecutive images (px)",
            {0.01, 100.0});
  p.declare(key("passes_per_frame"), c.passes_per_frame, d.passes_per_frame,
            "sample + search + solve passes per image", {1.0, 10.0});
  p.declare(key("refine_range_px"), c.refine_range_px, d.refine_range_px,
            "search range after a converged pass (px; 0: search.range_px)", {0.0, 100.0});
  p.declare(key("visibility_once_per_frame"), c.visibility_once_per_frame,
            d.visibility_once_per_frame, "later passes reuse the first pass's visible edges");
  p.declare(key("frames_to_confirm"), c.frames_to_confirm, d.frames_to_confirm,
            "good frames before INITIALISING becomes TRACKING", {1.0, 1000.0});
  p.declare(key("recover_from_last_good"), c.recover_from_last_good, d.recover_from_last_good,
            "after LOST, restart from the last good pose on the next image");
  p.declare(key("motion.predict"), c.predict_motion, d.predict_motion,
            "start each image's search from the pose extrapolated at its time stamp (constant "
            "velocity of the last two tracked images): a camera that skips frames moves the image "
            "beyond the search range");
  p.declare(key("motion.max_frames_ahead"), c.prediction_max_frames_ahead,
            d.prediction_max_frames_ahead,
            "extrapolate at most this many inter-frame motions ahead (a longer gap: no prediction)",
            {0.0, 100.0});
}

}  // namespace vigor::edge_tracker
