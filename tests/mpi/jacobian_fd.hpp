#pragma once
// The assembled Jacobian of a problem against central differences of its assembled residual, in
// a smooth direction at a smooth state, and its column dR/du against the difference in u: the
// check of test_problem_jacobian.cpp (the sphere scene), shared with the refined film's
// (test_refined_film.cpp) and the second-order sphere's (test_q2_problem.cpp). Collective over
// comm; Catch2's REQUIRE on every call.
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

// The Jacobian at (x, u), its dR/du in column N, nb local rows (the last rank holds the u
// column's row), in the pattern the problem declares (an entry outside it is an error).
inline Mat assembled_jacobian(MPI_Comm comm, cgc::assembly::Problem* p, Vec x, double u, PetscInt N, PetscInt nb) {
  Mat pre, J;
  MatCreate(comm, &pre);
  MatSetType(pre, MATPREALLOCATOR);
  MatSetSizes(pre, nb, nb, N + 1, N + 1);
  MatSetUp(pre);
  REQUIRE(p->pattern(x, u, pre, N) == 0);
  MatAssemblyBegin(pre, MAT_FINAL_ASSEMBLY);
  MatAssemblyEnd(pre, MAT_FINAL_ASSEMBLY);
  MatCreate(comm, &J);
  MatSetType(J, MATAIJ);
  MatSetSizes(J, nb, nb, N + 1, N + 1);
  MatPreallocatorPreallocate(pre, PETSC_TRUE, J);
  MatDestroy(&pre);
  bool dom = false;
  REQUIRE(p->jacobian(x, u, J, N, &dom) == 0);
  REQUIRE(!dom);
  MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY);
  MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY);
  return J;
}

// J [v; 0], or J [0; 1] along_u (the column dR/du); its first n local entries are R's rows.
inline Vec jacobian_times(Mat J, Vec v, PetscInt n, PetscInt nb, PetscInt N, bool along_u) {
  Vec V, JV;
  MatCreateVecs(J, &V, &JV);
  if (along_u) {
    VecZeroEntries(V);
    VecSetValue(V, N, 1.0, INSERT_VALUES);
    VecAssemblyBegin(V);
    VecAssemblyEnd(V);
  } else {
    const PetscScalar* va;
    PetscScalar* Va;
    VecGetArrayRead(v, &va);
    VecGetArray(V, &Va);
    for (PetscInt i = 0; i < nb; ++i) Va[i] = i < n ? va[i] : 0.0;
    VecRestoreArray(V, &Va);
    VecRestoreArrayRead(v, &va);
  }
  MatMult(J, V, JV);
  VecDestroy(&V);
  return JV;
}

// max |Jd - (R(x + h d) - R(x - h d)) / 2h| / max |Jd| over the free dofs, d = w.v or (along_u)
// the step in u.
inline double difference_error(MPI_Comm comm, cgc::assembly::Problem* p, Vectors* w, double u, Vec Jd, PetscInt n, bool along_u) {
  // The step: truncation h^2 R''' ~ 1e-10 of R' for smooth fields of unit scale, roundoff
  // eps |R| / h ~ 1e-10 |R| with |R| of order |J v|.
  const double h = 1e-5;
  Vec xs;
  VecDuplicate(w->x, &xs);
  bool dom = false;
  VecWAXPY(xs, along_u ? 0.0 : h, w->v, w->x);
  REQUIRE(p->residual(xs, along_u ? u + h : u, w->rp, &dom) == 0);
  VecWAXPY(xs, along_u ? 0.0 : -h, w->v, w->x);
  REQUIRE(p->residual(xs, along_u ? u - h : u, w->rm, &dom) == 0);
  REQUIRE(!dom);
  VecDestroy(&xs);
  const PetscScalar *a, *b, *c;
  VecGetArrayRead(w->rp, &a);
  VecGetArrayRead(w->rm, &b);
  VecGetArrayRead(Jd, &c);
  double err = 0, scale = 0;
  for (PetscInt i = 0; i < n; ++i) {
    err = std::max(err, std::abs(c[i] - (a[i] - b[i]) / (2 * h)));
    scale = std::max(scale, std::abs(c[i]));
  }
  VecRestoreArrayRead(Jd, &c);
  VecRestoreArrayRead(w->rm, &b);
  VecRestoreArrayRead(w->rp, &a);
  double local[2] = {err, scale}, all[2];
  MPI_Allreduce(local, all, 2, MPI_DOUBLE, MPI_MAX, comm);
  return all[0] / all[1];
}

// The relative error of J v against the central difference of R along v at the smooth state,
// and of the column dR/du against the difference in u.
inline std::pair<double, double> jacobian_error(MPI_Comm comm, cgc::assembly::Problem* p, double u, const SmoothField& f) {
  Vectors w;
  smooth_fields(*p, u, f, &w);
  PetscInt n, N;
  PetscMPIInt rank, size;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  VecGetLocalSize(w.x, &n);
  VecGetSize(w.x, &N);
  const PetscInt nb = n + (rank == size - 1 ? 1 : 0);
  Mat J = assembled_jacobian(comm, p, w.x, u, N, nb);
  VecDuplicate(w.x, &w.rp);
  VecDuplicate(w.x, &w.rm);
  double err[2];
  for (bool along_u : {false, true}) {
    Vec Jd = jacobian_times(J, w.v, n, nb, N, along_u);
    err[along_u ? 1 : 0] = difference_error(comm, p, &w, u, Jd, n, along_u);
    VecDestroy(&Jd);
  }
  MatDestroy(&J);
  return {err[0], err[1]};
}

// |R(x, u)| and P at the smooth state of smooth_fields (the same whatever the partition).
inline std::pair<double, double> residual_and_load(cgc::assembly::Problem& p, double u, const SmoothField& f) {
  Vectors w;
  smooth_fields(p, u, f, &w);
  VecDuplicate(w.x, &w.rp);
  bool dom = false;
  REQUIRE(p.residual(w.x, u, w.rp, &dom) == 0);
  REQUIRE(!dom);
  PetscReal norm;
  VecNorm(w.rp, NORM_2, &norm);
  cgc::assembly::Observation obs;
  REQUIRE(p.observe(w.x, u, &obs) == 0);
  return {norm, obs.P};
}

}  // namespace cgc_test
