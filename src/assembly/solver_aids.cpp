#include "cgc/assembly/solver_aids.hpp"

namespace cgc::assembly {

namespace {

// Rigid mode m of the reference positions at every local dof (0 .. dim-1 translations, then
// rotations: about z in 2D, about the axes in 3D).
void rigid_mode(const DofMap& dofs, int m, PetscScalar* vl) {
  const int dim = dofs.dim();
  for (PetscInt v = 0; v < dofs.num_nodes(); ++v) {
    const PetscInt off = dofs.offset(v);
    if (off < 0) continue;
    if (m < dim) {
      vl[off + m] = 1.0;
    } else if (dim == 2) {
      vl[off] = -dofs.reference(off + 1), vl[off + 1] = dofs.reference(off);
    } else {  // rotation about axis m - 3: e_a x X
      const int a = m - 3, b = (a + 1) % 3, c = (a + 2) % 3;
      vl[off + b] = -dofs.reference(off + c), vl[off + c] = dofs.reference(off + b);
    }
  }
}

}  // namespace

PetscErrorCode contact_metric_weights(DM dm, const DofMap& dofs, const std::vector<PetscInt>& vertices, Vec w) {
  LocalVec local(dm);
  PetscScalar* wl;
  PetscInt n;
  double count = 0, total;
  PetscFunctionBeginUser;
  PetscCall(local.get());
  PetscCall(VecZeroEntries(local));
  PetscCall(VecGetArray(local, &wl));
  for (PetscInt v : vertices)
    for (int c = 0; c < dofs.dim(); ++c) wl[dofs.offset(v) + c] = 1.0;
  PetscCall(VecRestoreArray(local, &wl));
  PetscCall(VecZeroEntries(w));
  PetscCall(DMLocalToGlobal(dm, local, ADD_VALUES, w));
  PetscCall(VecGetLocalSize(w, &n));
  PetscCall(VecGetArray(w, &wl));
  for (PetscInt i = 0; i < n; ++i) {
    wl[i] = PetscRealPart(wl[i]) > 0 ? 1.0 : 0.0;
    count += PetscRealPart(wl[i]);
  }
  PetscCall(VecRestoreArray(w, &wl));
  PetscCallMPI(MPI_Allreduce(&count, &total, 1, MPI_DOUBLE, MPI_SUM, PetscObjectComm((PetscObject)dm)));
  PetscCheck(total > 0, PetscObjectComm((PetscObject)dm), PETSC_ERR_ARG_WRONG, "no contact surface dofs for the path metric");
  PetscCall(VecScale(w, 1.0 / total));
  PetscFunctionReturn(0);
}

PetscErrorCode rigid_body_modes(DM dm, const DofMap& dofs, MatNullSpace* space) {
  const int nmodes = dofs.dim() == 2 ? 3 : 6;
  std::vector<OwnedVec> modes(nmodes);
  std::vector<Vec> handles(nmodes);
  LocalVec local(dm);
  PetscFunctionBeginUser;
  PetscCall(local.get());
  for (int m = 0; m < nmodes; ++m) {
    PetscScalar* vl;
    PetscCall(VecDuplicate(dofs.template_vector(), modes[m].address()));
    handles[m] = modes[m];
    PetscCall(VecZeroEntries(local));
    PetscCall(VecGetArray(local, &vl));
    rigid_mode(dofs, m, vl);
    PetscCall(VecRestoreArray(local, &vl));
    PetscCall(DMLocalToGlobal(dm, local, INSERT_VALUES, modes[m]));
    // Gram-Schmidt, twice for the rotations that are nearly translations far from the origin.
    for (int pass = 0; pass < 2; ++pass)
      for (int k = 0; k < m; ++k) {
        PetscScalar d;
        PetscCall(VecDot(modes[m], modes[k], &d));
        PetscCall(VecAXPY(modes[m], -d, modes[k]));
      }
    PetscReal norm;
    PetscCall(VecNormalize(modes[m], &norm));
    PetscCheck(norm > 0, PetscObjectComm((PetscObject)dm), PETSC_ERR_PLIB, "near-nullspace mode %d vanishes on the free dofs", m);
  }
  PetscCall(MatNullSpaceCreate(PetscObjectComm((PetscObject)dm), PETSC_FALSE, nmodes, handles.data(), space));
  for (OwnedVec& v : modes) PetscCall(v.destroy());
  PetscFunctionReturn(0);
}

}  // namespace cgc::assembly
