#pragma once
#include <cstdint>

#include <vigor/scene/model.hpp>

namespace vigor::scene::detail {

// The part as built: each distinct plane moved along its normal by a uniform random amount in
// [-max_shift, max_shift]; every vertex moved the least that puts it on its shifted planes.
Model with_shifted_planes(const Model& model, double max_shift, std::uint64_t seed);

}  // namespace vigor::scene::detail
