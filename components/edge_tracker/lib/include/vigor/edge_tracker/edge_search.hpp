#pragma once
// The 1-D search along the edge normal (paper §2.2.1, Fig. 3c): the intensity profile is sampled
// along the normal within +-range, differentiated with a derivative-of-Gaussian, and every local
// maximum of |gradient| above a threshold is an edge hypothesis, located to sub-pixel precision.

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <vector>

namespace vigor::edge_tracker {

struct EdgeSearchConfig {
  int range_px = 12;                 // search +-range along the normal (whole pixels), <= 100
  double gradient_threshold = 8.0;   // grey levels per pixel, after smoothing
  int max_hypotheses = 3;            // the strongest maxima kept per node
  double smoothing_sigma_px = 1.0;   // of the derivative-of-Gaussian along the normal, <= 5
  int tangent_half_width = 1;        // profile averaged over +-this many pixels along the edge
};

struct EdgeHypothesis {
  double offset = 0;    // signed distance along the node normal to the edge (pixels)
  double gradient = 0;  // intensity derivative along the normal there (grey levels / pixel)
  int polarity() const { return gradient >= 0 ? +1 : -1; }  // +1: brighter along +normal
};

class EdgeSearch {
 public:
  explicit EdgeSearch(EdgeSearchConfig config = {});

  // Hypotheses, strongest first. `gray` must be CV_8UC1. expected_polarity +1/-1 drops maxima of
  // the other sign (0: keep both).
  std::vector<EdgeHypothesis> search(const cv::Mat& gray, const Eigen::Vector2d& pixel,
                                     const Eigen::Vector2d& normal,
                                     int expected_polarity = 0) const;
  // The same into `out` (cleared first): no allocation once `out` has grown to max_hypotheses.
  void search_into(const cv::Mat& gray, const Eigen::Vector2d& pixel,
                   const Eigen::Vector2d& normal, int expected_polarity,
                   std::vector<EdgeHypothesis>& out) const;

  const EdgeSearchConfig& config() const { return config_; }

 private:
  EdgeSearchConfig config_;
  // The intensity profile along the normal, averaged over the tangent, at offsets -reach..reach.
  void sample_profile(const cv::Mat& gray, const Eigen::Vector2d& pixel,
                      const Eigen::Vector2d& normal, double* profile) const;

  int kernel_half_ = 0;
  int reach_ = 0;               // range + kernel_half + 1
  std::vector<double> kernel_;  // derivative weights for offsets -kernel_half_..kernel_half_
};

}  // namespace vigor::edge_tracker
