#pragma once
// One tracker over one recorded sequence (ViSP's data), frame by frame, and the figures the
// tracker experiments print: lost frames, re-initialisations, time, errors against ground truth
// where it exists, and without it a consistency figure: how far each reported pose lies from
// where the two before it, at constant velocity, put the model (px of its vertices' images).
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <string>
#include <vector>
#include <vigor/geometry/camera_model.hpp>
#include <vigor/scene/model.hpp>

#include "visp_data.hpp"

namespace vigor::experiments {

struct FrameEstimate {
  bool usable = false;  // a pose the tracker vouches for (ours: TRACKING; ViSP: not lost)
  bool lost = false;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  double ms = 0;
};

struct SequenceRun {
  std::string tracker;  // "ours" | "visp"
  std::vector<FrameEstimate> frames;
  int reinitialised = 0;  // restarts after a lost frame
};

// The sequence's images, 8-bit grey, read once.
std::vector<cv::Mat> read_frames(const VispSequence& sequence);

// Ours, started at `start`, images stamped at 25 Hz (the constant-velocity prediction).
SequenceRun run_ours(const VispSequence& sequence, const std::vector<cv::Mat>& images,
                     const scene::Model& model, const Eigen::Isometry3d& start);
// ViSP's vpMbGenericTracker with the sequence's own settings, restarted from its last usable
// pose after a lost frame; throws std::runtime_error when built without ViSP.
SequenceRun run_visp(const VispSequence& sequence, const std::vector<cv::Mat>& images,
                     const Eigen::Isometry3d& start);
bool have_visp();

// How far the model's image moved between two poses: the RMS image distance of its edges' ends
// (px). A file's points that no face uses (a ViSP cylinder's axis) are not the object.
double image_distance(const scene::Model& model, const geometry::CameraModel& camera,
                      const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

// One result object (the experiments' output format) over one or more runs from the same kind
// of start; `reference`, when given, is another tracker's run on the same frames (agreement).
nlohmann::json summarise(const VispSequence& sequence, const std::string& start,
                         const std::vector<SequenceRun>& runs, const scene::Model& model,
                         const SequenceRun* reference = nullptr);

}  // namespace vigor::experiments
