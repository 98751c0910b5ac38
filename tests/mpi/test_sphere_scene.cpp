// The sphere scene end to end on a coarse mesh: the traced path passes both instabilities with
// every state in equilibrium, and 1 rank equals 2 ranks.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "cgc/model/law.hpp"
#include "cgc/scene/halfspace_scene.hpp"
#include "cgc/scene/sphere_report.hpp"
#include "cgc/scene/sphere_scene.hpp"

namespace {

// The coarse CI variant: rigid flat, the linear theory, 1 r0 elements at the contact; the least
// load located between states (to 1e-3 r0 in u) rather than sampled by them.
cgc::scene::SphereSceneOptions coarse_scene(cgc::element::Kinematics kinematics = cgc::element::Kinematics::small) {
  cgc::scene::SphereSceneOptions o;
  o.rigid_flat = true;
  o.kinematics = kinematics;
  o.mesh.h = 1.0;
  o.mesh.fine_extent = 0.5;
  o.mesh.growth = 1.3;
  o.quadrature = 4;
  o.u_start = -5.0;
  o.path.u_start = o.path.u_stop = o.u_start;
  o.path.progress = false;
  o.path.minimum_du = 1e-3;
  // The path control before issue 19 (tangent predictor, SNES's own convergence test at 1e-8):
  // the baseline the tests of issue 19's control below compare against.
  o.path.prediction = cgc::path::PathOptions::Prediction::tangent;
  o.path.residual_floor = false;
  o.path.corrector_atol = 1e-8;
  o.mesh.R = o.R();
  o.validate();
  return o;
}

struct Traced {
  std::vector<cgc::path::PathPoint> path;
  std::vector<cgc::path::PathPoint> minima;  // located between the states (PathOptions::minimum_du)
  std::vector<cgc::path::Jump> jumps;
  std::vector<double> residual;  // equilibrium residual norm at every state
  std::vector<std::pair<cgc::path::RecordTarget, cgc::path::PathPoint>> recorded;
  bool completed = false;
  std::string diagnosis;  // why it stopped, when it did not complete
};

Traced trace(MPI_Comm comm, const cgc::scene::SphereSceneOptions& o) {
  Traced t;
  std::unique_ptr<cgc::assembly::Problem> owner;
  REQUIRE(cgc::assembly::make_problem(comm, cgc::scene::sphere_mesh(o), cgc::mesh::Partitioner::metis, cgc::scene::sphere_problem_spec(o), &owner) == 0);
  cgc::assembly::Problem& problem = *owner;
  cgc::path::PathFollower path(problem, cgc::scene::sphere_path_options(o, cgc::scene::sphere_maugis(o)));
  REQUIRE(path.setup() == 0);
  Vec x, r;
  VecDuplicate(problem.template_vector(), &r);
  PetscInt n;
  VecGetLocalSize(r, &n);
  auto on_point = [&](const cgc::path::PathPoint& p) {
    // Re-evaluate R(x, u) at the accepted state (the x part of the bordered state).
    const PetscScalar* a;
    bool dom = false;
    PetscReal norm;
    VecGetArrayRead(path.state(), &a);
    VecCreateMPIWithArray(comm, 1, n, PETSC_DECIDE, a, &x);
    problem.residual(x, p.u, r, &dom);
    VecNorm(r, NORM_2, &norm);
    VecDestroy(&x);
    VecRestoreArrayRead(path.state(), &a);
    t.residual.push_back(dom ? 1e300 : norm);
    return PetscErrorCode(0);
  };
  auto on_state = [&](const cgc::path::RecordTarget& target, const cgc::path::PathPoint& p, Vec) {
    t.recorded.emplace_back(target, p);
    return PetscErrorCode(0);
  };
  REQUIRE(path.run(on_point, on_state) == 0);
  VecDestroy(&r);
  t.path = path.path();
  t.minima = path.minima();
  t.jumps = path.jumps();
  t.completed = path.completed();
  t.diagnosis = path.diagnosis();
  return t;
}

// The coarse scene traced once on all ranks, for the test cases that only read it.
const Traced& coarse_traced() {
  static const Traced t = trace(PETSC_COMM_WORLD, coarse_scene());
  return t;
}

// Two traces' least loads, each located between states to minimum_du = 1e-3 r0 (within 2e-3 in
// u): P'' there is about 0.4 |P_c| per r0^2 (the states' sampling error of the first test), so
// each is within 0.4 (2e-3)^2 / 2 = 1e-6 |P_c| of the minimum.
void check_same_least_load(const cgc::scene::SphereSceneOptions& o, const Traced& t, const Traced& old) {
  const auto model = cgc::scene::sphere_maugis(o);
  const double Pc = std::abs(model.load_control_pulloff().P);
  const auto c = cgc::scene::compare_with_maugis(t.path, t.jumps, model, o.R(), t.minima);
  const auto c_old = cgc::scene::compare_with_maugis(old.path, old.jumps, model, o.R(), old.minima);
  REQUIRE(!t.minima.empty());
  CHECK(c.pulloff_load == Approx(c_old.pulloff_load).margin(5e-6 * Pc));
}

}  // namespace

