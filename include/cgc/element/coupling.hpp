#pragma once
// The coupling of an interaction element with a deformable neighbour: d f / d y, the derivative
// of the element's interaction force f (an SF face's f_c, contact.hpp, or a BF cell's f_b,
// bodyforce.hpp) in the positions y of the nodes of each neighbour surface element that holds a
// projection point. One block per neighbour element: rows the element's own dofs, columns that
// neighbour element's node dofs (node-major as in surface.hpp).
#include <array>

#include <Eigen/Dense>

#include "cgc/element/surface.hpp"

namespace cgc::element {

// Rows: the interacting element's dofs; Face: the neighbour's element kind (QuadFace, AxisymEdge).
// The same neighbour element can be reported more than once for one element: the receiver adds
// the blocks.
template <int Rows, class Face>
struct CouplingBlock {
  int element = -1;                       // element index in the NeighbourSurface
  std::array<int, Face::nodes> node_ids;  // global ids of its nodes
  Eigen::Matrix<double, Rows, Face::ndof> block;
};

template <int Rows, class Face>
class CouplingSink {
public:
  virtual ~CouplingSink() = default;
  virtual void add(const CouplingBlock<Rows, Face>& block) = 0;
};

// Gathers the quadrature points' contributions per neighbour element in a fixed buffer that
// spills to the sink when full (no heap allocation per quadrature point).
template <int Rows, class Face>
class CouplingBuffer {
public:
  explicit CouplingBuffer(CouplingSink<Rows, Face>* sink) : sink_(sink) {}

  Eigen::Matrix<double, Rows, Face::ndof>& block(const SurfaceProjection& s) {
    for (int i = 0; i < size_; ++i)
      if (blocks_[i].element == s.element) return blocks_[i].block;
    if (size_ == capacity) flush();
    CouplingBlock<Rows, Face>& b = blocks_[size_++];
    b.element = s.element;
    for (int a = 0; a < Face::nodes; ++a) b.node_ids[a] = s.node_ids[a];
    b.block.setZero();
    return b.block;
  }

  void flush() {
    for (int i = 0; i < size_; ++i) sink_->add(blocks_[i]);
    size_ = 0;
  }

private:
  // An element of about r0 over a surface meshed at about r0 projects onto a few elements.
  static constexpr int capacity = 8;
  std::array<CouplingBlock<Rows, Face>, capacity> blocks_;
  int size_ = 0;
  CouplingSink<Rows, Face>* sink_;
};

}  // namespace cgc::element
