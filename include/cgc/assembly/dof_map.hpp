#pragma once
// The displacement dofs of a distributed DMPlex (labels from plex.hpp): dim per node (a vertex;
// at order 2 also an edge's and a cell's, plex.hpp's NodeNumbering) in the DM's PetscSection, the Dirichlet components (labels bc_c) as its constraints. The global
// vector holds the free dofs, x of the EquilibriumSystem; a local vector holds every dof of the
// local vertices, constrained ones included, which the assembly fills with their prescribed
// values u * d(value)/du. Nodes are numbered locally as NodeNumbering does, the vertices first.
// Per local dof the map keeps the free dof's global index (-1 where
// constrained), that derivative, and the reference coordinate.
#include <petscdmplex.h>

#include <array>
#include <vector>

#include "cgc/core/math.hpp"
#include "cgc/core/owned.hpp"
#include "cgc/mesh/plex.hpp"

namespace cgc::assembly {

// One element's view of a local displacement: local dofs, global indices, drives, reference
// and current positions of its N nodes (dofs node-major).
template <int D, int N>
struct ElementDofs {
  std::array<PetscInt, D * N> dof, gidx;
  Eigen::Matrix<double, D * N, 1> drive;
  Eigen::Matrix<double, D, N> X, x;
};

class DofMap {
public:
  // Collective. Sets the local section of `dm` (which the map does not keep).
  PetscErrorCode setup(DM dm);

  int dim() const { return dim_; }
  Vec template_vector() const { return x_template_; }  // the global (x) layout
  PetscInt global_dofs() const { return global_size_; }
  PetscInt local_size() const { return static_cast<PetscInt>(dof_global_.size()); }
  PetscInt offset(PetscInt node) const { return node_offset_[node]; }  // its first local dof
  PetscInt num_nodes() const { return static_cast<PetscInt>(node_offset_.size()); }
  PetscInt num_vertices() const { return numbering_.vertices(); }  // nodes 0 .. num_vertices() - 1
  int order() const { return numbering_.order; }
  PetscInt global(PetscInt dof) const { return dof_global_[dof]; }
  double drive(PetscInt dof) const { return dof_drive_[dof]; }
  double reference(PetscInt dof) const { return reference_[dof]; }

  // Prescribed values into a local displacement array: u * drive on the constrained dofs.
  void prescribe(double u, PetscScalar* xl) const;
  // Per free dof of x on this rank, in x's local order: the reference position of its node
  // (x, y, z; z = 0 in 2D) and its component, 4 values each. A dof's key whatever the partition.
  std::vector<double> dof_positions() const;

  template <int D, int N>
  void element(const std::array<PetscInt, N>& nodes, const PetscScalar* xl, ElementDofs<D, N>* e) const {
    for (int j = 0; j < N; ++j)
      for (int c = 0; c < D; ++c) {
        const PetscInt d = node_offset_[nodes[j]] + c;
        e->dof[j * D + c] = d;
        e->gidx[j * D + c] = dof_global_[d];
        e->drive(j * D + c) = dof_drive_[d];
        e->X(c, j) = reference_[d];
        e->x(c, j) = e->X(c, j) + PetscRealPart(xl[d]);
      }
  }

private:
  PetscErrorCode read_constraints(DM dm);
  PetscErrorCode build_section(DM dm);
  PetscErrorCode build_tables(DM dm);

  int dim_ = 0;
  mesh::NodeNumbering numbering_;
  PetscInt global_size_ = 0, owned_lo_ = 0, owned_hi_ = 0;
  OwnedVec x_template_;
  std::vector<std::array<PetscInt, 3>> constraint_;  // local node -> bc_c value, <= 0 where free
  std::vector<PetscInt> node_offset_;   // local node -> offset in the local vector
  std::vector<PetscInt> dof_global_;    // local dof -> global index, -1 where constrained
  std::vector<double> dof_drive_;       // local dof -> d(value)/du for constrained dofs
  std::vector<double> reference_;       // local dof -> reference coordinate
  std::vector<PetscInt> prescribed_;    // local dofs with a prescribed value (fixed ones: 0)
};

}  // namespace cgc::assembly
