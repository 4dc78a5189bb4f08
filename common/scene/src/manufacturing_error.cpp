#include "manufacturing_error.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <random>

namespace vigor::scene::detail {

Model with_shifted_planes(const Model& model, double max_shift, std::uint64_t seed) {
  Model built = model;
  if (max_shift <= 0) return built;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(-max_shift, max_shift);
  std::vector<double> shift(model.planes.size());
  for (auto& s : shift) s = uniform(rng);

  std::vector<std::vector<int>> planes_at(model.vertices.size());
  auto add = [&](const std::vector<int>& loop, int plane) {
    for (int v : loop)
      if (std::find(planes_at[v].begin(), planes_at[v].end(), plane) == planes_at[v].end()) planes_at[v].push_back(plane);
  };
  for (const auto& face : model.faces) {
    add(face.vertices, face.plane_index);
    for (const auto& hole : face.holes) add(hole, face.plane_index);
    for (const auto& part : face.convex_parts) add(part, face.plane_index);
  }
  for (size_t v = 0; v < model.vertices.size(); ++v) {
    const auto& planes = planes_at[v];
    if (planes.empty()) continue;
    // N delta = shift: least-norm solution (exact where three independent planes meet).
    Eigen::MatrixXd N(planes.size(), 3);
    Eigen::VectorXd r(planes.size());
    for (size_t i = 0; i < planes.size(); ++i) {
      N.row(static_cast<Eigen::Index>(i)) = model.planes[planes[i]].equation.head<3>().transpose();
      r[static_cast<Eigen::Index>(i)] = shift[planes[i]];
    }
    built.vertices[v] += N.completeOrthogonalDecomposition().solve(r);
  }
  for (size_t p = 0; p < built.planes.size(); ++p) built.planes[p].equation[3] -= shift[p];
  for (auto& face : built.faces) {
    const Eigen::Vector4d& equation = model.planes[face.plane_index].equation;
    const double orientation = face.plane.head<3>().dot(equation.head<3>()) > 0 ? 1.0 : -1.0;
    face.plane[3] -= orientation * shift[face.plane_index];
  }
  return built;
}

}  // namespace vigor::scene::detail
