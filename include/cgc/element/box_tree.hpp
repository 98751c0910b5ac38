#pragma once
// A tree of axis-aligned bounding boxes over a set of items (a bounding volume hierarchy), for
// nearest-item searches whose cost grows with the logarithm of the number of items, not with the
// query point's distance from them: a node whose box lies farther than the best distance found
// so far is skipped with everything below it.
// The tree's shape is chosen once, by median splits of the items' centres (build); when the items
// move (a deforming surface keeps its connectivity) only the boxes are refitted (refit), so
// neighbours in the tree stay neighbours in space.
#include <cstddef>
#include <vector>

#include "cgc/core/math.hpp"

namespace cgc::element {

struct Box {
  Vec3 lo, hi;
};

// Squared distance from x to the box (0 inside it).
inline double box_distance2(const Vec3& x, const Box& b) { return (b.lo - x).cwiseMax(x - b.hi).cwiseMax(0.0).squaredNorm(); }

class BoxTree {
public:
  // The shape and the boxes for these items (at least one).
  void build(const std::vector<Box>& items);
  // The same items moved: every node's box again, the shape kept.
  void refit(const std::vector<Box>& items);
  std::size_t items() const { return order_.size(); }

  // Calls visit(item) for the items of every leaf whose box lies within reach2() (squared), the
  // nearer of two children first; the visitor shrinks reach2() as it finds nearer items.
  template <class Reach, class Visit>
  void search(const Vec3& x, Reach&& reach2, Visit&& visit) const;

private:
  // Preorder: an inner node's first child follows it, its second is at `second`; a leaf holds
  // order_[first .. first + count).
  struct Node {
    Box box;
    int first = 0, count = 0, second = -1;
  };
  static constexpr int leaf_size = 4;
  void split(int first, int last, const std::vector<Vec3>& centres);
  void fit(int node, const std::vector<Box>& items);

  std::vector<Node> nodes_;
  std::vector<int> order_;  // the items, leaf by leaf
};

template <class Reach, class Visit>
void BoxTree::search(const Vec3& x, Reach&& reach2, Visit&& visit) const {
  // (A fixed stack: each level leaves at most one node waiting, the depth is ~log2(n / 4); each
  // waits with its box's distance, computed once.)
  struct Waiting {
    int node;
    double d2;
  };
  Waiting stack[128];
  int top = 0;
  stack[top++] = {0, box_distance2(x, nodes_[0].box)};
  while (top > 0) {
    const Waiting w = stack[--top];
    if (w.d2 > reach2()) continue;
    const Node& node = nodes_[w.node];
    if (node.count > 0) {
      for (int k = node.first; k < node.first + node.count; ++k) visit(order_[k]);
      continue;
    }
    const Waiting a{w.node + 1, box_distance2(x, nodes_[w.node + 1].box)};
    const Waiting b{node.second, box_distance2(x, nodes_[node.second].box)};
    stack[top++] = a.d2 <= b.d2 ? b : a;  // the farther one waits
    stack[top++] = a.d2 <= b.d2 ? a : b;
  }
}

}  // namespace cgc::element
