#pragma once
// Which way the intensity changes across each model edge. It depends on the lighting and on what
// lies behind a silhouette, not on the model, so it is learned from the image: after each frame
// the polarities of the inlier matches vote per edge; once an edge's vote is clear, the 1-D search
// keeps only maxima of that sign. A vote that drifts back towards zero makes the edge unknown
// again (both signs accepted).

#include <unordered_map>

namespace vigor::edge_tracker {

struct PolarityConfig {
  double learning_rate = 0.3;     // weight of a frame's vote in the running average
  double decision_level = 0.6;    // |average| above which the polarity is known
};

class PolarityMemory {
 public:
  explicit PolarityMemory(PolarityConfig config = {});

  // +1 or -1 once known, 0 while unknown.
  int expected(int edge) const;
  // One frame's matches on `edge`: `positive` of them +1, `negative` -1.
  void observe(int edge, int positive, int negative);
  void clear() { votes_.clear(); }
  int known_edges() const;

 private:
  PolarityConfig config_;
  std::unordered_map<int, double> votes_;
};

}  // namespace vigor::edge_tracker
