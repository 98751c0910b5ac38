#pragma once
// The coupling of an interaction element with a deformable neighbour: d f / d y, the derivative
// of the element's interaction force f (an SF face's f_c, contact.hpp, or a BF cell's f_b,
// bodyforce.hpp) in the positions y of the nodes of each neighbour surface element that holds a
// projection point. One block per neighbour element: rows the element's own dofs, columns that
// neighbour element's node dofs (node-major as in surface.hpp); and, where the neighbour surface
// has its cells (the current densities, MODEL.md §1), a second block through the neighbour's
// density 1/J_l, columns the node dofs of the cell under that element.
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
  Eigen::Matrix<double, Rows, Face::ndof> block;  // through r and n_p
  bool has_cell = false;                  // the surface has cells: the block below is set
  std::array<int, Face::cell_nodes> cell_node_ids;  // global ids of the cell's nodes, kernel order
  Eigen::Matrix<double, Rows, Face::cell_ndof> cell_block;  // through J_l of that cell
};

template <int Rows, class Face>
class CouplingSink {
public:
  virtual ~CouplingSink() = default;
  virtual void add(const CouplingBlock<Rows, Face>& block) = 0;
};

// Gathers the quadrature points' contributions per neighbour element in a fixed buffer that
// spills to the sink when full (no heap allocation per quadrature point). Besides the block
// through r and n_p it sums the force of the points that project onto each element: with
// f = f_0 / J_l there, d f / d y through J_l is -f dJ_l/dy / J_l, added when the block leaves.
template <int Rows, class Face>
class CouplingBuffer {
public:
  using Block = Eigen::Matrix<double, Rows, Face::ndof>;
  using Force = Eigen::Matrix<double, Rows, 1>;
  struct Terms {
    Block& block;
    Force& force;
  };

  CouplingBuffer(CouplingSink<Rows, Face>* sink, const NeighbourSurface& surface) : sink_(sink), surface_(surface) {}

  Terms terms(const SurfaceProjection& s) {
    for (int i = 0; i < size_; ++i)
      if (blocks_[i].element == s.element) return {blocks_[i].block, forces_[i]};
    if (size_ == capacity) flush();
    CouplingBlock<Rows, Face>& b = blocks_[size_];
    b.element = s.element;
    for (int a = 0; a < Face::nodes; ++a) b.node_ids[a] = s.node_ids[a];
    b.block.setZero();
    forces_[size_].setZero();
    return {b.block, forces_[size_++]};
  }

  void flush() {
    for (int i = 0; i < size_; ++i) {
      CouplingBlock<Rows, Face>& b = blocks_[i];
      b.has_cell = surface_.has_cells();
      if (b.has_cell) {
        const NeighbourCell& c = surface_.cell(b.element);
        for (int a = 0; a < Face::cell_nodes; ++a) b.cell_node_ids[a] = c.node_ids[a];
        b.cell_block.noalias() = (-1 / c.J) * forces_[i] * c.gradient.template head<Face::cell_ndof>().transpose();
      }
      sink_->add(b);
    }
    size_ = 0;
  }

private:
  // An element of about r0 over a surface meshed at about r0 projects onto a few elements.
  static constexpr int capacity = 8;
  std::array<CouplingBlock<Rows, Face>, capacity> blocks_;
  std::array<Force, capacity> forces_;
  int size_ = 0;
  CouplingSink<Rows, Face>* sink_;
  const NeighbourSurface& surface_;
};

}  // namespace cgc::element
