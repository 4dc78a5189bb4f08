#include "vigor/runtime/input_log.hpp"

namespace vigor::runtime {

InputLog::Input& InputLog::input(const std::string& name) {
  std::lock_guard lock(mutex_);
  auto& slot = inputs_[name];
  if (!slot) slot = std::make_unique<Input>();
  return *slot;
}

std::vector<InputLog::Entry> InputLog::entries() const {
  std::lock_guard lock(mutex_);
  std::vector<Entry> out;
  out.reserve(inputs_.size());
  for (const auto& [name, input] : inputs_)
    out.push_back({name, input->count(), input->first_ns()});
  return out;
}

}  // namespace vigor::runtime
