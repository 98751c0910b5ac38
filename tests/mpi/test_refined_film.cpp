// The locally refined film (scene/refined_mesh.hpp) downstream of the mesh generator: the dof
// map, kernels, contact faces, DMPlex and METIS partition take it as they take the uniform film,
// so 2 ranks trace the same path as 1 rank, for the 3D quarter film and the cone's section; and
// the assembled Jacobian is the residual's derivative across the transitions, contact active.
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <tuple>
#include <utility>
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

namespace {

// The cone at gamma_W = 1000 loaded to u = 0.2 R0: P at the turn (a recorded state, exactly at
// u_max; states 24 to 26 on these films, the run stopped at 32) and the problem's dofs.
std::pair<double, double> cone_load_at_turn(int elements_per_R0, double refine_h, double radius = 1.5, double depth = 0.1) {
  cgc::scene::IndentSceneOptions o;
  o.indenter = cgc::scene::IndentSceneOptions::Indenter::cone;
  o.mesh.elements_per_R0 = elements_per_R0;
  o.mesh.refine_h = refine_h;
  o.mesh.refine_radius = radius;
  o.mesh.refine_depth = depth;
  o.u_max = 0.2;
  o.u_end = 0.05;
  o.path.progress = false;
  o.path.max_steps = 32;
  o.mesh.R0 = o.R0();
  o.validate();
  std::unique_ptr<cgc::assembly::Problem> problem;
  REQUIRE(cgc::scene::make_indent_problem(PETSC_COMM_SELF, o, &problem) == 0);
  const double dofs = static_cast<double>(problem->global_dofs());
  cgc::path::PathFollower path(*problem, cgc::scene::indent_path_options(o));
  REQUIRE(path.setup() == 0);
  REQUIRE(path.run(no_point, no_state) == 0);
  for (const auto& p : path.path())
    if (std::abs(p.u - o.u_max * o.R0()) < 1e-9 * o.R0()) return {p.P, dofs};
  FAIL("no state at the turn");
  return {0, 0};
}

}  // namespace

TEST_CASE("refined film: the cone's P(0.2 R0) at gamma_W = 1000 is the uniform fine film's, at 40 % of its dofs") {
  // Uniform films of h = 1 and 0.5 r0 (-mesh 25, 50) and a refined film with 0.5 r0 at the
  // surface in a box 1 R0 wide (the contact's radius at the turn is ~0.5 R0) and 0.3 R0 deep,
  // one level of 1.5 r0 beside and below it (under the -mesh 10 size 2.5 r0).
  // Each film on one rank (PETSC_COMM_SELF): what is compared is meshes, not partitions (the
  // first test case here), and 2D problems of ~10^4 dofs split over 2 ranks run slower; on 2
  // ranks the largest (0.5 r0) runs beside the other two.
  PetscMPIInt rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  const bool mine[3] = {rank == size - 1, rank == 0, rank == size - 1};
  double result[6] = {0, 0, 0, 0, 0, 0}, all[6];  // P and dofs of each film
  if (mine[0]) std::tie(result[0], result[1]) = cone_load_at_turn(25, 0);
  if (mine[1]) std::tie(result[2], result[3]) = cone_load_at_turn(50, 0);
  if (mine[2]) std::tie(result[4], result[5]) = cone_load_at_turn(10, 0.5, 1.0, 0.3);
  MPI_Allreduce(result, all, 6, MPI_DOUBLE, MPI_SUM, PETSC_COMM_WORLD);
  const double P1 = all[0], P05 = all[2], Pr = all[4];
  const long dofs1 = std::lround(all[1]), dofs05 = std::lround(all[3]), dofsr = std::lround(all[5]);
  CAPTURE(P1, P05, Pr, dofs1, dofs05, dofsr);
  // The uniform 0.5 r0 film's own discretisation error, from the uniform films: P converges
  // slowly here (2.5, 1, 0.5 r0: differences 5.6e-5 and 3.4e-5 E R0^2 at the turn, an observed
  // order ~0.3, the cone's tip), so its error |P05 - P_exact| ~ |P1 - P05| / (2^p - 1) is at
  // least |P1 - P05| for any order p <= 1. The refined film's P lies within that lower bound
  // (measured 2.3e-5 against 3.4e-5 E R0^2). P at the turn is decided in the depth: with the
  // default box 0.1 R0 deep the refined film is 4.9e-5 off, with 0.3 R0 and a 0.6 R0 radius
  // 3.5e-5 (bench/results/refinement.md).
  CHECK(std::abs(P1 - P05) > 0);
  CHECK(std::abs(Pr - P05) < std::abs(P1 - P05));
  // At 40 % of the dofs (measured 3243 against 8950).
  CHECK(5 * dofsr < 2 * dofs05);
}
