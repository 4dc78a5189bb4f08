#include "vigor/robot_gateway/arm_interlocks.hpp"

#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace vigor::robot_gateway {

std::vector<Interlock> parse_interlocks(const std::string& text) {
  std::vector<Interlock> out;
  if (text == "none") return out;  // spelt out where an empty value would fall back to a default
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto first = item.find_first_not_of(' '), last = item.find_last_not_of(' ');
    if (first == std::string::npos) continue;
    item = item.substr(first, last - first + 1);
    const auto dot = item.find('.');
    if (dot == std::string::npos || dot == 0 || dot + 1 == item.size()) {
      throw std::invalid_argument("arm.interlocks: '" + item + "' is not component.stat");
    }
    out.push_back({item.substr(0, dot), item.substr(dot + 1)});
  }
  return out;
}

void ArmInterlocks::heard(const std::string& component, const std::map<std::string, double>& stats,
                          const std::string& message, std::int64_t now_ns) {
  bool relevant = false;
  for (const auto& i : interlocks_) relevant |= i.component == component;
  if (!relevant) return;
  std::lock_guard lock(mutex_);
  heard_[component] = Heard{stats, message, now_ns};
}

std::string ArmInterlocks::why_not(std::int64_t now_ns) const {
  std::lock_guard lock(mutex_);
  for (const auto& i : interlocks_) {
    const auto it = heard_.find(i.component);
    if (it == heard_.end()) return "interlock " + i.component + "." + i.stat + ": no heartbeat yet";
    const double age_s = static_cast<double>(now_ns - it->second.at_ns) * 1e-9;
    if (now_ns - it->second.at_ns > max_age_ns_) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "interlock %s.%s: no heartbeat for %.1f s",
                    i.component.c_str(), i.stat.c_str(), age_s);
      return buf;
    }
    const auto stat = it->second.stats.find(i.stat);
    if (stat == it->second.stats.end() || stat->second != 1.0) {
      return "interlock " + i.component + "." + i.stat + " does not hold (" +
             (it->second.message.empty() ? std::string("no reason given") : it->second.message) +
             ")";
    }
  }
  return "";
}

}  // namespace vigor::robot_gateway
