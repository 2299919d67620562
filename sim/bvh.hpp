// Bounding-volume hierarchy over the static primitives of a scene: median split on the longest
// axis of the centroid bounds, up to 4 primitives per leaf, iterative front-to-back traversal.
// A 640x480 depth frame of a corridor (~100 primitives) needs ~1-3 primitive tests per ray.
#pragma once

#include <functional>
#include <vector>

#include "sim/geometry.hpp"

namespace lintel::sim {

class Bvh {
 public:
  // Keeps indices into `primitives`; the vector must outlive the Bvh and not change.
  void build(const std::vector<Primitive>& primitives);

  // Nearest hit closer than hit.t among primitives that `accept(index)` allows; sets
  // hit.primitive to the index. Returns true when something was hit.
  template <typename Accept>
  bool cast(const Ray& ray, Hit& hit, const Accept& accept) const;

  std::size_t node_count() const { return nodes_.size(); }

 private:
  struct Node {
    Aabb box;
    int first = 0;  // leaf: first index into order_; inner: index of the left child
    int count = 0;  // leaf: number of primitives; inner: 0 (right child = left + 1)
  };
  void build_node(int index, std::vector<int>& items, int begin, int end,
                  const std::vector<Aabb>& boxes, const std::vector<Eigen::Vector3d>& centroids);

  const std::vector<Primitive>* primitives_ = nullptr;
  std::vector<Node> nodes_;
  std::vector<int> order_;
};

template <typename Accept>
bool Bvh::cast(const Ray& ray, Hit& hit, const Accept& accept) const {
  if (nodes_.empty()) return false;
  const Eigen::Vector3d inv_dir = ray.dir.cwiseInverse();
  // Entries carry the entry distance computed when pushed, so each box is tested once.
  struct Entry {
    int node;
    double t;
  };
  Entry stack[64];
  int top = 0;
  const double t_root = nodes_[0].box.enter(ray, inv_dir, hit.t);
  if (t_root == std::numeric_limits<double>::infinity()) return false;
  stack[top++] = {0, t_root};
  bool found = false;
  while (top > 0) {
    const Entry entry = stack[--top];
    if (entry.t > hit.t) continue;  // a closer hit was found since it was pushed
    const Node& node = nodes_[static_cast<std::size_t>(entry.node)];
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const int index = order_[static_cast<std::size_t>(i)];
        if (!accept(index)) continue;
        if (intersect((*primitives_)[static_cast<std::size_t>(index)], ray, hit)) {
          hit.primitive = index;
          found = true;
        }
      }
      continue;
    }
    // Push the farther child first so the nearer one is visited first and shrinks hit.t.
    const int left = node.first;
    const int right = node.first + 1;
    const double t_left = nodes_[static_cast<std::size_t>(left)].box.enter(ray, inv_dir, hit.t);
    const double t_right = nodes_[static_cast<std::size_t>(right)].box.enter(ray, inv_dir, hit.t);
    constexpr double kMiss = std::numeric_limits<double>::infinity();
    const bool left_first = t_left <= t_right;
    const Entry near{left_first ? left : right, left_first ? t_left : t_right};
    const Entry far{left_first ? right : left, left_first ? t_right : t_left};
    if (far.t != kMiss) stack[top++] = far;
    if (near.t != kMiss) stack[top++] = near;
  }
  return found;
}

}  // namespace lintel::sim