TEST_CASE("coarse sphere scene: S-shaped path through jump-in and pull-off, in equilibrium") {
  const cgc::scene::SphereSceneOptions o = coarse_scene();
  const Traced& t = coarse_traced();
  REQUIRE(t.completed);
  const double R = o.R();
  // SNES stops at a residual norm of 1e-8 E r0^2 (its atol): every accepted state is that close
  // to equilibrium, re-evaluated independently of the solver.
  for (size_t i = 0; i < t.residual.size(); ++i) {
    CAPTURE(i, t.path[i].u);
    CHECK(t.residual[i] < 1e-8);
  }
  // The path is continuous: no step moves u by more than the largest step (ds_max = 0.25 r0 in
  // the metric, u counts fully in it), and the approach reaches the turning contact radius.
  double a_max = 0;
  for (size_t i = 1; i < t.path.size(); ++i) {
    CHECK(std::abs(t.path[i].u - t.path[i - 1].u) <= 3 * o.path.ds_max);
    a_max = std::max(a_max, t.path[i].a);
  }
  CHECK(a_max > 0.35 * R);
  // The experiment jumps in on approach and pulls off on retraction, each landing on a stable
  // branch: the first jump-in lands in contact, the last pull-off apart. (On this coarse mesh
  // the surface snaps ring by ring: small extra limit points can catch the retraction once
  // more before it separates.)
  const auto jumps = cgc::path::find_jumps(t.path);
  REQUIRE(jumps.size() >= 2);
  for (const auto& j : jumps) {
    CAPTURE(cgc::path::to_string(j.kind), j.u, j.P_from, j.P_to, j.a_to);
    CHECK(j.landed);
  }
  // The jump-in lands on a more adhesive state (at nu = 0.499 still without a compressive zone,
  // as the oracle's does: a = 0 there, P = -7.2e-3 E R0^2).
  CHECK(jumps.front().kind == cgc::path::Jump::Kind::jump_in);
  CHECK(jumps.front().P_to < jumps.front().P_from);
  CHECK(jumps.back().kind == cgc::path::Jump::Kind::pull_off);
  CHECK(jumps.back().a_to == 0);

  // Against the half-space oracle (apps/halfspace: the same law, E* and sphere profile in the
  // linear theory, converged to 1e-5 in its rings). What separates the two is the finite
  // element discretisation and the finite body (a hemisphere driven at its equator, not a
  // half-space). Measured (docs/validation.md): the least load at this mesh (h = 1 r0, the
  // refined mesh) is 0.49 % above the oracle's, at h = 0.5 r0 0.10 % below (the graded mesh:
  // 0.59 % and 0.10 %); the discretisation at h = 1 r0 is thus about 0.6 %, the finite body at
  // the pull-off's contact radius (0.11 R0) about 0.1 %.
  // 1.5 % holds both with margin; a factor error in the law, the contact force or E*, or the
  // hybrid kinematics this replaced (9 % off), is far outside.
  const auto c = cgc::scene::compare_with_maugis(t.path, t.jumps, cgc::scene::sphere_maugis(o), R, t.minima);
  cgc::scene::HalfSpaceSceneOptions ho;
  ho.sphere = o;
  const cgc::scene::HalfSpaceResults oracle = cgc::scene::run_halfspace(cgc::scene::halfspace_scene(ho));
  const double Pc = oracle.load_pulloff.P;
  CHECK((c.pulloff_load - Pc) / std::abs(Pc) == Approx(0).margin(0.015));
  // The state paired with Maugis' a = 0.186 R0 (r_s = 0.132 R0, near the pull-off): P within 1 %
  // of |P_c| of the oracle's at the same contact radius (measured 0.46 %, the same sources).
  // (At r_s = 0.30 and 0.39 R0 they differ by 7 % and 12 %: there the hemisphere is no longer a
  // half-space -- the finite body, measured in docs/validation.md, not asserted.)
  REQUIRE(oracle.recorded.size() > 1);
  REQUIRE(oracle.recorded[1]);
  // The path lands on each target contact radius to record_tol (1e-4 r0) on the approach.
  const auto paired = std::find_if(t.path.begin(), t.path.end(), [&](const cgc::path::PathPoint& p) {
    return std::abs(p.a - oracle.recorded[1]->state.a) <= o.path.record_tol;
  });
  REQUIRE(paired != t.path.end());
  CHECK((paired->P - oracle.recorded[1]->state.P) / std::abs(Pc) == Approx(0).margin(0.01));
}

