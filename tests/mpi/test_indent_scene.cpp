// The indent scene's 3D mesh solves on 1 and 2 ranks with the same result.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "cgc/indent_scene.hpp"

namespace {

// A very coarse quarter film (4 elements through the thickness), weak adhesion, 25 states of
// loading: enough to be in contact (the tip reaches the film at u = gap = 1.5 r0).
std::vector<cgc::PathPoint> indent(MPI_Comm comm) {
  cgc::IndentSceneOptions o;
  o.mesh.elements_per_R0 = 4;
  o.quadrature = 13;
  o.path.max_steps = 25;
  o.path.progress = false;
  o.mesh.R0 = o.R0();
  o.validate();
  std::unique_ptr<cgc::Problem> owner;
  REQUIRE(cgc::make_problem(comm, cgc::indent_mesh(o), cgc::Partitioner::metis, cgc::indent_problem_spec(o), &owner) == 0);
  cgc::Problem& problem = *owner;
  cgc::PathFollower path(problem, cgc::indent_path_options(o));
  REQUIRE(path.setup() == 0);
  REQUIRE(path.run([](const cgc::PathPoint&) { return PetscErrorCode(0); },
                   [](const cgc::RecordTarget&, const cgc::PathPoint&, Vec) { return PetscErrorCode(0); }) == 0);
  return path.path();
}

}  // namespace

TEST_CASE("coarse indent: the 3D film solves into contact, 2 ranks equal 1 rank") {
  PetscMPIInt rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  std::vector<double> serial;
  int n = 0;
  if (rank == 0) {
    for (const auto& p : indent(PETSC_COMM_SELF)) serial.insert(serial.end(), {p.u, p.P});
    n = static_cast<int>(serial.size() / 2);
  }
  MPI_Bcast(&n, 1, MPI_INT, 0, PETSC_COMM_WORLD);
  serial.resize(2 * n);
  MPI_Bcast(serial.data(), 2 * n, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
  const auto pts = indent(PETSC_COMM_WORLD);
  REQUIRE(static_cast<int>(pts.size()) == n);
  REQUIRE(n == 25);
  // The path reached contact: the load turns compressive once the tip meets the film.
  CHECK(pts.back().u > 1.5);
  CHECK(pts.back().P > 0);
  // Weak adhesion (gamma_W = 1000): no attraction before contact beyond a tiny fraction of the
  // final load.
  for (const auto& p : pts)
    if (p.u < 1.0) CHECK(p.P > -1e-3 * pts.back().P);
  // Partition-independent to roundoff (see the sphere scene's test for the margin).
  double Pmax = 0;
  for (int i = 0; i < n; ++i) Pmax = std::max(Pmax, std::abs(serial[2 * i + 1]));
  for (int i = 0; i < n; ++i) {
    CAPTURE(i);
    CHECK(std::abs(pts[i].u - serial[2 * i]) < 1e-8);
    CHECK(std::abs(pts[i].P - serial[2 * i + 1]) < 1e-8 * Pmax);
  }
}
