#pragma once
// Which discovered topics `vigor record` subscribes to. Patterns are shell globs (fnmatch, `*`
// also matches `/`): "camera/*/image", "robot/*".
#include <string>
#include <vector>

namespace vigor::recorder {

// The plain camera frames (ImageFrame, 10 MB per sample on one host) that --all leaves out:
// a raw reader cannot use data sharing, so each frame would be copied through the transport and
// load the camera. Their compact twins `camera/*/image` carry the same pixels and are recorded.
inline constexpr const char* kPlainFramePattern = "camera/*/frame";

struct TopicFilter {
  std::vector<std::string> topics;   // empty: every topic (--all)
  std::vector<std::string> exclude;  // applied after `topics`
  // --all leaves out kPlainFramePattern unless the frames are asked for by name or pattern in
  // `topics`, or this is set (--include-frames).
  bool include_plain_frames = false;

  bool wanted(const std::string& topic_name) const;
};

bool glob_match(const std::string& pattern, const std::string& text);

}  // namespace vigor::recorder
