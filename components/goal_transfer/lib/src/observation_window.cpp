#include "vigor/goal_transfer/observation_window.hpp"

#include <cstdio>

namespace vigor::goal_transfer {
namespace {

// The mean of one kind of point in one camera, or a reason.
bool mean_of(const std::vector<const PixelsById*>& sets, double max_spread_px, const char* what,
             PixelsById& out, std::string* why) {
  out.clear();
  for (const auto& [id, first] : *sets.front()) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    bool everywhere = true;
    for (const PixelsById* s : sets) {
      const auto it = s->find(id);
      if (it == s->end()) {
        everywhere = false;
        break;
      }
      sum += it->second;
    }
    if (!everywhere) continue;
    const Eigen::Vector2d mean = sum / static_cast<double>(sets.size());
    for (const PixelsById* s : sets) {
      const double spread = (s->at(id) - mean).norm();
      if (spread > max_spread_px) {
        char buf[160];
        std::snprintf(buf, sizeof buf,
                      "%s %u moved %.2f px over the window (limit %.2f): something moves", what, id,
                      spread, max_spread_px);
        *why = buf;
        return false;
      }
    }
    out[id] = mean;
  }
  return true;
}

}  // namespace

void ObservationWindow::push(const StereoObservation& o) {
  samples_.push_back(o);
  if (samples_.size() > frames_) samples_.erase(samples_.begin());
}

std::optional<StereoObservation> ObservationWindow::mean(std::string* why) const {
  if (samples_.empty()) {
    *why = "no observation yet";
    return std::nullopt;
  }
  StereoObservation out;
  for (std::size_t c = 0; c < 2; ++c) {
    std::vector<const PixelsById*> targets, effector;
    for (const auto& s : samples_) {
      targets.push_back(&s.targets[c]);
      effector.push_back(&s.effector[c]);
    }
    if (!mean_of(targets, max_spread_px_, "target", out.targets[c], why) ||
        !mean_of(effector, max_spread_px_, "patch", out.effector[c], why)) {
      return std::nullopt;
    }
  }
  return out;
}

}  // namespace vigor::goal_transfer
