#pragma once
// The producer side of each payload: fills one sample for a sequence number and writes it,
// timing the loan and the write call.
#include <cstdint>
#include <memory>

#include "cases.hpp"
#include "vigor/runtime/participant.hpp"

namespace vigor::bench {

struct SendTiming {
  bool ok = false;
  // Monotonic, just before the write call: the round trip's start (a failed loan: its end).
  int64_t write_start_ns = 0;
  int64_t write_end_ns = 0;
  int64_t loan_ns = 0;         // duration of the loan, ImageFrame only
};

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  virtual SendTiming send(uint64_t seq) = 0;
  virtual int matched() const = 0;
  virtual size_t payload_bytes() const = 0;
  virtual size_t sample_bytes() const = 0;
};

std::unique_ptr<FrameSource> make_frame_source(const CaseSpec& spec,
                                               runtime::Participant& participant);

}  // namespace vigor::bench
