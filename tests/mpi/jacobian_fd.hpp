#pragma once
// The assembled Jacobian of a problem against central differences of its assembled residual, in
// a smooth direction at a smooth state, and its column dR/du against the difference in u: the
// check of test_problem_jacobian.cpp (the sphere scene), shared with the refined film's
// (test_refined_film.cpp). Collective over comm; Catch2's REQUIRE on every call.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "cgc/assembly/problem.hpp"

namespace cgc_test {

struct Vectors {
  Vec x = nullptr, v = nullptr, rp = nullptr, rm = nullptr, Jv = nullptr;
  ~Vectors() {
    for (Vec* w : {&x, &v, &rp, &rm, &Jv}) VecDestroy(w);
  }
};

// A smooth state and direction: x = the rigid guess at u + amplitude sin(k . X + c), v =
// cos(q . X + 2 c), X the dof's reference position, c its component.
struct SmoothField {
  double amplitude;
  std::array<double, 3> k, q;
};

inline void smooth_fields(cgc::assembly::Problem& p, double u, const SmoothField& f, Vectors* w) {
  VecDuplicate(p.template_vector(), &w->x);
  VecDuplicate(w->x, &w->v);
  p.initial_guess(u, w->x);
  const std::vector<double> key = p.dof_positions();  // (X, Y, Z, component) per local dof
  PetscScalar *x, *v;
  VecGetArray(w->x, &x);
  VecGetArray(w->v, &v);
  for (size_t i = 0; 4 * i < key.size(); ++i) {
    const double* X = &key[4 * i];
    const double c = key[4 * i + 3];
    x[i] += f.amplitude * std::sin(f.k[0] * X[0] + f.k[1] * X[1] + f.k[2] * X[2] + c);
    v[i] = std::cos(f.q[0] * X[0] + f.q[1] * X[1] + f.q[2] * X[2] + 2 * c);
  }
  VecRestoreArray(w->x, &x);
  VecRestoreArray(w->v, &v);
}

// max |J v - (R(x + h v) - R(x - h v)) / 2h| / max |J v| over the free dofs, and the same for the
// column dR/du against the central difference in u.
inline std::pair<double, double> jacobian_error(MPI_Comm comm, cgc::assembly::Problem* p, double u, const SmoothField& f) {
  Vectors w;
  smooth_fields(*p, u, f, &w);
  PetscInt n, N;
  PetscMPIInt rank, size;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  VecGetLocalSize(w.x, &n);
  VecGetSize(w.x, &N);
  const PetscInt nb = n + (rank == size - 1 ? 1 : 0);  // the last rank holds the u column's row
  Mat pre, J;
  MatCreate(comm, &pre);
  MatSetType(pre, MATPREALLOCATOR);
  MatSetSizes(pre, nb, nb, N + 1, N + 1);
  MatSetUp(pre);
  REQUIRE(p->pattern(w.x, u, pre, N) == 0);
  MatAssemblyBegin(pre, MAT_FINAL_ASSEMBLY);
  MatAssemblyEnd(pre, MAT_FINAL_ASSEMBLY);
  MatCreate(comm, &J);
  MatSetType(J, MATAIJ);
  MatSetSizes(J, nb, nb, N + 1, N + 1);
  MatPreallocatorPreallocate(pre, PETSC_TRUE, J);  // an entry outside the pattern is an error
  bool dom = false;
  REQUIRE(p->jacobian(w.x, u, J, N, &dom) == 0);
  REQUIRE(!dom);
  MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY);
  MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY);
  // J [v; 0] and J [0; 1] restricted to the first N rows.
  Vec V, JV, E, JE;
  MatCreateVecs(J, &V, &JV);
  VecDuplicate(V, &E);
  VecDuplicate(V, &JE);
  const PetscScalar* va;
  PetscScalar* Va;
  VecGetArrayRead(w.v, &va);
  VecGetArray(V, &Va);
  for (PetscInt i = 0; i < nb; ++i) Va[i] = i < n ? va[i] : 0.0;
  VecRestoreArray(V, &Va);
  VecRestoreArrayRead(w.v, &va);
  VecZeroEntries(E);
  VecSetValue(E, N, 1.0, INSERT_VALUES);
  VecAssemblyBegin(E);
  VecAssemblyEnd(E);
  MatMult(J, V, JV);
  MatMult(J, E, JE);
  // The step: truncation h^2 R''' ~ 1e-10 of R' for smooth fields of unit scale, roundoff
  // eps |R| / h ~ 1e-10 |R| with |R| of order |J v|.
  const double h = 1e-5;
  VecDuplicate(w.x, &w.rp);
  VecDuplicate(w.x, &w.rm);
  Vec xs;
  VecDuplicate(w.x, &xs);
  auto difference = [&](Vec J_column, bool along_u) {
    VecWAXPY(xs, along_u ? 0.0 : h, w.v, w.x);
    REQUIRE(p->residual(xs, along_u ? u + h : u, w.rp, &dom) == 0);
    VecWAXPY(xs, along_u ? 0.0 : -h, w.v, w.x);
    REQUIRE(p->residual(xs, along_u ? u - h : u, w.rm, &dom) == 0);
    REQUIRE(!dom);
    const PetscScalar *a, *b, *c;
    VecGetArrayRead(w.rp, &a);
    VecGetArrayRead(w.rm, &b);
    VecGetArrayRead(J_column, &c);
    double err = 0, scale = 0;
    for (PetscInt i = 0; i < n; ++i) {
      err = std::max(err, std::abs(c[i] - (a[i] - b[i]) / (2 * h)));
      scale = std::max(scale, std::abs(c[i]));
    }
    VecRestoreArrayRead(J_column, &c);
    VecRestoreArrayRead(w.rm, &b);
    VecRestoreArrayRead(w.rp, &a);
    double local[2] = {err, scale}, all[2];
    MPI_Allreduce(local, all, 2, MPI_DOUBLE, MPI_MAX, comm);
    return all[0] / all[1];
  };
  const double ex = difference(JV, false), eu = difference(JE, true);
  for (Vec* z : {&xs, &V, &JV, &E, &JE}) VecDestroy(z);
  MatDestroy(&J);
  MatDestroy(&pre);
  return {ex, eu};
}

}  // namespace cgc_test
