// The two-body sphere scene with the current densities (the contact term's coupling to both
// bodies' cells through J_k and J_l, gathered across ranks): the assembled Jacobian against
// central differences of the assembled residual, SF and BF, on 1 and 2 ranks, for either
// projection onto the neighbour (the closest point, the normal field with its stencil and J_l's
// three cells); and the residual and load of 2 ranks against those of 1.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <tuple>
#include <vector>

#include "cgc/assembly/problem.hpp"
#include "cgc/scene/sphere_scene.hpp"
#include "jacobian_fd.hpp"

namespace {

using cgc_test::SmoothField;

// Stretches the surfaces by a few per cent (J != 1 on both sides).
const SmoothField sphere_field{0.4, {0.09, 0, 0.05}, {0.13, 0, -0.07}};

cgc::scene::SphereSceneOptions two_bodies(cgc::assembly::Formulation f, cgc::assembly::Densities d,
                                          cgc::element::NeighbourProjection projection) {
  cgc::scene::SphereSceneOptions o;
  o.mesh.h = 1.0;
  o.mesh.fine_extent = 0.3;
  o.mesh.growth = 1.4;
  o.quadrature = 4;
  o.formulation = f;
  o.densities = d;
  o.projection = projection;
  o.cutoff = 6.0;
  o.mesh.R = o.R();
  o.validate();
  return o;
}

// |R(x, u)| and P at the smooth state of smooth_fields, on a problem made on comm.
std::pair<double, double> residual_and_load(MPI_Comm comm, const cgc::scene::SphereSceneOptions& o, double u) {
  std::unique_ptr<cgc::assembly::Problem> p;
  REQUIRE(cgc::scene::make_sphere_problem(comm, o, &p) == 0);
  return cgc_test::residual_and_load(*p, u, sphere_field);
}

}  // namespace

TEST_CASE("two deformable bodies with the current densities: 2 ranks assemble what 1 rank does") {
  PetscMPIInt rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (size == 1) return;  // run under mpirun -n 2: rank 0 alone is the 1-rank reference
  using cgc::assembly::Formulation;
  using cgc::element::NeighbourProjection;
  for (Formulation f : {Formulation::SF, Formulation::BF})
  for (NeighbourProjection pr : {NeighbourProjection::closest_point, NeighbourProjection::normal_field}) {
    const auto o = two_bodies(f, cgc::assembly::Densities::current, pr);
    double serial[2] = {0, 0};
    if (rank == 0) std::tie(serial[0], serial[1]) = residual_and_load(PETSC_COMM_SELF, o, -0.8);
    MPI_Bcast(serial, 2, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
    const auto [norm, P] = residual_and_load(PETSC_COMM_WORLD, o, -0.8);
    CAPTURE(f == Formulation::SF ? "SF" : "BF", static_cast<int>(pr), norm, P, serial[0], serial[1]);
    // The same sums in another order: roundoff, ~1e-15 relative.
    CHECK(norm == Approx(serial[0]).epsilon(1e-12));
    CHECK(P == Approx(serial[1]).epsilon(1e-12));
    CHECK(P != 0.0);
  }
}

TEST_CASE("two deformable bodies with the current densities: the Jacobian is the residual's derivative") {
  using cgc::assembly::Densities;
  using cgc::assembly::Formulation;
  using cgc::element::NeighbourProjection;
  for (Formulation f : {Formulation::SF, Formulation::BF})
  for (NeighbourProjection pr : {NeighbourProjection::closest_point, NeighbourProjection::normal_field}) {
    // At u = -0.8 r0 the poles are 0.8 r0 apart, in the law's tensile range, the field adds a
    // few 0.1 r0: the contact term is active over a wide zone of both surfaces.
    std::unique_ptr<cgc::assembly::Problem> p;
    REQUIRE(cgc::scene::make_sphere_problem(PETSC_COMM_WORLD, two_bodies(f, Densities::current, pr), &p) == 0);
    const auto [ex, eu] = cgc_test::jacobian_error(PETSC_COMM_WORLD, p.get(), -0.8, sphere_field);
    CAPTURE(f == Formulation::SF ? "SF" : "BF", static_cast<int>(pr), ex, eu);
    // The FD step's error (above): measured 5e-9 (the bulk's rows). Dropping the density terms
    // of the face's own cell (SF) or of the neighbour's cells (SF, BF) leaves 3e-4 to 5e-4.
    CHECK(ex < 1e-6);
    CHECK(eu < 1e-6);
  }
}
