#pragma once
// The pieces of `vigor play --lockstep` that need no DDS. Lockstep replays images into a tracker
// one at a time: image k+1 is published only once the tracker answered image k, i.e. published a
// TrackedPose whose image_seq equals image k's header.seq (or a timeout passed: a miss). The
// tracker then sees exactly the recorded images, in order, none dropped, whatever its speed.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>

namespace vigor::recorder {

inline constexpr const char* kDefaultLockstepAnswerTopic = "tracker/pose";
inline constexpr const char* kTrackedPoseType = "vigor::msg::TrackedPose";

// One unsigned integer field of a message, read from raw CDR payloads by its path. The player
// reads the recorded images' sequence numbers this way, with the schema the recording stores:
// it walks to the one field, where the generated type would copy the whole (up to 10 MB) image.
class SequenceField {
 public:
  // The type `type_name` parsed from `idl_text`; throws idl_reflect::IdlError / PathError.
  SequenceField(const std::string& type_name, std::string_view idl_text, const std::string& path);
  ~SequenceField();
  SequenceField(SequenceField&&) noexcept;
  SequenceField& operator=(SequenceField&&) noexcept;

  // nullopt if the payload does not decode or the field is not a number.
  std::optional<std::uint64_t> read(std::span<const std::uint8_t> payload) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The field that numbers an image of type `type_name` ("header.seq" of vigor::msg::Image, "seq"
// of vigor::msg::ImageFrame); nullopt for any other type.
std::optional<std::string> image_sequence_path(const std::string& type_name);

// Which image sequence numbers the tracker has answered. Fed by the answer topic's listener,
// waited on by the player.
class AnswerBoard {
 public:
  void answered(std::uint64_t image_seq);
  // Before image `image_seq` is (re)published: an answer from an earlier pass must not count.
  void forget(std::uint64_t image_seq);
  void clear();
  // True once answered(image_seq) happened (since its last forget); false after `timeout` or
  // when `stop()` returns true (checked every 100 ms).
  bool wait_for(std::uint64_t image_seq, std::chrono::nanoseconds timeout,
                const std::function<bool()>& stop);

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::set<std::uint64_t> answered_;
};

}  // namespace vigor::recorder
