#pragma once
// How element results enter the assembly: the kernels of each dimension, an element's
// stiffness block into the Jacobian (with the dR/du column through its prescribed dofs), and
// the coupling blocks to a neighbour surface's nodes (neighbour_exchange.hpp).
#include <petscmat.h>

#include <algorithm>
#include <array>

#include "cgc/assembly/neighbour_exchange.hpp"
#include "cgc/element/bodyforce.hpp"
#include "cgc/element/contact.hpp"
#include "cgc/element/coupling.hpp"
#include "cgc/element/q1p0.hpp"
#include "cgc/element/q2p1.hpp"

namespace cgc::assembly {

// The element kinds of a D-dimensional Q1 scene (2: axisymmetric): Q1P0 cells and their faces.
template <int D>
struct KernelsOf;
template <>
struct KernelsOf<2> {
  using Face = element::AxisymEdge;
  using Cell = element::AxisymCell;
  static constexpr int dim = 2, cell_nodes = 4;
};
template <>
struct KernelsOf<3> {
  using Face = element::QuadFace;
  using Cell = element::HexCell;
  static constexpr int dim = 3, cell_nodes = 8;
};
// The second-order axisymmetric scene: Q2P1 rings and their 3-node edges (SF against rigid
// obstacles only).
struct Q2Kernels {
  using Face = element::AxisymEdge3;
  static constexpr int dim = 2, cell_nodes = 9;
};

// The bulk kernels of every kind under one name (Q1P0 by the coordinates' size, Q2P1 for 9
// nodes), for code written once over the kind.
inline element::ElementStatus bulk_element(const model::NeoHookean& m, element::Kinematics k,
                                           const element::AxisymCoords& X, const element::AxisymCoords& x, double& e,
                                           element::AxisymVector& f, element::AxisymMatrix* K) {
  return element::axisym_q1p0(m, k, X, x, e, f, K);
}
inline element::ElementStatus bulk_element(const model::NeoHookean& m, element::Kinematics k,
                                           const element::HexCoords& X, const element::HexCoords& x, double& e,
                                           element::HexVector& f, element::HexMatrix* K) {
  return element::hex_q1p0(m, k, X, x, e, f, K);
}
inline element::ElementStatus bulk_element(const model::NeoHookean& m, element::Kinematics k,
                                           const element::AxisymQ2Coords& X, const element::AxisymQ2Coords& x,
                                           double& e, element::AxisymQ2Vector& f, element::AxisymQ2Matrix* K) {
  return element::axisym_q2p1(m, k, X, x, e, f, K);
}
// The Cauchy stress at the cell's centre, for output.
inline element::ElementStatus centre_stress(const model::NeoHookean& m, element::Kinematics k,
                                            const element::AxisymCoords& X, const element::AxisymCoords& x, Mat3* sigma) {
  element::AxisymStress s;
  const element::ElementStatus st = element::axisym_q1p0_stress(m, k, X, x, s);
  *sigma = s.centre;
  return st;
}
inline element::ElementStatus centre_stress(const model::NeoHookean& m, element::Kinematics k,
                                            const element::HexCoords& X, const element::HexCoords& x, Mat3* sigma) {
  element::HexStress s;
  const element::ElementStatus st = element::hex_q1p0_stress(m, k, X, x, s);
  *sigma = s.centre;
  return st;
}
inline element::ElementStatus centre_stress(const model::NeoHookean& m, element::Kinematics k,
                                            const element::AxisymQ2Coords& X, const element::AxisymQ2Coords& x,
                                            Mat3* sigma) {
  element::AxisymQ2P1Stress s;
  const element::ElementStatus st = element::axisym_q2p1_stress(m, k, X, x, s);
  *sigma = s.gauss[8];  // the 3x3 rule's point 8 is the centre (q2p1.hpp)
  return st;
}

// The first N entries of a node array (cells keep 9 slots, faces 4, whatever their kind).
template <int N, size_t M>
std::array<PetscInt, N> first(const std::array<PetscInt, M>& a) {
  std::array<PetscInt, N> out;
  std::copy(a.begin(), a.begin() + N, out.begin());
  return out;
}

// K into J at (rows, cols), and K * drive (the derivative through prescribed values) into col_u.
template <int N, int M>
PetscErrorCode add_block(Mat J, const std::array<PetscInt, N>& rows, const std::array<PetscInt, M>& cols,
                         const Eigen::Matrix<double, N, M>& K, const Eigen::Matrix<double, M, 1>& drive,
                         PetscInt col_u) {
  PetscFunctionBeginUser;
  const Eigen::Matrix<double, N, M, Eigen::RowMajor> rm = K;
  PetscCall(MatSetValues(J, N, rows.data(), M, cols.data(), rm.data(), ADD_VALUES));
  if (!drive.isZero()) {
    const Eigen::Matrix<double, N, 1> column = K * drive;
    PetscCall(MatSetValues(J, N, rows.data(), 1, &col_u, column.data(), ADD_VALUES));
  }
  PetscFunctionReturn(0);
}

// Receives the neighbour couplings of one face (SF) or cell (BF) and adds them to J: rows the
// element's dofs, columns the dofs of the neighbour surface element's nodes and, with the
// current densities, of the nodes of the cell under it.
template <int NR, class Face>
class CouplingToMatrix : public element::CouplingSink<NR, Face> {
public:
  CouplingToMatrix(Mat J, const std::array<PetscInt, NR>& rows, const GatheredSurface& s, PetscInt col_u)
      : J_(J), rows_(rows), s_(s), col_u_(col_u) {}
  void add(const element::CouplingBlock<NR, Face>& b) override {
    add_columns<Face::neighbour_nodes>(b.node_ids, b.block);
    for (int k = 0; k < b.n_cells; ++k) add_columns<Face::cell_nodes>(b.cell_node_ids[k], b.cell_blocks[k]);
  }
  PetscErrorCode error = 0;

private:
  // A block whose columns are the dofs of the surface nodes `nodes` (node-major).
  template <int N>
  void add_columns(const std::array<int, N>& nodes, const Eigen::Matrix<double, NR, N * Face::dim>& block) {
    std::array<PetscInt, N * Face::dim> cols;
    Eigen::Matrix<double, N * Face::dim, 1> drive;
    for (int a = 0; a < N; ++a)
      for (int c = 0; c < Face::dim; ++c) {
        cols[a * Face::dim + c] = s_.dof_global[nodes[a] * Face::dim + c];
        drive(a * Face::dim + c) = s_.dof_drive[nodes[a] * Face::dim + c];
      }
    if (!error) error = add_block<NR, N * Face::dim>(J_, rows_, cols, block, drive, col_u_);
  }

  Mat J_;
  const std::array<PetscInt, NR>& rows_;
  const GatheredSurface& s_;
  PetscInt col_u_;
};

}  // namespace cgc::assembly
