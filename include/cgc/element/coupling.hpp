#pragma once
// The coupling of an interaction element with a deformable neighbour: d f / d y, the derivative
// of the element's interaction force f (an SF face's f_c, contact.hpp, or a BF cell's f_b,
// bodyforce.hpp) in the positions y of the nodes of each neighbour surface element that holds a
// projection point. One block per neighbour element: rows the element's own dofs, columns the
// dofs of the nodes its projections depend on (node-major as in surface.hpp); and, where the neighbour surface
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
  static constexpr int max_cells = 3;     // NeighbourDensity's cells
  int element = -1;                       // element index in the NeighbourSurface
  std::array<int, Face::neighbour_nodes> node_ids;  // global ids of the nodes the projection depends on
  Eigen::Matrix<double, Rows, Face::neighbour_ndof> block;  // through r, n_p (and s: J_l along the field)
  int n_cells = 0;                        // cells whose J enters J_l: the blocks below
  std::array<std::array<int, Face::cell_nodes>, max_cells> cell_node_ids;  // global ids, kernel order
  std::array<Eigen::Matrix<double, Rows, Face::cell_ndof>, max_cells> cell_blocks;  // through their J
};

template <int Rows, class Face>
class CouplingSink {
public:
  virtual ~CouplingSink() = default;
  virtual void add(const CouplingBlock<Rows, Face>& block) = 0;
};

// Gathers the quadrature points' contributions per neighbour element in a fixed buffer that
// spills to the sink when full (no heap allocation per quadrature point). Besides the block
// through r and n_p it sums, per cell entering J_l (NeighbourDensity), the forces of the points
// weighted by that cell's share of J_l over J_l: with f = f_0 / J_l, d f / d y through the cell's
// J is -f w dJ/dy / J_l, added when the block leaves.
template <int Rows, class Face>
class CouplingBuffer {
public:
  using Block = Eigen::Matrix<double, Rows, Face::neighbour_ndof>;
  using Force = Eigen::Matrix<double, Rows, 1>;

  CouplingBuffer(CouplingSink<Rows, Face>* sink, const NeighbourSurface& surface) : sink_(sink), surface_(surface) {}

  // The block of the element holding s, to which the caller adds its terms through r and n_p.
  Block& block(const SurfaceProjection& s) { return entry(s).b.block; }

  // The point's force share f (already divided by J_l = d.J): its terms through J_l, by the
  // cells' J (at the flush) and through s (now).
  void add_density(const SurfaceProjection& s, const NeighbourDensity& d, const Force& share) {
    Entry& en = entry(s);
    for (int k = 0; k < CouplingBlock<Rows, Face>::max_cells; ++k) {
      if (d.cells[k] < 0 || d.weights[k] == 0) continue;
      en.cells[k] = d.cells[k];  // (the element's neighbours: the same for every point on it)
      en.cell_force[k] += (d.weights[k] / d.J) * share;
    }
    if (!d.dJ_dy.isZero()) en.b.block.noalias() -= (share / d.J) * d.dJ_dy.template leftCols<Face::neighbour_ndof>();
  }

  void flush() {
    for (int i = 0; i < size_; ++i) {
      Entry& en = entries_[i];
      CouplingBlock<Rows, Face>& b = en.b;
      b.n_cells = 0;
      if (surface_.has_cells())
        for (int k = 0; k < CouplingBlock<Rows, Face>::max_cells; ++k) {
          if (en.cells[k] < 0 || en.cell_force[k].isZero()) continue;
          const NeighbourCell& c = surface_.cell(en.cells[k]);
          for (int a = 0; a < Face::cell_nodes; ++a) b.cell_node_ids[b.n_cells][a] = c.node_ids[a];
          b.cell_blocks[b.n_cells++].noalias() =
              -en.cell_force[k] * c.gradient.template head<Face::cell_ndof>().transpose();
        }
      sink_->add(b);
    }
    size_ = 0;
  }

private:
  struct Entry {
    CouplingBlock<Rows, Face> b;
    std::array<int, CouplingBlock<Rows, Face>::max_cells> cells{-1, -1, -1};
    std::array<Force, CouplingBlock<Rows, Face>::max_cells> cell_force;
  };

  Entry& entry(const SurfaceProjection& s) {
    for (int i = 0; i < size_; ++i)
      if (entries_[i].b.element == s.element) return entries_[i];
    if (size_ == capacity) flush();
    Entry& en = entries_[size_++];
    en.b.element = s.element;
    for (int a = 0; a < Face::neighbour_nodes; ++a) en.b.node_ids[a] = s.node_ids[a];
    en.b.block.setZero();
    en.cells = {-1, -1, -1};
    for (Force& f : en.cell_force) f.setZero();
    return en;
  }

  // An element of about r0 over a surface meshed at about r0 projects onto a few elements.
  static constexpr int capacity = 8;
  std::array<Entry, capacity> entries_;
  int size_ = 0;
  CouplingSink<Rows, Face>* sink_;
  const NeighbourSurface& surface_;
};

}  // namespace cgc::element
