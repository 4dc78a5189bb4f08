// BSP tree construction and traversal (paper §2.3.1, ref. [2]).

#include <algorithm>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <unordered_map>

#include <spdlog/spdlog.h>
#include <vigor/scene/bsp.hpp>

#include "polygon.hpp"

namespace vigor::scene {
namespace {

// Points closer than this to a partitioning plane count as on it (metres).
constexpr double kPlaneEpsilon = 1e-9;
// Each split counts as this many units of imbalance when choosing a splitter: few splits first.
constexpr int kSplitWeight = 8;
// Splitter candidates tried per node (all for small models; a sample for large meshes).
constexpr size_t kMaxCandidates = 64;

std::uint64_t undirected_key(int a, int b) {
  const auto lo = static_cast<std::uint32_t>(std::min(a, b)), hi = static_cast<std::uint32_t>(std::max(a, b));
  return (static_cast<std::uint64_t>(lo) << 32) | hi;
}

struct Work {
  detail::LabelledPolygon polygon;
  int face;
  int plane;  // distinct plane index of the face
};

int classify(const detail::Points& points, const Eigen::Vector4d& plane) {
  bool front = false, back = false;
  for (const auto& p : points) {
    const int s = detail::side_of(plane, p, kPlaneEpsilon);
    front |= s > 0;
    back |= s < 0;
  }
  if (front && back) return 2;  // straddles
  if (front) return 1;
  if (back) return -1;
  return 0;  // on the plane
}

class Builder {
 public:
  Builder(const Model& model, std::vector<BspTree::Node>& nodes, std::vector<Fragment>& fragments, int& splits)
      : model_(model), nodes_(nodes), fragments_(fragments), splits_(splits) {}

  int build(std::vector<Work> work) {
    if (work.empty()) return -1;
    const int plane = choose_splitter(work);
    const Eigen::Vector4d equation = model_.planes[plane].equation;
    const int index = static_cast<int>(nodes_.size());
    nodes_.push_back({});
    nodes_[index].plane = equation;
    std::vector<Work> front, back;
    for (auto& w : work) {
      const int c = w.plane == plane ? 0 : classify(w.polygon.points, equation);
      if (c == 0) {
        nodes_[index].fragments.push_back(static_cast<int>(fragments_.size()));
        fragments_.push_back({w.face, w.polygon.points, w.polygon.labels});
      } else if (c == 1) {
        front.push_back(std::move(w));
      } else if (c == -1) {
        back.push_back(std::move(w));
      } else {
        detail::LabelledPolygon f, b;
        detail::split_convex(w.polygon, equation, kPlaneEpsilon, -1, f, b);
        ++splits_;
        if (!f.points.empty()) front.push_back({std::move(f), w.face, w.plane});
        if (!b.points.empty()) back.push_back({std::move(b), w.face, w.plane});
      }
    }
    const int front_child = build(std::move(front));
    const int back_child = build(std::move(back));
    nodes_[index].front = front_child;
    nodes_[index].back = back_child;
    return index;
  }

 private:
  int choose_splitter(const std::vector<Work>& work) const {
    std::vector<int> candidates;
    for (const auto& w : work)
      if (std::find(candidates.begin(), candidates.end(), w.plane) == candidates.end()) candidates.push_back(w.plane);
    if (candidates.size() > kMaxCandidates) {
      std::vector<int> sample;
      const size_t stride = candidates.size() / kMaxCandidates;
      for (size_t i = 0; i < candidates.size() && sample.size() < kMaxCandidates; i += stride) sample.push_back(candidates[i]);
      candidates = std::move(sample);
    }
    int best = candidates.front();
    long best_score = -1;
    for (int plane : candidates) {
      const Eigen::Vector4d& equation = model_.planes[plane].equation;
      long splits = 0, front = 0, back = 0;
      for (const auto& w : work) {
        if (w.plane == plane) continue;
        const int c = classify(w.polygon.points, equation);
        splits += c == 2;
        front += c == 1;
        back += c == -1;
      }
      const long score = kSplitWeight * splits + std::abs(front - back);
      if (best_score < 0 || score < best_score) {
        best_score = score;
        best = plane;
      }
    }
    return best;
  }

  const Model& model_;
  std::vector<BspTree::Node>& nodes_;
  std::vector<Fragment>& fragments_;
  int& splits_;
};

}  // namespace

BspTree::BspTree(const Model& model) : model_(&model) {
  if (model.faces.empty()) throw std::invalid_argument("BspTree: model '" + model.name + "' has no faces");
  std::unordered_map<std::uint64_t, int> edge_of;
  for (size_t e = 0; e < model.edges.size(); ++e) edge_of[undirected_key(model.edges[e].a, model.edges[e].b)] = static_cast<int>(e);
  std::vector<Work> work;
  for (size_t f = 0; f < model.faces.size(); ++f) {
    const Face& face = model.faces[f];
    for (const auto& part : face.convex_parts) {
      Work w{{}, static_cast<int>(f), face.plane_index};
      for (size_t i = 0; i < part.size(); ++i) {
        w.polygon.points.push_back(model.vertices[part[i]]);
        auto it = edge_of.find(undirected_key(part[i], part[(i + 1) % part.size()]));
        w.polygon.labels.push_back(it == edge_of.end() ? -1 : it->second);
      }
      work.push_back(std::move(w));
    }
  }
  Builder builder(model, nodes_, fragments_, split_count_);
  root_ = builder.build(std::move(work));
  spdlog::debug("BSP of '{}': {} planes, {} nodes, {} fragments, {} splits, depth {}", model.name, model.planes.size(),
                nodes_.size(), fragments_.size(), split_count_, depth());
}

int BspTree::depth() const {
  std::function<int(int)> depth_of = [&](int node) -> int {
    if (node < 0) return 0;
    return 1 + std::max(depth_of(nodes_[node].front), depth_of(nodes_[node].back));
  };
  return depth_of(root_);
}

std::vector<int> BspTree::front_to_back(const Eigen::Vector3d& eye) const {
  std::vector<int> order;
  order.reserve(fragments_.size());
  // In-order scan: the eye's side of each node's plane first, then the plane, then the far side.
  std::function<void(int)> visit = [&](int node) {
    if (node < 0) return;
    const Node& n = nodes_[node];
    const bool eye_in_front = n.plane.head<3>().dot(eye) + n.plane[3] >= 0;
    visit(eye_in_front ? n.front : n.back);
    order.insert(order.end(), n.fragments.begin(), n.fragments.end());
    visit(eye_in_front ? n.back : n.front);
  };
  visit(root_);
  return order;
}

std::vector<int> BspTree::back_to_front(const Eigen::Vector3d& eye) const {
  std::vector<int> order = front_to_back(eye);
  std::reverse(order.begin(), order.end());
  return order;
}

}  // namespace vigor::scene
