#pragma once
// Image points by id as the cell's files keep them: `{ids: [1, 2, ...], pixels: [u1, v1, u2,
// v2, ...]}` (the servo's taught goal, the goal transfer's reference). One reader and one writer
// so that every such file says the same things about the same mistakes.
#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace YAML {
class Emitter;
}

namespace vigor::stereo {

using PixelSet = std::map<std::uint32_t, Eigen::Vector2d>;

// The set from the numbers read at `key` of `path`. Throws std::runtime_error naming the file,
// the key and the problem: not two coordinates per id, an id outside [min_id, max_id] or not an
// integer, an id twice, a coordinate not finite.
PixelSet pixel_set_from(const std::string& path, const std::string& key,
                        const std::vector<double>& ids, const std::vector<double>& pixels,
                        std::uint32_t min_id, std::uint32_t max_id);

// Writes the set as a map {ids, pixels} at the emitter's position.
void emit_pixel_set(YAML::Emitter& out, const PixelSet& set);

}  // namespace vigor::stereo
