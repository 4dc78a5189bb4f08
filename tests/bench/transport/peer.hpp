#pragma once
#include "cases.hpp"

namespace vigor::bench {

// The echo side of one case, in its own process: for every sample on the case's data topic it
// checks the pixels and publishes a VelocityScrew ack carrying the sample's seq (header.seq),
// linear[0] = 1 if the pixels were right, and source_image_stamp_ns = its monotonic time of
// reception. Runs until SIGTERM; returns 0.
int run_peer(const CaseSpec& spec, int domain_id, const std::string& profiles_file);

}  // namespace vigor::bench
