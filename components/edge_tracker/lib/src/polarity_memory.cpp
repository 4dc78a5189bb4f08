#include "vigor/edge_tracker/polarity_memory.hpp"

#include <cmath>
#include <stdexcept>

namespace vigor::edge_tracker {

PolarityMemory::PolarityMemory(PolarityConfig config) : config_(config) {
  if (!(config_.learning_rate > 0 && config_.learning_rate <= 1) ||
      !(config_.decision_level > 0 && config_.decision_level < 1)) {
    throw std::invalid_argument("PolarityMemory: learning_rate in (0, 1], decision_level in (0, 1)");
  }
}

int PolarityMemory::expected(int edge) const {
  const auto it = votes_.find(edge);
  if (it == votes_.end() || std::abs(it->second) < config_.decision_level) return 0;
  return it->second > 0 ? +1 : -1;
}

void PolarityMemory::observe(int edge, int positive, int negative) {
  const int total = positive + negative;
  if (total <= 0) return;
  const double frame_vote = static_cast<double>(positive - negative) / total;
  double& vote = votes_[edge];
  vote += config_.learning_rate * (frame_vote - vote);
}

int PolarityMemory::known_edges() const {
  int count = 0;
  for (const auto& [edge, vote] : votes_) {
    if (std::abs(vote) >= config_.decision_level) ++count;
  }
  return count;
}

}  // namespace vigor::edge_tracker
