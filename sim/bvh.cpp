#include "sim/bvh.hpp"

#include <algorithm>
#include <limits>

namespace lintel::sim {

void Bvh::build(const std::vector<Primitive>& primitives) {
  primitives_ = &primitives;
  nodes_.clear();
  order_.clear();
  if (primitives.empty()) return;
  std::vector<Aabb> boxes;
  std::vector<Eigen::Vector3d> centroids;
  for (const Primitive& p : primitives) {
    boxes.push_back(bounds(p));
    centroids.push_back(0.5 * (boxes.back().lo + boxes.back().hi));
  }
  std::vector<int> items(primitives.size());
  for (std::size_t i = 0; i < items.size(); ++i) items[i] = static_cast<int>(i);
  nodes_.reserve(2 * primitives.size());
  nodes_.emplace_back();
  build_node(0, items, 0, static_cast<int>(items.size()), boxes, centroids);
}

// Fills node `index` with the subtree of items[begin, end); children are appended as adjacent
// pairs (right = left + 1), which is what the traversal assumes.
void Bvh::build_node(int index, std::vector<int>& items, int begin, int end,
                     const std::vector<Aabb>& boxes,
                     const std::vector<Eigen::Vector3d>& centroids) {
  const auto at = [](int i) { return static_cast<std::size_t>(i); };
  Aabb box;
  Aabb centre_box;
  for (int i = begin; i < end; ++i) {
    box.grow(boxes[at(items[at(i)])]);
    centre_box.grow(centroids[at(items[at(i)])]);
  }
  nodes_[at(index)].box = box;
  constexpr int kLeafSize = 2;
  const Eigen::Vector3d spread = centre_box.hi - centre_box.lo;
  int axis = 0;
  spread.maxCoeff(&axis);
  if (end - begin <= kLeafSize || spread[axis] < 1e-9) {
    nodes_[at(index)].first = static_cast<int>(order_.size());
    nodes_[at(index)].count = end - begin;
    for (int i = begin; i < end; ++i) order_.push_back(items[at(i)]);
    return;
  }
  // Surface-area heuristic: try every split of the items sorted by centroid along each axis
  // and keep the one with the least sum of (child area x child count). Scenes hold hundreds of
  // primitives at most, so the exhaustive sweep costs nothing next to rendering.
  const auto area = [](const Aabb& b) {
    const Eigen::Vector3d e = (b.hi - b.lo).cwiseMax(0.0);
    return e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
  };
  const int n = end - begin;
  double best_cost = std::numeric_limits<double>::infinity();
  int best_axis = axis, best_split = n / 2;
  std::vector<double> right_area(static_cast<std::size_t>(n));
  for (int a = 0; a < 3; ++a) {
    std::sort(items.begin() + begin, items.begin() + end,
              [&](int x, int y) { return centroids[at(x)][a] < centroids[at(y)][a]; });
    Aabb suffix;
    for (int i = n - 1; i > 0; --i) {
      suffix.grow(boxes[at(items[at(begin + i)])]);
      right_area[at(i)] = area(suffix);
    }
    Aabb prefix;
    for (int i = 1; i < n; ++i) {
      prefix.grow(boxes[at(items[at(begin + i - 1)])]);
      const double cost = area(prefix) * i + right_area[at(i)] * (n - i);
      if (cost < best_cost) {
        best_cost = cost;
        best_axis = a;
        best_split = i;
      }
    }
  }
  std::sort(items.begin() + begin, items.begin() + end, [&](int x, int y) {
    return centroids[at(x)][best_axis] < centroids[at(y)][best_axis];
  });
  const int middle = begin + best_split;
  const int left = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  nodes_.emplace_back();
  nodes_[at(index)].first = left;
  nodes_[at(index)].count = 0;
  build_node(left, items, begin, middle, boxes, centroids);
  build_node(left + 1, items, middle, end, boxes, centroids);
}

}  // namespace lintel::sim
