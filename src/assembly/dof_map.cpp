#include "cgc/assembly/dof_map.hpp"

#include "cgc/mesh/cell_mesh.hpp"
#include "cgc/mesh/plex.hpp"

namespace cgc::assembly {

PetscErrorCode DofMap::setup(DM dm) {
  PetscInt n;
  PetscFunctionBeginUser;
  PetscCall(DMGetDimension(dm, &n));
  dim_ = static_cast<int>(n);
  PetscCall(mesh::node_numbering(dm, &numbering_));
  PetscCall(read_constraints(dm));
  PetscCall(build_section(dm));
  PetscCall(DMCreateGlobalVector(dm, x_template_.address()));
  PetscCall(VecGetSize(x_template_, &global_size_));
  PetscCall(VecGetOwnershipRange(x_template_, &owned_lo_, &owned_hi_));
  PetscCall(build_tables(dm));
  PetscFunctionReturn(0);
}

// The values of the labels bc_0..bc_{dim-1} at every local node (-1 where unset).
PetscErrorCode DofMap::read_constraints(DM dm) {
  DMLabel bc[3] = {nullptr, nullptr, nullptr};
  PetscFunctionBeginUser;
  const char* names[3] = {"bc_0", "bc_1", "bc_2"};
  for (int c = 0; c < dim_; ++c) PetscCall(DMGetLabel(dm, names[c], &bc[c]));
  constraint_.assign(numbering_.count(), {-1, -1, -1});
  for (PetscInt n = 0; n < numbering_.count(); ++n)
    for (int c = 0; c < dim_; ++c)
      if (bc[c]) PetscCall(DMLabelGetValue(bc[c], numbering_.point(n), &constraint_[n][c]));
  PetscFunctionReturn(0);
}

// dim displacement dofs per node (on its vertex, edge or cell); the constrained components
// become section constraints.
PetscErrorCode DofMap::build_section(DM dm) {
  OwnedSection s;
  PetscInt pStart, pEnd;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetChart(dm, &pStart, &pEnd));
  PetscCall(PetscSectionCreate(PetscObjectComm((PetscObject)dm), s.address()));
  PetscCall(PetscSectionSetChart(s, pStart, pEnd));
  for (PetscInt n = 0; n < numbering_.count(); ++n) {
    PetscInt ncons = 0;
    for (int c = 0; c < dim_; ++c) ncons += constraint_[n][c] > 0;
    PetscCall(PetscSectionSetDof(s, numbering_.point(n), dim_));
    PetscCall(PetscSectionSetConstraintDof(s, numbering_.point(n), ncons));
  }
  PetscCall(PetscSectionSetUp(s));
  for (PetscInt n = 0; n < numbering_.count(); ++n) {
    PetscInt idx[3], k = 0;
    for (int c = 0; c < dim_; ++c)
      if (constraint_[n][c] > 0) idx[k++] = c;
    if (k) PetscCall(PetscSectionSetConstraintIndices(s, numbering_.point(n), idx));
  }
  PetscCall(DMSetLocalSection(dm, s));
  PetscCall(s.destroy());
  PetscFunctionReturn(0);
}

// Per local dof: global index (or -1), the derivative of its prescribed value in u, and the
// reference coordinate.
PetscErrorCode DofMap::build_tables(DM dm) {
  PetscSection ls, gs;
  PetscInt nloc;
  std::vector<double> X;
  PetscFunctionBeginUser;
  PetscCall(DMGetLocalSection(dm, &ls));
  PetscCall(DMGetGlobalSection(dm, &gs));
  PetscCall(PetscSectionGetStorageSize(ls, &nloc));
  node_offset_.assign(numbering_.count(), -1);
  dof_global_.assign(nloc, -1);
  dof_drive_.assign(nloc, 0.0);
  reference_.assign(nloc, 0.0);
  PetscCall(mesh::node_positions(dm, &X));
  for (PetscInt n = 0; n < numbering_.count(); ++n) {
    PetscInt off, goff;
    PetscCall(PetscSectionGetOffset(ls, numbering_.point(n), &off));
    PetscCall(PetscSectionGetOffset(gs, numbering_.point(n), &goff));
    if (goff < 0) goff = -(goff + 1);
    node_offset_[n] = off;
    PetscInt next = goff;
    for (int c = 0; c < dim_; ++c) {
      const PetscInt value = constraint_[n][c];
      reference_[off + c] = X[n * dim_ + c];
      if (value <= 0) {
        dof_global_[off + c] = next++;
        continue;
      }
      const auto kind = static_cast<mesh::Constraint>(value);
      dof_drive_[off + c] = kind == mesh::Constraint::driven_plus ? 1.0 : kind == mesh::Constraint::driven_minus ? -1.0 : 0.0;
      prescribed_.push_back(off + c);
    }
  }
  PetscFunctionReturn(0);
}

void DofMap::prescribe(double u, PetscScalar* xl) const {
  for (PetscInt d : prescribed_) xl[d] = u * dof_drive_[d];
}

std::vector<double> DofMap::dof_positions() const {
  std::vector<double> out(4 * (owned_hi_ - owned_lo_), 0.0);
  for (PetscInt off : node_offset_)
    for (int c = 0; c < dim_; ++c) {
      const PetscInt g = dof_global_[off + c];
      if (g < owned_lo_ || g >= owned_hi_) continue;  // constrained, or owned by another rank
      double* key = &out[4 * (g - owned_lo_)];
      for (int k = 0; k < dim_; ++k) key[k] = reference_[off + k];
      key[3] = c;
    }
  return out;
}

}  // namespace cgc::assembly
