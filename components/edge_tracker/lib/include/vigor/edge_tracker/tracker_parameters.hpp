#pragma once
// Every tuning value of the tracker declared in one place (default, description, allowed range)
// for the component's runtime::Parameters: keys "<prefix>sampling.spacing_px" etc.

#include <string>

#include <vigor/runtime/parameters.hpp>
#include <vigor/edge_tracker/edge_tracker.hpp>

namespace vigor::edge_tracker {

void declare_tracker_parameters(runtime::Parameters& parameters, EdgeTrackerConfig& config,
                                const std::string& prefix = "tracker.");

}  // namespace vigor::edge_tracker
