// The two-body sphere scene with the current densities (the contact term's coupling to both
// bodies' cells through J_k and J_l, gathered across ranks): the assembled Jacobian against
// central differences of the assembled residual, SF and BF, on 1 and 2 ranks; and the residual
// and load of 2 ranks against those of 1.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <tuple>
#include <vector>

#include "cgc/assembly/problem.hpp"
#include "cgc/scene/sphere_scene.hpp"

namespace {

cgc::scene::SphereSceneOptions two_bodies(cgc::assembly::Formulation f, cgc::assembly::Densities d) {
  cgc::scene::SphereSceneOptions o;
  o.mesh.h = 1.0;
  o.mesh.fine_extent = 0.3;
  o.mesh.growth = 1.4;
  o.quadrature = 4;
  o.formulation = f;
  o.densities = d;
  o.cutoff = 6.0;
  o.mesh.R = o.R();
  o.validate();
  return o;
}

struct Vectors {
  Vec x = nullptr, v = nullptr, rp = nullptr, rm = nullptr, Jv = nullptr;
  ~Vectors() {
    for (Vec* w : {&x, &v, &rp, &rm, &Jv}) VecDestroy(w);
  }
};

// x: the rigid guess at u plus a smooth field that stretches the surfaces by a few per cent
// (J != 1 on both sides); v: another smooth field, the direction of the derivative.
void smooth_fields(cgc::assembly::Problem& p, double u, Vectors* w) {
  VecDuplicate(p.template_vector(), &w->x);
  VecDuplicate(w->x, &w->v);
  p.initial_guess(u, w->x);
  const std::vector<double> key = p.dof_positions();  // (X, Y, Z, component) per local dof
  PetscScalar *x, *v;
  VecGetArray(w->x, &x);
  VecGetArray(w->v, &v);
  for (size_t i = 0; 4 * i < key.size(); ++i) {
    const double X = key[4 * i], Z = key[4 * i + 2], c = key[4 * i + 3];
    x[i] += 0.4 * std::sin(0.09 * X + 0.05 * Z + c);
    v[i] = std::cos(0.13 * X - 0.07 * Z + 2 * c);
  }
  VecRestoreArray(w->x, &x);
  VecRestoreArray(w->v, &v);
}

// max |J v - (R(x + h v) - R(x - h v)) / 2h| / max |J v| over the free dofs, and the same for the
// column dR/du against the central difference in u.
std::pair<double, double> jacobian_error(MPI_Comm comm, const cgc::scene::SphereSceneOptions& o, double u) {
  std::unique_ptr<cgc::assembly::Problem> p;
  REQUIRE(cgc::scene::make_sphere_problem(comm, o, &p) == 0);
  Vectors w;
  smooth_fields(*p, u, &w);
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

// |R(x, u)| and P at the smooth state of smooth_fields (the same whatever the partition).
std::pair<double, double> residual_and_load(MPI_Comm comm, const cgc::scene::SphereSceneOptions& o, double u) {
  std::unique_ptr<cgc::assembly::Problem> p;
  REQUIRE(cgc::scene::make_sphere_problem(comm, o, &p) == 0);
  Vectors w;
  smooth_fields(*p, u, &w);
  VecDuplicate(w.x, &w.rp);
  bool dom = false;
  REQUIRE(p->residual(w.x, u, w.rp, &dom) == 0);
  REQUIRE(!dom);
  PetscReal norm;
  VecNorm(w.rp, NORM_2, &norm);
  cgc::assembly::Observation obs;
  REQUIRE(p->observe(w.x, u, &obs) == 0);
  return {norm, obs.P};
}

}  // namespace

TEST_CASE("two deformable bodies with the current densities: 2 ranks assemble what 1 rank does") {
  PetscMPIInt rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (size == 1) return;  // run under mpirun -n 2: rank 0 alone is the 1-rank reference
  using cgc::assembly::Formulation;
  for (Formulation f : {Formulation::SF, Formulation::BF}) {
    const auto o = two_bodies(f, cgc::assembly::Densities::current);
    double serial[2] = {0, 0};
    if (rank == 0) std::tie(serial[0], serial[1]) = residual_and_load(PETSC_COMM_SELF, o, -0.8);
    MPI_Bcast(serial, 2, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
    const auto [norm, P] = residual_and_load(PETSC_COMM_WORLD, o, -0.8);
    CAPTURE(f == Formulation::SF ? "SF" : "BF", norm, P, serial[0], serial[1]);
    // The same sums in another order: roundoff, ~1e-15 relative.
    CHECK(norm == Approx(serial[0]).epsilon(1e-12));
    CHECK(P == Approx(serial[1]).epsilon(1e-12));
    CHECK(P != 0.0);
  }
}

TEST_CASE("two deformable bodies with the current densities: the Jacobian is the residual's derivative") {
  using cgc::assembly::Densities;
  using cgc::assembly::Formulation;
  for (Formulation f : {Formulation::SF, Formulation::BF}) {
    // At u = -0.8 r0 the poles are 0.8 r0 apart, in the law's tensile range, the field adds a
    // few 0.1 r0: the contact term is active over a wide zone of both surfaces.
    const auto [ex, eu] = jacobian_error(PETSC_COMM_WORLD, two_bodies(f, Densities::current), -0.8);
    CAPTURE(f == Formulation::SF ? "SF" : "BF", ex, eu);
    // The FD step's error (above): measured 5e-9 (the bulk's rows). Dropping the density terms
    // of the face's own cell (SF) or of the neighbour's cells (SF, BF) leaves 3e-4 to 5e-4.
    CHECK(ex < 1e-6);
    CHECK(eu < 1e-6);
  }
}
