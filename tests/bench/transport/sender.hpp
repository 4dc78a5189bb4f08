#pragma once
// The measuring side of one case: starts the echo peer, sends at the nominal rate, times every
// frame from its write call to the arrival of its ack on the monotonic clock.
#include <cstdint>
#include <string>

#include "cases.hpp"
#include "stats.hpp"

namespace vigor::bench {

struct SenderOptions {
  double seconds = 15;        // measured part of the case (after warm-up)
  int domain_id = -1;
  std::string profiles_file;  // empty: the runtime's default (deploy/dds/one-host.xml)
  std::string self_exe;       // this program, re-executed as the peer
};

struct CaseResult {
  size_t bytes = 0;         // payload: pixels, or the serialized screw
  size_t sample_bytes = 0;  // what one sample occupies in DDS (serialized size / plain type size)
  LatencyStats round_trip;  // write call to ack arrival
  LatencyStats delivery;    // write call to the peer's handler (one way, one host's clock)
  LatencyStats write_call;  // duration of the write call alone (loan excluded)
  LatencyStats loan_call;   // ImageFrame only
  double rate_hz = 0;       // acked frames per second of the measured window
  uint64_t sent = 0;        // write attempts in the measured window
  uint64_t acked = 0;
  uint64_t lost = 0;        // sent without an ack by the end of the drain
  uint64_t bad_pixels = 0;  // acked, but the peer saw the wrong pixels
  uint64_t send_failed = 0; // no loan or write returned false (included in lost)
};

CaseResult run_case(const CaseSpec& spec, const SenderOptions& options);

}  // namespace vigor::bench
