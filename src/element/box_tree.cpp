#include "cgc/element/box_tree.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>

namespace cgc::element {

void BoxTree::build(const std::vector<Box>& items) {
  if (items.empty()) throw std::invalid_argument("BoxTree: no items");
  std::vector<Vec3> centres(items.size());
  for (std::size_t i = 0; i < items.size(); ++i) centres[i] = 0.5 * (items[i].lo + items[i].hi);
  order_.resize(items.size());
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.clear();
  nodes_.reserve(2 * items.size() / leaf_size + 2);
  split(0, static_cast<int>(items.size()), centres);
  fit(0, items);
}

// The node for order_[first, last): a leaf when small, else halves at the median of the centres
// along the axis they spread most (halves of equal counts: the depth is ~log2(n / leaf_size)).
void BoxTree::split(int first, int last, const std::vector<Vec3>& centres) {
  const int node = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  if (last - first <= leaf_size) {
    nodes_[node].first = first;
    nodes_[node].count = last - first;
    return;
  }
  Vec3 lo = centres[order_[first]], hi = lo;
  for (int k = first + 1; k < last; ++k) {
    lo = lo.cwiseMin(centres[order_[k]]);
    hi = hi.cwiseMax(centres[order_[k]]);
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int middle = first + (last - first) / 2;
  std::nth_element(order_.begin() + first, order_.begin() + middle, order_.begin() + last,
                   [&](int a, int b) { return centres[a](axis) < centres[b](axis); });
  split(first, middle, centres);
  nodes_[node].second = static_cast<int>(nodes_.size());
  split(middle, last, centres);
}

void BoxTree::refit(const std::vector<Box>& items) {
  if (items.size() != order_.size()) throw std::invalid_argument("BoxTree::refit: another number of items");
  fit(0, items);
}

void BoxTree::fit(int node, const std::vector<Box>& items) {
  Node& n = nodes_[node];
  if (n.count > 0) {
    n.box = items[order_[n.first]];
    for (int k = n.first + 1; k < n.first + n.count; ++k) {
      n.box.lo = n.box.lo.cwiseMin(items[order_[k]].lo);
      n.box.hi = n.box.hi.cwiseMax(items[order_[k]].hi);
    }
    return;
  }
  fit(node + 1, items);
  fit(n.second, items);
  const Box &a = nodes_[node + 1].box, &b = nodes_[n.second].box;
  n.box = {a.lo.cwiseMin(b.lo), a.hi.cwiseMax(b.hi)};
}

}  // namespace cgc::element