TEST_CASE("coarse sphere scene: the refined mesh's least load is the graded mesh's, to its depth coarsening") {
  // The same scene on the graded tensor mesh (-fine_depth 0), whose lines carry the contact's
  // spacing through the body, and on the default refined one (3 r0 of size h, then levels 3 times
  // coarser): the same surface, so what separates them is the coarser cells below 3 r0.
  // Measured (docs/validation.md, "The refined sphere meshes"): 0.10 % at h = 1 r0 here, 0.14 %
  // for two bodies at finite strain, 0.006 % and 0.027 % at h = 0.5; the surface's own
  // discretisation error at h = 1 is 0.6 % (above). 0.3 % holds the coarsening with margin and
  // is half the surface's error: a refined mesh that lost the contact's resolution, or whose
  // transitions left a gap, is outside it.
  cgc::scene::SphereSceneOptions graded = coarse_scene();
  graded.mesh.fine_depth = 0;
  const Traced g = trace(PETSC_COMM_WORLD, graded);
  const Traced& r = coarse_traced();
  REQUIRE(g.completed);
  REQUIRE(r.completed);
  const double R = graded.R();
  const auto cg = cgc::scene::compare_with_maugis(g.path, g.jumps, cgc::scene::sphere_maugis(graded), R, g.minima);
  const auto cr = cgc::scene::compare_with_maugis(r.path, r.jumps, cgc::scene::sphere_maugis(graded), R, r.minima);
  CAPTURE(cg.pulloff_load, cr.pulloff_load);
  CHECK((cr.pulloff_load - cg.pulloff_load) / std::abs(cg.pulloff_load) == Approx(0).margin(0.003));
}

TEST_CASE("coarse sphere scene: the quadratic predictor and the residual floor trace the same path") {
  // The path control of issue 19 (-predictor quadratic -residual_floor true) against the
  // tangent predictor and SNES's own test (coarse_traced): other states along the same path.
  cgc::scene::SphereSceneOptions o = coarse_scene();
  o.path.prediction = cgc::path::PathOptions::Prediction::quadratic;
  o.path.residual_floor = true;
  const Traced t = trace(PETSC_COMM_WORLD, o);
  const Traced& old = coarse_traced();
  REQUIRE(t.completed);
  REQUIRE(old.completed);
  for (size_t i = 0; i < t.residual.size(); ++i) {
    CAPTURE(i, t.path[i].u);
    CHECK(t.residual[i] < 1e-8);  // as in the first test: SNES's atol (this mesh's floor is below it)
  }
  // The same jumps, at the same u: each is the last stable state before a limit point, which
  // a step of at most limit_ds = 0.01 r0 crosses, its state at most 3 limit_ds from the last
  // (the corrector's landing limit), and u counts fully in the metric: each lies within
  // 3 limit_ds in u of the limit point. On this coarse mesh the folds are sharp (the surface
  // snaps ring by ring), so the states fall anywhere in that range: measured 2.1e-3 and 6.6e-3
  // r0 apart for the first two jumps. (On the default mesh the two controls' jump-in and
  // pull-off are 1.2e-4 and 3.9e-4 r0 apart, bench/results/path_control.md.)
  REQUIRE(t.jumps.size() == old.jumps.size());
  for (size_t i = 0; i < t.jumps.size(); ++i) {
    CAPTURE(i, t.jumps[i].u, old.jumps[i].u);
    CHECK(t.jumps[i].kind == old.jumps[i].kind);
    CHECK(t.jumps[i].u == Approx(old.jumps[i].u).margin(3 * o.path.limit_ds));
    CHECK(t.jumps[i].landed == old.jumps[i].landed);
  }
  check_same_least_load(o, t, old);
}

