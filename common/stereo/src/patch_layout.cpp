#include "vigor/stereo/patch_layout.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "vigor/runtime/parameters.hpp"

namespace vigor::stereo {

namespace {
constexpr double kMinDistanceGap = 0.005;  // m: pairwise distances must differ by this
}

std::string layout_problem(const PatchLayout& layout) {
  if (layout.size() < 4) {
    return "patches.positions: " + std::to_string(layout.size()) +
           " patches, the servo needs at least 4";
  }
  if (!(layout.radius > 0) || !std::isfinite(layout.radius)) return "patches.radius: not positive";
  if (!layout.normal.allFinite() || layout.normal.norm() < 1e-9) {
    return "patches.normal: not a direction";
  }
  std::vector<double> distances;
  for (std::size_t i = 0; i < layout.size(); ++i) {
    if (!layout.positions[i].allFinite()) {
      return "patches.positions: patch " + std::to_string(i + 1) + " is not finite";
    }
    for (std::size_t j = i + 1; j < layout.size(); ++j) {
      const double d = (layout.positions[i] - layout.positions[j]).norm();
      if (d < 3 * layout.radius) {
        return "patches.positions: patches " + std::to_string(i + 1) + " and " +
               std::to_string(j + 1) + " are " + std::to_string(d * 1e3) +
               " mm apart, less than 3 radii: their images would merge";
      }
      distances.push_back(d);
    }
  }
  std::sort(distances.begin(), distances.end());
  for (std::size_t i = 1; i < distances.size(); ++i) {
    if (distances[i] - distances[i - 1] < kMinDistanceGap) {
      return "patches.positions: two pairwise distances (" + std::to_string(distances[i] * 1e3) +
             " and " + std::to_string(distances[i - 1] * 1e3) +
             " mm) differ by less than 5 mm: the layout is too symmetric to tell the patches "
             "apart";
    }
  }
  return "";
}

PatchLayout load_patch_layout(const std::string& path) {
  std::vector<double> positions, normal;
  double radius = 0;
  runtime::Parameters p("patch layout " + path);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  p.declare("patches.positions", positions, {},
            "patch centres in the flange frame, x y z per patch, m (id i+1 is triple i)");
  p.declare("patches.radius", radius, nan, "patch radius, m", runtime::Range{1e-4, 0.1});
  p.declare("patches.normal", normal, {nan, nan, nan},
            "the direction the patches face, flange frame", 3);
  try {
    p.load_file(path);
  } catch (const runtime::ConfigError& e) {
    throw std::runtime_error(e.what());
  }
  if (positions.empty()) throw std::runtime_error(path + ": patches.positions: missing");
  if (!std::isfinite(radius)) throw std::runtime_error(path + ": patches.radius: missing");
  if (positions.size() % 3 != 0) {
    throw std::runtime_error(path + ": patches.positions: " + std::to_string(positions.size()) +
                             " numbers, not x y z triples");
  }
  PatchLayout layout;
  for (std::size_t i = 0; i + 2 < positions.size(); i += 3) {
    layout.positions.emplace_back(positions[i], positions[i + 1], positions[i + 2]);
  }
  layout.radius = radius;
  layout.normal = Eigen::Vector3d(normal[0], normal[1], normal[2]);
  if (!layout.normal.allFinite()) throw std::runtime_error(path + ": patches.normal: missing");
  const std::string problem = layout_problem(layout);
  if (!problem.empty()) throw std::runtime_error(path + ": " + problem);
  layout.normal.normalize();
  return layout;
}

}  // namespace vigor::stereo
