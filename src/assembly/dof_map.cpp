#include "cgc/assembly/dof_map.hpp"

#include "cgc/mesh/cell_mesh.hpp"

namespace cgc::assembly {

PetscErrorCode DofMap::setup(DM dm) {
  PetscInt n;
  PetscFunctionBeginUser;
  PetscCall(DMGetDimension(dm, &n));
  dim_ = static_cast<int>(n);
  PetscCall(read_constraints(dm));
  PetscCall(build_section(dm));
  PetscCall(DMCreateGlobalVector(dm, x_template_.address()));
  PetscCall(VecGetSize(x_template_, &global_size_));
  PetscCall(VecGetOwnershipRange(x_template_, &owned_lo_, &owned_hi_));
  PetscCall(build_tables(dm));
  PetscFunctionReturn(0);
}

// The values of the labels bc_0..bc_{dim-1} at every local vertex (-1 where unset).
PetscErrorCode DofMap::read_constraints(DM dm) {
  PetscInt vStart, vEnd;
  DMLabel bc[3] = {nullptr, nullptr, nullptr};
  PetscFunctionBeginUser;
  const char* names[3] = {"bc_0", "bc_1", "bc_2"};
  for (int c = 0; c < dim_; ++c) PetscCall(DMGetLabel(dm, names[c], &bc[c]));
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  constraint_.assign(vEnd - vStart, {-1, -1, -1});
  for (PetscInt v = vStart; v < vEnd; ++v)
    for (int c = 0; c < dim_; ++c)
      if (bc[c]) PetscCall(DMLabelGetValue(bc[c], v, &constraint_[v - vStart][c]));
  PetscFunctionReturn(0);
}

// dim displacement dofs per vertex; the constrained components become section constraints.
PetscErrorCode DofMap::build_section(DM dm) {
  OwnedSection s;
  PetscInt pStart, pEnd, vStart, vEnd;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetChart(dm, &pStart, &pEnd));
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  PetscCall(PetscSectionCreate(PetscObjectComm((PetscObject)dm), s.address()));
  PetscCall(PetscSectionSetChart(s, pStart, pEnd));
  for (PetscInt v = vStart; v < vEnd; ++v) {
    PetscInt ncons = 0;
    for (int c = 0; c < dim_; ++c) ncons += constraint_[v - vStart][c] > 0;
    PetscCall(PetscSectionSetDof(s, v, dim_));
    PetscCall(PetscSectionSetConstraintDof(s, v, ncons));
  }
  PetscCall(PetscSectionSetUp(s));
  for (PetscInt v = vStart; v < vEnd; ++v) {
    PetscInt idx[3], n = 0;
    for (int c = 0; c < dim_; ++c)
      if (constraint_[v - vStart][c] > 0) idx[n++] = c;
    if (n) PetscCall(PetscSectionSetConstraintIndices(s, v, idx));
  }
  PetscCall(DMSetLocalSection(dm, s));
  PetscCall(s.destroy());
  PetscFunctionReturn(0);
}

// Per local dof: global index (or -1), the derivative of its prescribed value in u, and the
// reference coordinate.
PetscErrorCode DofMap::build_tables(DM dm) {
  PetscSection ls, gs, cs;
  PetscInt vStart, vEnd, nloc;
  Vec coords;
  const PetscScalar* X;
  PetscFunctionBeginUser;
  PetscCall(DMGetLocalSection(dm, &ls));
  PetscCall(DMGetGlobalSection(dm, &gs));
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  PetscCall(PetscSectionGetStorageSize(ls, &nloc));
  node_offset_.assign(vEnd - vStart, -1);
  dof_global_.assign(nloc, -1);
  dof_drive_.assign(nloc, 0.0);
  reference_.assign(nloc, 0.0);
  PetscCall(DMGetCoordinatesLocal(dm, &coords));
  PetscCall(DMGetCoordinateSection(dm, &cs));
  PetscCall(VecGetArrayRead(coords, &X));
  for (PetscInt v = vStart; v < vEnd; ++v) {
    PetscInt off, goff, coff;
    PetscCall(PetscSectionGetOffset(ls, v, &off));
    PetscCall(PetscSectionGetOffset(gs, v, &goff));
    PetscCall(PetscSectionGetOffset(cs, v, &coff));
    if (goff < 0) goff = -(goff + 1);
    node_offset_[v - vStart] = off;
    PetscInt next = goff;
    for (int c = 0; c < dim_; ++c) {
      const PetscInt value = constraint_[v - vStart][c];
      reference_[off + c] = PetscRealPart(X[coff + c]);
      if (value <= 0) {
        dof_global_[off + c] = next++;
        continue;
      }
      const auto kind = static_cast<mesh::Constraint>(value);
      dof_drive_[off + c] = kind == mesh::Constraint::driven_plus ? 1.0 : kind == mesh::Constraint::driven_minus ? -1.0 : 0.0;
      prescribed_.push_back(off + c);
    }
  }
  PetscCall(VecRestoreArrayRead(coords, &X));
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