TEST_CASE("coarse sphere scene: correctors converged at a residual of 1e-5 trace the same path") {
  // PathOptions::corrector_atol (1e-5 in both apps' defaults) against SNES's 1e-8 everywhere
  // (coarse_traced): the same path in fewer Newton iterations.
  cgc::scene::SphereSceneOptions o = coarse_scene();
  o.path.corrector_atol = 1e-5;
  const Traced t = trace(PETSC_COMM_WORLD, o);
  const Traced& old = coarse_traced();
  REQUIRE(t.completed);
  REQUIRE(old.completed);
  // Every state as close to equilibrium as its solve claims, re-evaluated by the scene's own
  // residual; and the looser test took effect (a corrector stopped where 1e-8 would have gone on).
  double largest = 0;
  for (size_t i = 0; i < t.residual.size(); ++i) {
    CAPTURE(i, t.path[i].u);
    CHECK(t.residual[i] < o.path.corrector_atol);
    largest = std::max(largest, t.residual[i]);
  }
  CHECK(largest > 1e-8);
  auto newton_its = [](const Traced& x) {
    int n = 0;
    for (const auto& p : x.path) n += p.newton_its;
    return n;
  };
  CHECK(newton_its(t) < newton_its(old));
  // The same jumps at the same u, within the 3 limit_ds of the limit point each jump state lies
  // in (the quadratic predictor's test above says why).
  REQUIRE(t.jumps.size() == old.jumps.size());
  for (size_t i = 0; i < t.jumps.size(); ++i) {
    CAPTURE(i, t.jumps[i].u, old.jumps[i].u);
    CHECK(t.jumps[i].kind == old.jumps[i].kind);
    CHECK(t.jumps[i].u == Approx(old.jumps[i].u).margin(3 * o.path.limit_ds));
  }
  // The least load is located by solves at fixed u, which converge at 1e-8 as before.
  check_same_least_load(o, t, old);
}

TEST_CASE("coarse sphere scene: each state is paired on Maugis' part of the path, or not at all") {
  using T = cgc::path::RecordTarget;
  const cgc::scene::SphereSceneOptions o = coarse_scene();
  const Traced& t = coarse_traced();
  REQUIRE(t.completed);
  // The parts of the traced approach, read off it here: its limit points of u are where u turns
  // (first down, then up again), its least load the least P on it.
  size_t n = 0, first_fall = 0, second_rise = 0, least = 0;
  while (n < t.path.size() && !t.path[n].retracting) ++n;
  for (size_t k = 1; k < n; ++k) {
    if (!first_fall && t.path[k].u < t.path[k - 1].u) first_fall = k;
    if (first_fall && !second_rise && t.path[k].u > t.path[k - 1].u) second_rise = k;
    if (t.path[k].P < t.path[least].P) least = k;
  }
  REQUIRE(first_fall > 0);
  REQUIRE(second_rise > first_fall);
  REQUIRE(least > second_rise);
  const auto on_part = [&](const T& target, size_t k) {
    const bool branch = target.branch == T::Branch::contact ? k >= second_rise
                        : target.branch == T::Branch::unstable ? k >= first_fall && k < second_rise
                                                                : k < first_fall;
    const bool side = target.side == T::Side::any || (target.side == T::Side::before_least_load ? k <= least : k >= least);
    return branch && side;
  };
  // Maugis' a = 0.05 R0 state (tensile throughout, just past his displacement-controlled
  // pull-off) is paired by load on his contact branch before his least load.
  const std::vector<T> targets = cgc::scene::sphere_path_options(o, cgc::scene::sphere_maugis(o)).record;
  REQUIRE(targets.size() == 4);
  REQUIRE(targets[0].quantity == T::Quantity::P);
  REQUIRE(targets[0].branch == T::Branch::contact);
  REQUIRE(targets[0].side == T::Side::before_least_load);
  // Each target recorded lands on its value on its part; each one whose value the states on its
  // part bracket is recorded. (Landing to record_tol: 1e-4 r0, or E r0^2 for P.)
  for (const T& target : targets) {
    CAPTURE(target.label);
    bool bracketed = false;
    for (size_t k = 1; k < n; ++k)
      if (on_part(target, k - 1) && on_part(target, k)) {
        const double q0 = cgc::path::quantity_of(target, t.path[k - 1]) - target.value;
        const double q1 = cgc::path::quantity_of(target, t.path[k]) - target.value;
        bracketed = bracketed || q0 * q1 < 0;
      }
    const auto rec = std::find_if(t.recorded.begin(), t.recorded.end(), [&](const auto& r) { return r.first.label == target.label; });
    CHECK(bracketed == (rec != t.recorded.end()));
    if (rec == t.recorded.end()) continue;
    const cgc::path::PathPoint& p = rec->second;
    CHECK(on_part(target, static_cast<size_t>(p.step)));
    CHECK(cgc::path::quantity_of(target, p) == Approx(target.value).margin(o.path.record_tol));
  }
  // The CGC's displacement-controlled pull-off (where its contact branch starts) is harder than
  // Maugis': his load at a = 0.05 R0 is above every load on that part, and it is not paired.
  double P_top = -1e300;
  for (size_t k = second_rise; k <= least; ++k) P_top = std::max(P_top, t.path[k].P);
  CHECK(targets[0].value > P_top);
}

