// The indent segment's far sides (-far_side): on a narrow round film under the cone, the rim
// moves as its condition says, and the film is in equilibrium with the supports: the reactions
// at the substrate and at the rim, taken from the element forces at the solved state, carry the
// indenter's force P.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "cgc/element/q1p0.hpp"
#include "cgc/scene/indent_scene.hpp"

namespace {

using cgc::scene::FarSide;

// The supports' forces on the film at the solved state, summed by where they act (E r0^2).
struct Reactions {
  double substrate_z = 0, rim_z = 0, rim_r = 0;
  double free_residual = 0;  // sum of |f_int + f_c| over the free dofs: what equilibrium leaves
  // On the rim above the substrate: max |u_r|, max |u_z - u|, max (u_z - u) (how far it rises
  // against the substrate).
  double rim_u_r = 0, rim_slip = 0, rim_rise = -1e300;
  int rim_nodes = 0;
};

// Per local dof of the (serial) problem the residual f_int + f_c with the constrained dofs kept:
// there it is the force the support exerts on the film.
std::vector<double> nodal_residual(cgc::assembly::Problem& problem, Vec x, double u, const PetscScalar* xl) {
  const cgc::assembly::DofMap& dofs = problem.dofs();
  std::vector<double> r, area;
  REQUIRE(problem.contact_loads(x, u, &r, &area) == 0);
  const cgc::model::NeoHookean& mat = problem.spec().materials[0];
  for (const cgc::mesh::PlexCell& cell : problem.cells()) {
    cgc::assembly::ElementDofs<2, 4> e;
    dofs.element<2, 4>({cell.nodes[0], cell.nodes[1], cell.nodes[2], cell.nodes[3]}, xl, &e);
    double energy;
    cgc::element::AxisymVector f;
    REQUIRE(cgc::element::axisym_q1p0(mat, problem.spec().kinematics, e.X, e.x, energy, f) == cgc::element::ElementStatus::ok);
    for (int k = 0; k < 8; ++k) r[e.dof[k]] += f(k);
  }
  return r;
}

// The reactions at the last state of `problem`'s path (state [x; u]), the rim at r = W.
Reactions reactions(cgc::assembly::Problem& problem, Vec state, double u, double W, double R0) {
  const cgc::assembly::DofMap& dofs = problem.dofs();
  PetscInt n;
  const PetscScalar* a;
  Vec x;
  REQUIRE(VecGetLocalSize(problem.template_vector(), &n) == 0);
  REQUIRE(VecGetArrayRead(state, &a) == 0);
  REQUIRE(VecCreateSeqWithArray(PETSC_COMM_SELF, 1, n, a, &x) == 0);  // the x part of [x; u]
  cgc::OwnedVec local;
  REQUIRE(DMCreateLocalVector(problem.dm(), local.address()) == 0);
  REQUIRE(problem.local_displacement(x, u, local) == 0);
  const PetscScalar* xl;
  REQUIRE(VecGetArrayRead(local, &xl) == 0);
  const std::vector<double> r = nodal_residual(problem, x, u, xl);
  Reactions s;
  const double tol = 1e-9 * R0;
  for (PetscInt v = 0; v < dofs.num_vertices(); ++v) {
    const PetscInt d = dofs.offset(v);  // (r, z) at d, d + 1
    const bool substrate = dofs.reference(d + 1) < -R0 + tol, rim = dofs.reference(d) > W - tol;
    for (int c = 0; c < 2; ++c)
      if (dofs.global(d + c) >= 0) s.free_residual += std::abs(r[d + c]);
    if (substrate && dofs.global(d + 1) < 0) s.substrate_z += r[d + 1];
    if (substrate || !rim) continue;
    ++s.rim_nodes;
    if (dofs.global(d + 1) < 0) s.rim_z += r[d + 1];
    if (dofs.global(d) < 0) s.rim_r += r[d];
    s.rim_u_r = std::max(s.rim_u_r, std::abs(xl[d]));
    s.rim_slip = std::max(s.rim_slip, std::abs(xl[d + 1] - u));
    s.rim_rise = std::max(s.rim_rise, xl[d + 1] - u);
  }
  REQUIRE(VecRestoreArrayRead(local, &xl) == 0);
  REQUIRE(VecDestroy(&x) == 0);
  REQUIRE(VecRestoreArrayRead(state, &a) == 0);
  return s;
}

}  // namespace

