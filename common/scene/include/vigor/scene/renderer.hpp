#pragma once
// Synthetic camera images of a model (the simulated cell): polygons shaded by a light, drawn in
// the BSP's painter's order on a supersampled canvas, area-averaged (anti-aliased edges),
// composited on a textured table, remapped through the lens distortion, blurred and noised.
// Flat coded targets printed on the faces are drawn with their face, so that what hides the face
// hides them. Deterministic given the seed.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include <vigor/geometry/camera_model.hpp>
#include <vigor/scene/bsp.hpp>
#include <vigor/scene/model.hpp>

namespace vigor::scene {

struct BackgroundOptions {
  bool textured = true;        // procedural clutter on a table plane; false: uniform grey
  double grey = 60;            // uniform grey, and mean level of the texture
  double table_z = -0.01;      // the table plane z = table_z in the object frame (under the part)
  double table_half_size = 0.6;  // table extent, metres either way from the object origin
  std::uint64_t texture_seed = 1;
};

struct OcclusionOptions {
  double fraction = 0;         // fraction of the part's image bounding box covered (0: none)
  bool ellipse = false;        // blob instead of rectangle
  double grey = 30;
};

// A bright disk facing the camera (the end effector's control patches, paper §3).
struct BrightDisk {
  Eigen::Vector3d center_in_camera = Eigen::Vector3d::Zero();
  double radius = 0.005;       // metres
  double grey = 250;
};

// A ring-coded target printed flat on the part (the photogrammetric targets of
// vigor/stereo/coded_target.hpp; the proportions default to theirs): a dark backing disk, a
// bright centre disk of `radius`, and a ring of `sectors` equal sectors between ring_inner and
// ring_outer radii, sector k bright iff bit k of `code` is 1, sectors running counter-clockwise
// about the normal from sector_origin(). Drawn as planar polygons (the disks as 48-gons) in true
// perspective. A target whose centre lies on a face of the model
// (within 1 mm plus the manufacturing error, normal within 2 deg) is drawn right after each
// fragment of that face, clipped to it: exactly what hides the face hides it. Any other target
// is drawn over the whole model. A target facing away from the camera is not drawn. Shaded like
// a face: grey = albedo (ambient + diffuse max(0, n.l)).
struct PlanarTarget {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();      // object frame, m
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();     // object frame, the printed side
  double radius = 0.008;                                 // the centre disk's, m
  std::uint32_t code = 0;                                // bit k: sector k
  int sectors = 8;                                       // 1..32
  double ring_inner = 2, ring_outer = 3, backing = 3.5;  // radii, in units of `radius`
  double white_albedo = 0.7;  // printed white: 0.7 x the brightest face shade stays below the
                              // 170 of the control patches' detector (blob_detector.hpp)
  double black_albedo = 0.08;
};
// The unit direction in the target's plane where sector 0 starts (object frame): a fixed choice
// of the renderer's, which no image shows (the detector reads the code cyclically).
Eigen::Vector3d sector_origin(const PlanarTarget& target);

struct RenderOptions {
  int supersampling = 3;                 // canvas pixels per image pixel, each way
  Eigen::Vector3d light_in_object = Eigen::Vector3d(0.3, -0.4, 1.0);  // towards the light
  double ambient = 50, diffuse = 170;    // shade = albedo (ambient + diffuse max(0, n.l))
  double albedo_variation = 0.08;        // per-face albedo in 1 +- this (seeded): parallel faces differ
  double noise_sigma = 2.0;              // Gaussian sensor noise, grey levels
  double blur_sigma = 0;                 // Gaussian blur, pixels (0: none)
  BackgroundOptions background;
  OcclusionOptions occlusion;
  double manufacturing_error = 0;        // each plane shifted by up to this (metres), e.g. 5e-4
  std::uint64_t seed = 1;
};

struct RenderedFrame {
  cv::Mat image;                             // CV_8UC1, the camera's size
  Eigen::Isometry3d camera_from_object;      // ground truth
};

class SceneRenderer {
 public:
  SceneRenderer(const Model& model, const geometry::CameraModel& camera, RenderOptions options = {});
  ~SceneRenderer();
  SceneRenderer(SceneRenderer&&) noexcept;
  SceneRenderer& operator=(SceneRenderer&&) noexcept;

  // The model with the targets printed on it, then the disks over everything (nearest the
  // camera, in the order given).
  RenderedFrame render(const Eigen::Isometry3d& camera_from_object,
                       const std::vector<BrightDisk>& disks = {},
                       const std::vector<PlanarTarget>& targets = {});
  // The rendered model (differs from the input when manufacturing_error > 0).
  const Model& rendered_model() const;
  const geometry::CameraModel& camera() const;
  // Restarts the noise sequence.
  void reset_noise(std::uint64_t seed);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// A planar chessboard of cols x rows squares with a white margin. Board frame: origin at the outer
// corner of the first (black) square, x along the cols, y along the rows, z = 0 on the board, the
// camera looking at it from z < 0 (z axis into the board, as OpenCV's calibration pattern).
struct ChessboardSpec {
  int cols = 9, rows = 6;          // squares
  double square = 0.025;           // metres
  double margin = 0.02;            // white border around the squares, metres
  double black = 20, white = 230;  // grey levels
};
// The (cols-1) x (rows-1) inner corners in the board frame, x fastest: ((i+1) s, (j+1) s, 0).
std::vector<Eigen::Vector3d> chessboard_inner_corners(const ChessboardSpec& spec);
// Renders the board at camera_from_board with the camera's distortion, noise, blur and background
// grey of `options` (no table texture; supersampling at least 8x8 for accurate corners).
cv::Mat render_chessboard(const ChessboardSpec& spec, const Eigen::Isometry3d& camera_from_board,
                          const geometry::CameraModel& camera, const RenderOptions& options = {});

}  // namespace vigor::scene