TEST_CASE("coarse sphere scene, finite strain: the linear theory's pull-off to first order in the strain") {
  // Finite strain against the same mesh in the linear theory: the two differ by the geometric
  // nonlinearity and the densities, first order in the strain at the contact edge, whose
  // largest value is the law's peak tension over E (0.135 at gamma_W = 11.55). Measured at
  // this mesh: 3.0 % (nu = 0.499). A sign error in either kinematics' contact moves it by far more.
  const cgc::scene::SphereSceneOptions o = coarse_scene(cgc::element::Kinematics::finite);
  const Traced t = trace(PETSC_COMM_WORLD, o);
  REQUIRE(t.completed);
  const Traced& lin = coarse_traced();
  REQUIRE(lin.completed);
  const auto c = cgc::scene::compare_with_maugis(t.path, t.jumps, cgc::scene::sphere_maugis(o), o.R(), t.minima);
  const auto l = cgc::scene::compare_with_maugis(lin.path, lin.jumps, cgc::scene::sphere_maugis(o), o.R(), lin.minima);
  cgc::model::InteractionLaw law;
  law.w0 = o.w0();
  const double strain = cgc::model::max_tension(law) / o.sphere.E;
  CHECK(std::abs(c.pulloff_load - l.pulloff_load) / std::abs(l.pulloff_load) < strain);
  CHECK(c.has_jumpin);
  CHECK(c.has_pulloff_displacement);
}

