#pragma once
// ViSP's reference data (Debian's visp-images-data: real video and synthetic sequences with
// their models) as the tracker experiments read it: where it is, the sequences that have a
// model, their cameras, start poses, settings and ground truth. An opt-in for experiments and
// benchmarks (about 225 MB installed), never a CI dependency.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>
#include <vigor/geometry/camera_model.hpp>

#include "visp_edge_tracker.hpp"

namespace vigor::experiments {

// $VIGOR_VISP_DATA, else /usr/share/visp-images-data/ViSP-images; nullopt when absent.
std::optional<std::string> visp_data_root();
// The error to give when it is absent: how to install it.
std::string visp_data_missing();

struct VispSequence {
  std::string name;
  bool real = false;                     // camera video (no ground truth) or rendered
  std::vector<std::string> frames;       // image files in order
  std::string model;                     // .cao (what both trackers load)
  geometry::CameraIntrinsics camera;     // from the example's XML configuration
  VispEdgeSettings visp_settings;        // the example's moving-edge and face settings
  Eigen::Isometry3d start;               // the example's initial pose (camera_from_object)
  std::vector<Eigen::Isometry3d> truth;  // per frame when rendered; empty for real video
};

// Every sequence with a model under `root`: the real cube video (with cube.cao and with
// cube_and_cylinder.cao) and the rendered castle (with per-frame ground truth). Throws
// std::runtime_error naming the file when a file of a listed sequence cannot be read.
std::vector<VispSequence> visp_sequences(const std::string& root, bool real);

// ViSP's pose files: a vector "tx ty tz tux tuy tuz" (.pos; theta-u rotation) or a 4x4 matrix.
Eigen::Isometry3d read_visp_pose(const std::string& path);
// The <camera> and <ecm>/<face> values of a ViSP tracker XML configuration (cube.xml, ...).
void read_visp_xml(const std::string& path, geometry::CameraIntrinsics& camera,
                   VispEdgeSettings& settings);

}  // namespace vigor::experiments
