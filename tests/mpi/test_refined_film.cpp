// The locally refined film (scene/refined_mesh.hpp) downstream of the mesh generator: the dof
// map, kernels, contact faces, DMPlex and METIS partition take it as they take the uniform film,
// so 2 ranks trace the same path as 1 rank, for the 3D quarter film and the cone's section; and
// the assembled Jacobian is the residual's derivative across the transitions, contact active.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "cgc/scene/indent_scene.hpp"
#include "jacobian_fd.hpp"

namespace {

// A small refined film: segment R0 wide, a fine box of h = 1 r0 9 r0 wide and 3 layers deep
// (0.3 R0 and 0.04 R0 rounded to multiples of 3 cells), then one transition to 3 r0, laterally,
// in depth and in 3D in y (a second would not fit in the segment).
cgc::scene::IndentSceneOptions small_refined(bool cone) {
  cgc::scene::IndentSceneOptions o;
  o.indenter = cone ? cgc::scene::IndentSceneOptions::Indenter::cone : cgc::scene::IndentSceneOptions::Indenter::pyramid;
  o.mesh.elements_per_R0 = 2;
  o.mesh.width = 1;
  o.mesh.refine_h = 1;
  o.mesh.refine_radius = 0.3;
  o.mesh.refine_depth = 0.04;
  o.quadrature = 4;  // contact points 0.25 r0 apart on the fine faces
  o.path.max_steps = 12;  // into contact: the tip meets the film at u = gap = 1.5 r0 (state 8)
  o.path.progress = false;
  o.mesh.R0 = o.R0();
  return o;
}

PetscErrorCode no_point(const cgc::path::PathPoint&) { return 0; }
PetscErrorCode no_state(const cgc::path::RecordTarget&, const cgc::path::PathPoint&, Vec) { return 0; }

std::vector<cgc::path::PathPoint> trace(MPI_Comm comm, const cgc::scene::IndentSceneOptions& o) {
  o.validate();
  std::unique_ptr<cgc::assembly::Problem> problem;
  REQUIRE(cgc::scene::make_indent_problem(comm, o, &problem) == 0);
  cgc::path::PathFollower path(*problem, cgc::scene::indent_path_options(o));
  REQUIRE(path.setup() == 0);
  REQUIRE(path.run(no_point, no_state) == 0);
  return path.path();
}

}  // namespace

TEST_CASE("refined film: 2 ranks trace the same path as 1 rank in 3D and on the cone") {
  const bool cone = GENERATE(false, true);
  const cgc::scene::IndentSceneOptions o = small_refined(cone);
  PetscMPIInt rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (size == 1) return;  // run under mpirun -n 2: rank 0 alone is the 1-rank reference
  std::vector<double> serial;  // u, P of every state of the 1-rank run, on every rank
  int n = 0;
  if (rank == 0) {
    for (const auto& p : trace(PETSC_COMM_SELF, o)) serial.insert(serial.end(), {p.u, p.P});
    n = static_cast<int>(serial.size() / 2);
  }
  MPI_Bcast(&n, 1, MPI_INT, 0, PETSC_COMM_WORLD);
  serial.resize(2 * n);
  MPI_Bcast(serial.data(), 2 * n, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
  const std::vector<cgc::path::PathPoint> pts = trace(PETSC_COMM_WORLD, o);
  CAPTURE(cone);
  REQUIRE(static_cast<int>(pts.size()) == n);
  REQUIRE(n == 12);
  CHECK(pts.back().u > 1.5);  // in contact: the load compressive
  CHECK(pts.back().P > 0);
  double Pmax = 0, du = 0, dP = 0;
  for (int i = 0; i < n; ++i) Pmax = std::max(Pmax, std::abs(serial[2 * i + 1]));
  for (int i = 0; i < n; ++i) {
    du = std::max(du, std::abs(pts[i].u - serial[2 * i]));
    dP = std::max(dP, std::abs(pts[i].P - serial[2 * i + 1]));
  }
  CAPTURE(du, dP, Pmax);
  // The partition changes only the order of the sums (assembly, factorisation); on this weak
  // adhesion path Newton takes the same steps on both, so the states agree to that roundoff
  // (measured 1.5e-14 r0 in u, 7e-15 of the largest load in P, both films). 1e-8 is the issue's
  // bound and that of the uniform film's test (test_indent_scene.cpp); a transition's face or
  // node missed by the partition or the ghosts would show at 1e-3 and more.
  CHECK(du < 1e-8);
  CHECK(dP < 1e-8 * Pmax);
}

TEST_CASE("refined film: the Jacobian is the residual's derivative across the transitions, contact active") {
  const bool cone = GENERATE(false, true);
  cgc::scene::IndentSceneOptions o;
  o.indenter = cone ? cgc::scene::IndentSceneOptions::Indenter::cone : cgc::scene::IndentSceneOptions::Indenter::pyramid;
  o.numbers.gamma_W = 10;
  o.mesh.elements_per_R0 = 2;
  o.mesh.width = 1;
  // A fine box 3 r0 wide and deep (h = 1 r0), its transitions (and in 3D the y chord) at 3 to
  // 7 r0 from the axis: under the tip 1 r0 above the film (u = gap - 1 r0) the law acts on them
  // at gaps of 2 to 4 r0 (traction ~ 1/gap^3 of its range: 1 to 10 % of the tip's).
  o.mesh.refine_h = 1;
  o.mesh.refine_radius = 0.12;
  o.mesh.refine_depth = 0.04;
  o.quadrature = 4;
  o.mesh.R0 = o.R0();
  o.validate();
  const double u = o.gap * o.R0() - 1;
  std::unique_ptr<cgc::assembly::Problem> p;
  REQUIRE(cgc::scene::make_indent_problem(PETSC_COMM_WORLD, o, &p) == 0);
  // The field moves the surface by up to 0.2 r0 (gaps 0.8 to 1.2 r0 at the tip) and strains the
  // film by ~2 %, varying in x, y and z.
  const cgc_test::SmoothField field{0.2, {0.11, 0.08, 0.06}, {0.13, -0.09, 0.07}};
  const auto [ex, eu] = cgc_test::jacobian_error(PETSC_COMM_WORLD, p.get(), u, field);
  CAPTURE(cone, ex, eu);
  // The FD step's error (jacobian_fd.hpp: h = 1e-5, truncation and roundoff ~1e-10 relative),
  // as in the sphere scene's test; a template's node or face wired to the wrong cell, or a
  // contact face's Jacobian missing a transition cell's dofs, shows at 1e-3 and more.
  CHECK(ex < 1e-6);
  CHECK(eu < 1e-6);
}