TEST_CASE("coarse sphere scene followed as the experiment: jumps where the traced path has limit points") {
  // Following::jump visits only stable states and jumps where u passes a limit point. Every
  // jump it makes is one of the traced path's limit points, and it finds the same jump-in, the
  // same final separation and the same load-control pull-off (the least P, on a stable part).
  // Which of the small ring-by-ring snaps of this coarse mesh it meets in between depends on
  // where each jump lands, so the two need not meet the same ones. On the graded mesh, where
  // the numbers below were measured: on the refined one (the default) the traced path's last
  // pull-off comes out 1.4e-3 r0 after the jump's (u = -2.14631 against -2.14768 r0, beyond
  // jump_du), an open finding of the trace near that fold (docs/validation.md, "The refined
  // sphere meshes").
  cgc::scene::SphereSceneOptions o = coarse_scene(cgc::element::Kinematics::finite);
  o.mesh.fine_depth = 0;
  const Traced traced = trace(PETSC_COMM_WORLD, o);
  o.path.following = cgc::path::PathOptions::Following::jump;
  const Traced jumped = trace(PETSC_COMM_WORLD, o);
  REQUIRE(traced.completed);
  REQUIRE(jumped.completed);
  for (size_t i = 0; i < jumped.residual.size(); ++i) {
    CAPTURE(i, jumped.path[i].u);
    // SNES stops at 1e-8 or at 1e-10 of the first residual, which reaches a few hundred E r0^2
    // for a long step from a rigid-motion guess (after a jump); measured at most 1.2e-8.
    CHECK(jumped.residual[i] < 5e-8);
    CHECK(jumped.path[i].stable);
  }
  const auto& tj = traced.jumps;
  const auto& jj = jumped.jumps;
  REQUIRE(jj.size() >= 2);
  const double du = o.path.jump_du;  // jumps are located to jump_du; the traced ones to 1e-5 r0
  // The traced path's limit point that a jump is at (tj.end(): none).
  auto traced_twin = [&](const cgc::path::Jump& j) {
    return std::find_if(tj.begin(), tj.end(), [&](const cgc::path::Jump& t) { return t.kind == j.kind && std::abs(t.u - j.u) < du; });
  };
  for (const auto& j : jj) {
    CAPTURE(cgc::path::to_string(j.kind), j.u, j.P_from);
    CHECK(traced_twin(j) != tj.end());
  }
  CHECK(jj.front().kind == cgc::path::Jump::Kind::jump_in);
  CHECK(jj.front().u == Approx(tj.front().u).margin(du));
  CHECK(jj.back().kind == cgc::path::Jump::Kind::pull_off);
  CHECK(jj.back().a_to == 0);
  CHECK(jj.back().u == Approx(tj.back().u).margin(du));
  // At a limit point P departs from its value like the square root of the distance in u, so
  // the last state before it, jump_du away, is off the traced force by c sqrt(jump_du): measured
  // 1.7 % of |P_c| at the final pull-off (nu = 0.499). Extrapolated to the limit point
  // (Jump::P_limit) it is within 1 % of |P_c| (measured 0.76 %), and nearer than that state.
  const auto model = cgc::scene::sphere_maugis(o);
  const double Pc = std::abs(model.load_control_pulloff().P);
  CAPTURE(jj.back().P_from, jj.back().P_limit, tj.back().P_from);
  CHECK(jj.back().P_limit == Approx(tj.back().P_from).margin(0.01 * Pc));
  // Extrapolated to the limit point along the softening of the last two states (Jump::P_limit),
  // the force at each jump is nearer the traced one, which is located to 1e-5 r0 (short of the
  // limit point by some 3e-4 |P_c| on the same square root). Not as much nearer as on a single
  // fold (test_path.cpp): the rings' limit points lie close together here, so lambda^2 is linear
  // in u over less than the states' spacing, and the extrapolation keeps an error of its own,
  // the same wherever the last states fell (measured 0.18 E r0^2 at both jumps under five step
  // controls), while the last state's own error depends on how far short of the limit point
  // within jump_du it fell (0.24-0.37). Summed: 0.49-0.62 times theirs over those five (the
  // steps that end short of the predicted limit point, the Rayleigh quotient for lambda, the
  // second-iteration give-up, each on and off; 2026-12-25), asked below 0.7.
  double from_off = 0, limit_off = 0;
  for (const auto& j : jj) {
    const auto t = traced_twin(j);
    REQUIRE(t != tj.end());
    CAPTURE(cgc::path::to_string(j.kind), j.u, j.P_from, j.P_limit, t->P_from);
    REQUIRE(std::isfinite(j.P_limit));
    CHECK(std::abs(j.P_limit - t->P_from) <= std::abs(j.P_from - t->P_from) + 5e-4 * Pc);
    from_off += std::abs(j.P_from - t->P_from), limit_off += std::abs(j.P_limit - t->P_from);
  }
  CHECK(limit_off < 0.7 * from_off);
  // The least P is where dP/du = 0, sampled by states up to ds_max = 0.25 r0 apart there: a
  // sampled minimum misses the true one by up to |P''| (ds_max / 2)^2 / 2, a few 0.1 % of |P_c|
  // at the curvature of this part (the two measured 0.16 % apart).
  const auto t = cgc::scene::compare_with_maugis(traced.path, tj, model, o.R());
  const auto j = cgc::scene::compare_with_maugis(jumped.path, jj, model, o.R());
  CHECK(j.pulloff_load == Approx(t.pulloff_load).margin(5e-3 * Pc));
}

namespace {
// The least of the located minima's loads.
double least_load(const std::vector<cgc::path::PathPoint>& minima) {
  double least = 0;
  for (const auto& p : minima) least = std::min(least, p.P);
  return least;
}

// Distance of the point p from the segment a-b in the plane.
double segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d d = b - a;
  const double t = d.squaredNorm() > 0 ? std::clamp((p - a).dot(d) / d.squaredNorm(), 0.0, 1.0) : 0.0;
  return (p - a - t * d).norm();
}

// Distance of p from the parabola through a, b, c (parametrised by the chord lengths), sampled
// finely enough that the samples' chords leave it by far less than the tolerances used.
double parabola_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                         const Eigen::Vector2d& c) {
  const double t1 = (b - a).norm(), t2 = t1 + (c - b).norm();
  if (!(t1 > 0) || !(t2 > t1)) return std::min(segment_distance(p, a, b), segment_distance(p, b, c));
  auto at = [&](double t) {  // Lagrange form through (0, a), (t1, b), (t2, c)
    return Eigen::Vector2d(a * ((t - t1) * (t - t2) / (t1 * t2)) + b * (t * (t - t2) / (t1 * (t1 - t2))) +
                           c * (t * (t - t1) / (t2 * (t2 - t1))));
  };
  constexpr int samples = 200;
  double d = 1e300;
  for (int s = 0; s < samples; ++s) d = std::min(d, segment_distance(p, at(t2 * s / samples), at(t2 * (s + 1) / samples)));
  return d;
}
}  // namespace