TEST_CASE("coarse cone: the far side holds as chosen and the supports carry the indenter's force") {
  const FarSide side = GENERATE(FarSide::free, FarSide::roller, FarSide::clamped);
  CAPTURE(cgc::scene::far_side_name(side));
  // A round film 1.5 R0 wide (8 elements along R0, quadrature 7 resolves r0 there), so that the
  // rim feels the indent, loaded for 25 states (into contact, to u ~ 0.19 R0), serial on each
  // rank (the reactions are sums over every element).
  cgc::scene::IndentSceneOptions o;
  o.indenter = cgc::scene::IndentSceneOptions::Indenter::cone;
  o.mesh.elements_per_R0 = 8;
  o.quadrature = 7;
  o.mesh.width = 1.5;
  o.mesh.fine_extent = 0.5;
  o.mesh.far_side = side;
  o.path.max_steps = 25;
  o.path.progress = false;
  o.validate();
  std::unique_ptr<cgc::assembly::Problem> problem;
  REQUIRE(cgc::scene::make_indent_problem(PETSC_COMM_SELF, o, &problem) == 0);
  cgc::path::PathFollower path(*problem, cgc::scene::indent_path_options(o));
  REQUIRE(path.setup() == 0);
  REQUIRE(path.run([](const cgc::path::PathPoint&) { return PetscErrorCode(0); },
                   [](const cgc::path::RecordTarget&, const cgc::path::PathPoint&, Vec) { return PetscErrorCode(0); }) == 0);
  const cgc::path::PathPoint& last = path.path().back();
  const double R0 = o.R0();
  REQUIRE(last.u > o.gap * R0 + 1.0);  // in contact
  REQUIRE(last.P > 0);
  const Reactions s = reactions(*problem, path.state(), last.u, o.mesh.width * R0, R0);
  CAPTURE(last.u, last.P, s.substrate_z, s.rim_z, s.rim_r, s.free_residual, s.rim_u_r, s.rim_slip, s.rim_rise);
  REQUIRE(s.rim_nodes == o.mesh.elements_per_R0);  // the rim above the substrate, up to the surface
  // Equilibrium at the free dofs to the path's Newton tolerance (the scene's correctors' absolute
  // 1e-5 on the residual norm, PathOptions::corrector_atol, against P ~ 40 E r0^2 here).
  CHECK(s.free_residual < 1e-6 * last.P);
  // The film's balance in z: the internal forces of every element sum to zero along the axis (a
  // rigid translation stores no energy), so the supports' z forces equal the indenter's push
  // (P = -(contact force on the film) . e_z) up to what the free dofs leave unbalanced, plus the
  // roundoff of sums of element forces of order P (1e-12 P).
  CHECK(std::abs(s.substrate_z + s.rim_z - last.P) <= s.free_residual + 1e-12 * last.P);
  // Displacements on the rim: roundoff is 1e-16 R0, so "moves" is asserted at 1e-9 R0. The
  // nearly incompressible film squeezed from under the tip goes out (a free rim bulges out) and,
  // held from going out, up; held from that too, it pushes on its supports (their forces on the
  // film are opposite).
  const double moves = 1e-9 * R0;
  switch (side) {
    case FarSide::free:  // the rim moves both ways, and only the substrate holds the film
      CHECK(s.rim_u_r > moves);
      CHECK(s.rim_slip > moves);
      CHECK(s.rim_z == 0);
      CHECK(s.rim_r == 0);
      break;
    case FarSide::roller:  // held normal to itself (pushed in), sliding up along the wall
      CHECK(s.rim_u_r == 0);
      CHECK(s.rim_rise > moves);
      CHECK(s.rim_z == 0);
      CHECK(s.rim_r < 0);
      break;
    case FarSide::clamped:  // moves with the substrate: pushed in and held down
      CHECK(s.rim_u_r == 0);
      CHECK(s.rim_slip == 0);
      CHECK(s.rim_r < 0);
      CHECK(s.rim_z < 0);
      break;
  }
}
