#pragma once
// The mean of several stereo observations (a reference or a goal is taken from N paired frames,
// not one: the detector's noise falls by sqrt(N)), refused while anything in view moves.
#include <optional>
#include <string>
#include <vector>

#include "vigor/goal_transfer/goal_computation.hpp"

namespace vigor::goal_transfer {

class ObservationWindow {
 public:
  ObservationWindow(std::size_t frames, double max_spread_px)
      : frames_(frames), max_spread_px_(max_spread_px) {}
  void clear() { samples_.clear(); }
  void push(const StereoObservation& o);
  bool full() const { return samples_.size() >= frames_; }
  std::size_t size() const { return samples_.size(); }
  // The per-id mean over the window of every point seen in all its frames; nullopt and `why`
  // when a point moved more than max_spread_px from its mean (the robot or the workpiece moves).
  std::optional<StereoObservation> mean(std::string* why) const;

 private:
  std::size_t frames_;
  double max_spread_px_;
  std::vector<StereoObservation> samples_;
};

}  // namespace vigor::goal_transfer
