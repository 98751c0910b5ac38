#include "cgc/path/layout.hpp"

namespace cgc::path {

PetscErrorCode BorderedLayout::around(MPI_Comm comm, Vec x, BorderedLayout* layout) {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  layout->comm = comm;
  PetscCallMPI(MPI_Comm_rank(layout->comm, &layout->rank));
  PetscCallMPI(MPI_Comm_size(layout->comm, &size));
  layout->last = size - 1;
  PetscCall(VecGetLocalSize(x, &layout->n_local));
  PetscCall(VecGetSize(x, &layout->N));
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedLayout::create(OwnedVec* X) const {
  PetscFunctionBeginUser;
  PetscCall(VecCreateMPI(comm, n_local + (holds_u() ? 1 : 0), N + 1, X->address()));
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedLayout::create_x_view(OwnedVec* view) const {
  PetscFunctionBeginUser;
  PetscCall(VecCreateMPIWithArray(comm, 1, n_local, N, nullptr, view->address()));
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedLayout::get_u(Vec X, double* u) const {
  PetscFunctionBeginUser;
  double value = 0;
  if (holds_u()) {
    const PetscScalar* x;
    PetscCall(VecGetArrayRead(X, &x));
    value = PetscRealPart(x[n_local]);
    PetscCall(VecRestoreArrayRead(X, &x));
  }
  PetscCallMPI(MPI_Bcast(&value, 1, MPI_DOUBLE, last, comm));
  *u = value;
  PetscFunctionReturn(0);
}

// Every rank gets and restores the array, though only the last one holds u: restoring it
// discards the vector's cached norms on each rank, which a VecNorm after it would otherwise
// return on the other ranks without joining the last one's reduction (a VecCopy carries the
// cached norms over).
PetscErrorCode BorderedLayout::set_u(Vec X, double u) const {
  PetscScalar* x;
  PetscFunctionBeginUser;
  PetscCall(VecGetArray(X, &x));
  if (holds_u()) x[n_local] = u;
  PetscCall(VecRestoreArray(X, &x));
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedLayout::component(Vec X, PetscInt i, double* value) const {
  PetscInt lo, hi;
  double mine = 0;
  PetscFunctionBeginUser;
  PetscCall(VecGetOwnershipRange(X, &lo, &hi));
  if (i >= lo && i < hi) {
    const PetscScalar* x;
    PetscCall(VecGetArrayRead(X, &x));
    mine = PetscRealPart(x[i - lo]);
    PetscCall(VecRestoreArrayRead(X, &x));
  }
  PetscCallMPI(MPI_Allreduce(&mine, value, 1, MPI_DOUBLE, MPI_SUM, comm));
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedLayout::split(Vec X, std::vector<double>* x, double* u) const {
  const PetscScalar* a;
  PetscFunctionBeginUser;
  PetscCall(VecGetArrayRead(X, &a));
  x->resize(n_local);
  for (PetscInt i = 0; i < n_local; ++i) (*x)[i] = PetscRealPart(a[i]);
  PetscCall(VecRestoreArrayRead(X, &a));
  PetscCall(get_u(X, u));
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedLayout::join(const std::vector<double>& x, double u, Vec X) const {
  PetscScalar* a;
  PetscFunctionBeginUser;
  PetscCall(VecGetArray(X, &a));
  for (PetscInt i = 0; i < n_local; ++i) a[i] = x[i];
  if (holds_u()) a[n_local] = u;
  PetscCall(VecRestoreArray(X, &a));
  PetscFunctionReturn(0);
}

}  // namespace cgc::path
