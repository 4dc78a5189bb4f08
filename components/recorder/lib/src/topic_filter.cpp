#include "vigor/recorder/topic_filter.hpp"

#include <fnmatch.h>

#include <algorithm>

namespace vigor::recorder {

bool glob_match(const std::string& pattern, const std::string& text) {
  return fnmatch(pattern.c_str(), text.c_str(), 0) == 0;
}

bool TopicFilter::wanted(const std::string& topic_name) const {
  const auto matches = [&](const std::vector<std::string>& patterns) {
    return std::any_of(patterns.begin(), patterns.end(),
                       [&](const std::string& p) { return glob_match(p, topic_name); });
  };
  if (matches(exclude)) return false;
  if (!topics.empty()) return matches(topics);
  return include_plain_frames || !glob_match(kPlainFramePattern, topic_name);
}

}  // namespace vigor::recorder
