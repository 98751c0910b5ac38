#pragma once
// The vectors of the bordered system, X = [x; u]: the system's x in its own distribution, and
// the path parameter u appended on the last rank, at global index N.
#include <petscvec.h>

#include <vector>

#include "cgc/core/owned.hpp"

namespace cgc::path {

struct BorderedLayout {
  MPI_Comm comm = MPI_COMM_NULL;
  PetscMPIInt rank = 0, last = 0;
  PetscInt n_local = 0, N = 0;  // x entries on this rank; global index of u

  // The layout around the system's x vectors (those of `x`, on comm); collective.
  static PetscErrorCode around(MPI_Comm comm, Vec x, BorderedLayout* layout);
  bool holds_u() const { return rank == last; }
  PetscErrorCode create(OwnedVec* X) const;
  // A vector of x's layout without an array of its own, to view the x part of an X.
  PetscErrorCode create_x_view(OwnedVec* view) const;
  // u of X, on every rank.
  PetscErrorCode get_u(Vec X, double* u) const;
  PetscErrorCode set_u(Vec X, double u) const;
  // Entry i of X, on every rank.
  PetscErrorCode component(Vec X, PetscInt i, double* value) const;
  // This rank's x entries of X and u (join: back).
  PetscErrorCode split(Vec X, std::vector<double>* x, double* u) const;
  PetscErrorCode join(const std::vector<double>& x, double u, Vec X) const;
};

}  // namespace cgc::path
