#pragma once
// The two ends of a case, each run by this program on its own host: the sender on the vision
// host, the receiver on the control host. Both talk to the orchestrator by JSON lines on stdout
// ({"event": "matched"}, {"event": "sent", ...}, {"event": "result", ...}); their logs go to
// stderr.
#include <string>

#include "cases.hpp"

namespace vigor::bench::two_host {

struct EndpointOptions {
  int domain_id = -1;
  std::string profiles_file;
  double seconds = 10;        // measured part (sender)
  double warmup_seconds = 1;  // sent before it, ignored by the receiver
};

// Publishes once matched, waits for SIGUSR1 (the orchestrator's go: it may first turn the loss
// on), sends warm-up and measured samples at the case's rate, reports, and waits for SIGTERM.
// SIGUSR1 must already be blocked in every thread (main does it first).
int run_sender(const CaseSpec& spec, const EndpointOptions& options);
// Subscribes, reports the match, times every sample until SIGTERM, then reports.
int run_receiver(const CaseSpec& spec, const EndpointOptions& options);

}  // namespace vigor::bench::two_host