TEST_CASE("coarse sphere scene: 2 ranks trace the same path as 1 rank") {
  const cgc::scene::SphereSceneOptions o = coarse_scene();
  PetscMPIInt rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (size == 1) return;  // run under mpirun -n 2: rank 0 alone is the 1-rank reference
  std::vector<double> serial;  // u, P of every state of the 1-rank run, on every rank
  int n = 0, serial_jumps = 0;
  double least_serial = 0;
  if (rank == 0) {
    const Traced t = trace(PETSC_COMM_SELF, o);
    for (const auto& p : t.path) serial.insert(serial.end(), {p.u, p.P});
    n = static_cast<int>(t.path.size());
    serial_jumps = static_cast<int>(t.jumps.size());
    least_serial = least_load(t.minima);
  }
  MPI_Bcast(&least_serial, 1, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
  MPI_Bcast(&n, 1, MPI_INT, 0, PETSC_COMM_WORLD);
  MPI_Bcast(&serial_jumps, 1, MPI_INT, 0, PETSC_COMM_WORLD);
  serial.resize(2 * n);
  MPI_Bcast(serial.data(), 2 * n, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
  const Traced t = trace(PETSC_COMM_WORLD, o);
  CAPTURE(size);
  REQUIRE(t.completed);
  CHECK(static_cast<int>(t.jumps.size()) == serial_jumps);
  // The partition changes the order of the sums in assembly and in the factorisation (MUMPS's on
  // 2 ranks is not even repeatable), so Newton may stop one iteration apart: a state is only as
  // exact as the correction SNES did not take (atol 1e-8 E r0^2), and the arclength step from it
  // can slide the next states along the path until the next state at a prescribed u. So each
  // 2-rank state is compared with the 1-rank path as a curve, not with the 1-rank state of its
  // index: in (u / |u_start|, P / P_max) it lies within 1e-5 of one of the parabolas through
  // three consecutive 1-rank states near its index (chords alone leave the curve by up to 8e-2
  // where it bends, a parabola by its third-order term). The stable states only, not the last
  // (past u_stop by a step of its own), and not within four states of a limit point (a change of
  // stability): there the tangent stiffness vanishes, a state converged to atol may sit far off
  // in u, and the turn, sampled by a few states of either run, is no parabola; and the unstable
  // branch of this coarse mesh is a chain of small snaps, ring by ring, whose kinks the two runs'
  // states straddle differently (measured: up to 4.5e-4 there, from either cause; 1.1e-5 three
  // states past the lower limit point). The located least load, a minimum of P and so insensitive
  // to the state's place, is compared instead. A partition error of the physics (a face or ghost
  // missed) moves the path by 1e-3 and more everywhere.
  double Pmax = 0;
  for (int i = 0; i < n; ++i) Pmax = std::max(Pmax, std::abs(serial[2 * i + 1]));
  auto point = [&](double u, double P) { return Eigen::Vector2d(u / std::abs(o.u_start), P / Pmax); };
  auto vertex = [&](int k) { return point(serial[2 * k], serial[2 * k + 1]); };
  const int m = static_cast<int>(t.path.size()), window = 4 + std::abs(m - n);
  auto near_limit = [&](int i) {
    for (int k = std::max(0, i - 4); k <= std::min(m - 1, i + 4); ++k)
      if (t.path[k].stable != t.path[i].stable) return true;
    return false;
  };
  int compared = 0;
  for (int i = 0; i < m; ++i) {
    if (!t.path[i].stable || near_limit(i) || i == m - 1) continue;
    CAPTURE(i, t.path[i].u, t.path[i].P);
    const Eigen::Vector2d p = point(t.path[i].u, t.path[i].P);
    double nearest = 1e300;
    for (int k = std::max(1, i - window); k <= std::min(n - 2, i + window); ++k)
      nearest = std::min(nearest, parabola_distance(p, vertex(k - 1), vertex(k), vertex(k + 1)));
    CAPTURE(nearest);
    CHECK(nearest <= 1e-5);
    ++compared;
  }
  CHECK(compared >= m / 2);  // (the approach and the retraction to the pull-off are most of the path)
  REQUIRE(!t.minima.empty());
  CHECK(least_load(t.minima) == Approx(least_serial).epsilon(1e-6));  // a minimum: P to second order in u
}

TEST_CASE("coarse sphere scene: body-force and surface-force formulations agree for a stiff sphere") {
  // A stiff sphere (gamma_W = 1155, the DMT limit) hardly deforms: each point of its surface
  // sees a nearly flat, parallel neighbour, where integrating (E3) through the depth gives (E4)
  // exactly. Both runs use the same cut-off (20 r0): the remaining difference is the cut's tail,
  // which BF's columns miss about three times as much as SF's traction (the rigid sphere's sum:
  // BF 0.24 % weaker at 20 r0, bench_bodyforce_column). The least P sits at a sharp kink
  // (the contact zone closing): the states alone sample it to several per cent, so it is
  // located to 1e-4 r0 in u between them. Measured: BF 0.21 % weaker (the least states alone:
  // 2.3 %, the two paths' states falling differently about the kink); tolerance 0.5 %.
  auto run = [](cgc::assembly::Formulation f) {
    cgc::scene::SphereSceneOptions o = coarse_scene(cgc::element::Kinematics::finite);
    o.numbers.gamma_W = 1155;
    o.lambda = 0.1;
    o.cutoff = 20;
    o.formulation = f;
    o.body_quadrature = 8;  // the first 1 r0 layer at the equilibrium gap to ~4e-5 pi w0
    // The default grading: with the coarse test grading (growth 1.3) the large, tilted faces
    // and cells far out are under-integrated by both formulations (3 % apart).
    o.mesh.growth = 1.15;
    o.mesh.fine_extent = 0.6;
    o.path.minimum_du = 1e-4;
    const Traced t = trace(PETSC_COMM_WORLD, o);
    REQUIRE(t.completed);
    REQUIRE(!t.minima.empty());
    double Pmin = 0;
    for (const auto& p : t.path) Pmin = std::min(Pmin, p.P);
    for (const auto& p : t.minima) Pmin = std::min(Pmin, p.P);
    return Pmin;
  };
  const double sf = run(cgc::assembly::Formulation::SF), bf = run(cgc::assembly::Formulation::BF);
  CAPTURE(sf, bf);
  CHECK(bf == Approx(sf).epsilon(5e-3));
}

TEST_CASE("two bodies at finite strain and gamma_W = 2.17: along the normal field the experiment path passes the snap where the closest point stops") {
  // Strong adhesion on a coarse mesh: the contact front snaps ring by ring, and behind the
  // concave nodes of the snapped surfaces the closest point's residual jumps (docs/theory.md,
  // "Projection along the normal field"): there the relaxation after a limit point finds no
  // stable state. Along the normal field the residual is continuous and the same path goes on
  // through further snaps. 1 rank (the 2-rank assembly of both projections is
  // test_problem_jacobian.cpp's); about 10 s each.
  PetscMPIInt size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (size > 1) return;
  using cgc::element::NeighbourProjection;
  cgc::scene::SphereSceneOptions o = coarse_scene(cgc::element::Kinematics::finite);
  o.rigid_flat = false;
  o.numbers.gamma_W = 2.17;
  o.sphere.nu = o.block.nu = 0.45;
  o.mesh.fine_extent = 0.3;
  o.mesh.fine_depth = 0;  // the graded mesh where the closest point stops (on the refined one it does not)
  o.path.following = cgc::path::PathOptions::Following::jump;
  o.path.residual_floor = true;
  o.path.max_steps = 45;
  o.mesh.R = o.R();
  o.validate();
  o.projection = NeighbourProjection::closest_point;
  const Traced closest = trace(PETSC_COMM_WORLD, o);
  o.projection = NeighbourProjection::normal_field;
  const Traced field = trace(PETSC_COMM_WORLD, o);
  // If the closest point no longer stops here, this case no longer tests what the normal field
  // is for: find a harder one.
  CAPTURE(closest.diagnosis, field.diagnosis);
  REQUIRE(!closest.completed);
  REQUIRE(closest.diagnosis.find("no stable state found") != std::string::npos);
  REQUIRE(static_cast<int>(closest.path.size()) < o.path.max_steps);
  const double u_stop = closest.path.back().u;
  REQUIRE(static_cast<int>(field.path.size()) == o.path.max_steps);  // stopped by max_steps only
  // Measured: the closest point stops at u = -2.44 r0 after 2 jumps, the normal field reaches
  // -1.21 r0 in its 45 states; a third of that lead is asked for.
  CHECK(field.path.back().u > u_stop + 0.4);
  int jumps_beyond = 0;
  for (const auto& j : field.jumps) jumps_beyond += j.u > u_stop;
  CHECK(jumps_beyond >= 1);
  for (size_t i = 0; i < field.residual.size(); ++i) {
    CAPTURE(i, field.path[i].u);
    // SNES stops at 1e-8 or 1e-10 of its first residual (as above); measured at most 5.1e-9.
    CHECK(field.residual[i] < 5e-8);
    CHECK(field.path[i].stable);
  }
}

