#pragma once
// Conditions another component states in its heartbeat that the gateway requires before it
// arms, and while it stays armed: e.g. `goal_transfer.goal_ready` (a goal computed, reachable,
// and the workpiece still where it was). Each interlock is "component.stat"; it holds when that
// component's latest heartbeat is younger than max_age and the stat is 1. A heartbeat missing or
// too old fails it: silence is not consent.
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace vigor::robot_gateway {

struct Interlock {
  std::string component, stat;
};

// "goal_transfer.goal_ready,other.ok" -> interlocks; throws std::invalid_argument naming the
// entry that is not component.stat.
std::vector<Interlock> parse_interlocks(const std::string& text);

class ArmInterlocks {
 public:
  ArmInterlocks(std::vector<Interlock> interlocks, std::int64_t max_age_ns)
      : interlocks_(std::move(interlocks)), max_age_ns_(max_age_ns) {}
  bool empty() const { return interlocks_.empty(); }

  // One heartbeat (thread-safe): its component, stats and message, received at now_ns.
  void heard(const std::string& component, const std::map<std::string, double>& stats,
             const std::string& message, std::int64_t now_ns);
  // "" when every interlock holds at now_ns, else the first that does not and why.
  std::string why_not(std::int64_t now_ns) const;

 private:
  struct Heard {
    std::map<std::string, double> stats;
    std::string message;
    std::int64_t at_ns = 0;
  };
  std::vector<Interlock> interlocks_;
  std::int64_t max_age_ns_;
  mutable std::mutex mutex_;
  std::map<std::string, Heard> heard_;
};

}  // namespace vigor::robot_gateway
