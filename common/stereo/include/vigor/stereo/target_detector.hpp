#pragma once
// The workpiece's coded targets (coded_target.hpp) found in a Mono8 image, each with its id read
// from the image alone, and a sub-pixel centre.
//
//  1. Candidates: the pixels brighter than the darkest pixel of a 3x3-smoothed copy within
//     max_radius_px + 2 by more than min_contrast / 2 and a fifth of that window's range: a
//     centre disk is, its dark gap is not, so each disk is an island; islands whose moments
//     (weighted by that height) make an ellipse of the allowed size and elongation and that it
//     fills.
//  2. The disk, on the raw image: dark = median of the gap at 1.5 r, white = median within 0.5 r
//     (r along the moment ellipse); the centre is the centroid of I - dark over the ellipse
//     scaled by 1.5 (the anti-aliased rim counts, the code ring at 2 r does not), its ellipse
//     from the same weighted second moments (a uniform ellipse of semi-axes a, b has variances
//     a^2/4, b^2/4, plus 1/12 px^2 for the pixel), twice. Or (TargetCentre::kEllipseFit) the
//     centre of an ellipse fitted to the disk's edge at the midway level along 64 rays.
//  3. The code: the disk's ellipse gives the affine map from the target's plane to the image up
//     to a rotation, so the ring is that ellipse scaled to 2.25, 2.5 and 2.75 r; 128 samples
//     round it, read counter-clockwise as the target's normal sees it; the phase that makes the 8
//     sectors most clearly bright or dark; each sector's mean over its middle half against the
//     midway level. Refused unless every sector is at least min_bit_margin of the contrast from
//     the midway level and no further than that beyond the white or the black (a glint on the
//     code is not print), the disk is uniform, the gap and the backing (3.25 r) are dark and the
//     code is valid.
//  4. A code seen twice in one image: both dropped (which one is the target is unknown).
//
// The centre is the centre of the disk's image, an ellipse: the image of the target's centre
// differs from it by the perspective of the disk, f (r / Z)^2 sin(t) cos(t) for a target turned
// t from the view at depth Z (0.012 px for 8 mm at 2 m, f = 1800 px, t = 60 deg): left as it is.
//
// Measured on the simulated rig's views (vigor_test_stereo, CodedTargets.*): centre error
// against the true projection of the centre median 0.03 px, max under 0.1 px, with noise 2.
// The centroid and the ellipse fit have the same median (within 0.002 px, with or without
// noise); the fit's worst is a third larger (0.10-0.11 against 0.07-0.08 px), hence the default.
// Rendered at supersampling 6 instead of 3 the centroid's median halves (0.013 px): at 3, most
// of the error is the renderer's sampling, not the detector.
//
// Plain bright disks (the effector's control patches, glints) read as no code: not reported.
#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

#include "vigor/stereo/coded_target.hpp"

namespace vigor::stereo {

enum class TargetCentre {
  kCentroid,    // intensity-weighted centroid of the disk above the gap level (the default)
  kEllipseFit,  // ellipse fitted to sub-pixel edge points
};

struct TargetDetectorOptions {
  double min_radius_px = 1.5;    // the centre disk's semi-minor axis at least ...
  double max_radius_px = 16;     // ... and its semi-major axis at most (8 mm at 0.9 m, f 1800)
  double max_elongation = 4;     // semi-major / semi-minor at most: seen up to 75 deg off normal
  double min_contrast = 20;      // white - dark of the target, grey levels
  double min_bit_margin = 0.25;  // each sector's mean this fraction of the contrast from midway
  TargetCentre centre = TargetCentre::kCentroid;
};

struct DetectedTarget {
  int id = -1;                                       // index into valid_codes()
  TargetCode code = 0;                               // canonical, as read
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();  // px, pixel centres at integers
  double semi_major = 0, semi_minor = 0;             // the centre disk's ellipse, px
  double angle = 0;                                  // its major axis from the image x axis, rad
  double contrast = 0;                               // white - dark, grey levels
  double bit_margin = 0;  // the least clear sector, |mean - midway| / contrast (0.5: perfect)
};

// CV_8UC1 only (std::invalid_argument otherwise). In no particular order.
std::vector<DetectedTarget> detect_coded_targets(const cv::Mat& mono8,
                                                 const TargetDetectorOptions& options = {});

}  // namespace vigor::stereo
