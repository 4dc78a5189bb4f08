#pragma once
// The two cameras' samples of one exposure, paired by their stamps: a left and a right within
// `tolerance_ns` make a pair. A sample with no partner after `wait_ns` goes out alone (one camera
// only, counted as unpaired), so that a dead camera degrades the servo to one camera instead of
// stopping it; an older sample is given up when a newer one of the same camera arrives.
#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace vigor::stereo {

template <class T>
class StampPairer {
 public:
  struct Ready {
    std::vector<std::optional<T>> samples;  // one slot per camera; empty: not in this set
    std::int64_t stamp_ns = 0;              // the earliest stamp of the set
    bool paired = false;                    // every camera's sample is in it
  };

  StampPairer(std::size_t cameras, std::int64_t tolerance_ns, std::int64_t wait_ns)
      : slots_(cameras), tolerance_(tolerance_ns), wait_(wait_ns) {}

  // A sample of camera `c`, stamped `stamp_ns`, received at `now_ns` (a monotonic clock).
  // Returns what is ready: a complete pair, or samples that waited too long.
  std::vector<Ready> push(std::size_t c, std::int64_t stamp_ns, T value, std::int64_t now_ns) {
    std::vector<Ready> out = expire(now_ns);
    if (slots_[c]) ++superseded_;
    slots_[c] = Slot{stamp_ns, now_ns, std::move(value)};
    // Every other camera's slot must hold a sample within the tolerance.
    bool complete = true;
    for (std::size_t k = 0; k < slots_.size(); ++k) {
      if (!slots_[k]) {
        complete = false;
        continue;
      }
      const std::int64_t d = slots_[k]->stamp_ns - stamp_ns;
      if (d > tolerance_ || d < -tolerance_) {
        // An older sample of another camera will never get its partner: it goes out alone.
        if (slots_[k]->stamp_ns < stamp_ns) out.push_back(take_alone(k));
        complete = false;
      }
    }
    if (complete) {
      Ready r;
      r.paired = true;
      r.stamp_ns = stamp_ns;
      for (auto& s : slots_) {
        r.stamp_ns = std::min(r.stamp_ns, s->stamp_ns);
        r.samples.push_back(std::move(s->value));
        s.reset();
      }
      ++paired_;
      out.push_back(std::move(r));
    }
    return out;
  }

  // Samples that have waited longer than wait_ns for their partners.
  std::vector<Ready> expire(std::int64_t now_ns) {
    std::vector<Ready> out;
    for (std::size_t k = 0; k < slots_.size(); ++k) {
      if (slots_[k] && now_ns - slots_[k]->received_ns > wait_) out.push_back(take_alone(k));
    }
    return out;
  }

  std::uint64_t paired() const { return paired_; }
  std::uint64_t unpaired() const { return unpaired_; }
  std::uint64_t superseded() const { return superseded_; }

 private:
  struct Slot {
    std::int64_t stamp_ns = 0, received_ns = 0;
    T value;
  };

  Ready take_alone(std::size_t k) {
    Ready r;
    r.samples.resize(slots_.size());
    r.stamp_ns = slots_[k]->stamp_ns;
    r.samples[k] = std::move(slots_[k]->value);
    slots_[k].reset();
    ++unpaired_;
    return r;
  }

  std::vector<std::optional<Slot>> slots_;
  std::int64_t tolerance_, wait_;
  std::uint64_t paired_ = 0, unpaired_ = 0, superseded_ = 0;
};

}  // namespace vigor::stereo
