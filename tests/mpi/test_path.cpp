// The path controller on a system with a known S-shaped path: n identical point masses, each on
// a soft spring whose top is driven down by u, attracted by a wall through the CGC law (E4).
// Equilibrium of a mass at height z: k (z - (H - u)) - T(z) = 0, so u(z) = H - z + T(z)/k has
// a maximum (jump-in) and a minimum (pull-off) where T'(z) = k.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <stdexcept>

#include "cgc/core/interrupt.hpp"
#include "cgc/core/owned.hpp"
#include "cgc/model/law.hpp"
#include "cgc/path/bordered.hpp"
#include "cgc/path/follower.hpp"
#include "cgc/path/predictor.hpp"

namespace {

constexpr double H = 5.0, k = 0.5;

class SpringsOnWall : public cgc::assembly::EquilibriumSystem {
public:
  explicit SpringsOnWall(PetscInt n_local, double stiffness = k) : k_(stiffness) {
    if (VecCreateMPI(PETSC_COMM_WORLD, n_local, PETSC_DETERMINE, tmpl_.address()) || VecGetSize(tmpl_, &n_))
      throw std::runtime_error("SpringsOnWall: cannot create the template vector");
  }
  MPI_Comm comm() const override { return PETSC_COMM_WORLD; }
  Vec template_vector() const override { return tmpl_; }
  PetscErrorCode initial_guess(double u, Vec x) override { return VecSet(x, H - u); }
  PetscErrorCode residual(Vec x, double u, Vec r, bool* dom) override {
    return each(x, r, [&](double z) { return k_ * (z - (H - u)) - cgc::model::surface_traction(law_, z).value; }, dom);
  }
  PetscErrorCode jacobian(Vec x, double, Mat J, PetscInt col_u, bool* dom) override {
    PetscInt lo, hi;
    const PetscScalar* z;
    PetscFunctionBeginUser;
    PetscCall(VecGetOwnershipRange(x, &lo, &hi));
    PetscCall(VecGetArrayRead(x, &z));
    for (PetscInt i = lo; i < hi; ++i) {
      PetscCall(MatSetValue(J, i, i, k_ - cgc::model::surface_traction(law_, z[i - lo]).derivative, ADD_VALUES));
      PetscCall(MatSetValue(J, i, col_u, k_, ADD_VALUES));
      *dom = *dom || z[i - lo] <= 0;
    }
    PetscCall(VecRestoreArrayRead(x, &z));
    PetscFunctionReturn(0);
  }
  PetscErrorCode pattern(Vec x, double u, Mat pre, PetscInt col_u) override {
    bool dom = false;
    return jacobian(x, u, pre, col_u, &dom);
  }
  PetscErrorCode metric_weights(Vec w) override { return VecSet(w, 1.0 / n_); }
  // P: the force on the wall (mean over masses); a: the mean height, to check equilibrium.
  PetscErrorCode observe(Vec x, double, cgc::assembly::Observation* obs) override {
    PetscScalar sum;
    PetscFunctionBeginUser;
    PetscCall(VecSum(x, &sum));
    obs->a = PetscRealPart(sum) / n_;
    obs->P = cgc::model::surface_traction(law_, obs->a).value;
    PetscFunctionReturn(0);
  }

private:
  template <class F>
  PetscErrorCode each(Vec x, Vec r, F f, bool* dom) {
    const PetscScalar* z;
    PetscScalar* out;
    PetscInt n;
    PetscFunctionBeginUser;
    PetscCall(VecGetLocalSize(x, &n));
    PetscCall(VecGetArrayRead(x, &z));
    PetscCall(VecGetArray(r, &out));
    for (PetscInt i = 0; i < n; ++i) {
      out[i] = f(PetscRealPart(z[i]));
      *dom = *dom || z[i] <= 0;
    }
    PetscCall(VecRestoreArray(r, &out));
    PetscCall(VecRestoreArrayRead(x, &z));
    PetscFunctionReturn(0);
  }
  cgc::model::InteractionLaw law_;
  double k_;
  cgc::OwnedVec tmpl_;
  PetscInt n_ = 0;
};

// Heights where T'(z) = slope, found by bisection on either side of the maximum of T': with
// slope k the limit points, with 0 the most attractive traction (below both).
double limit_height(double lo, double hi, double slope = k) {
  cgc::model::InteractionLaw law;
  auto g = [&](double z) { return cgc::model::surface_traction(law, z).derivative - slope; };
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (g(lo) * g(mid) <= 0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

double u_of_height(double z, double stiffness = k) {
  cgc::model::InteractionLaw law;
  return H - z + cgc::model::surface_traction(law, z).value / stiffness;
}

// The springs' S-curve from u = 0 (apart) to the turn at 4.5 (in contact) and back to 0.2,
// quietly; steps of du in u and at most ds_max along the path.
cgc::path::PathOptions springs_path(double du, double ds_max) {
  cgc::path::PathOptions opt;
  opt.u_start = 0.0;
  opt.du_first = du;
  opt.ds_max = ds_max;
  opt.u_turn = 4.5;
  opt.u_stop = 0.2;
  opt.progress = false;
  return opt;
}

}  // namespace

TEST_CASE("path follower traces an S-shaped path through both limit points") {
  const auto prediction = GENERATE(cgc::path::PathOptions::Prediction::tangent, cgc::path::PathOptions::Prediction::quadratic);
  CAPTURE(static_cast<int>(prediction));
  SpringsOnWall sys(3);
  cgc::path::PathOptions opt = springs_path(0.02, 0.02);
  opt.prediction = prediction;
  opt.limit_ds = 4e-4;
  // States to record: u = 2 on the unstable part (u decreases there), and height 0.74 in contact (below the pull-off height).
  using T = cgc::path::RecordTarget;
  // Their ids are the caller's, handed back with the states.
  opt.record = {T{T::Quantity::u, 2.0, T::Branch::unstable, "u", 7}, T{T::Quantity::a, 0.74, T::Branch::any, "a", 3}};
  cgc::path::PathFollower path(sys, opt);
  REQUIRE(path.setup() == 0);
  std::vector<std::pair<std::string, cgc::path::PathPoint>> recorded;
  std::vector<int> ids;
  REQUIRE(path.run([](const cgc::path::PathPoint&) { return 0; },
                   [&](const T& t, const cgc::path::PathPoint& p, Vec) {
                     recorded.emplace_back(t.label, p);
                     ids.push_back(t.id);
                     return 0;
                   }) == 0);
  CAPTURE(path.diagnosis());
  REQUIRE(path.completed());
  const auto& pts = path.path();

  // Both states recorded once, on their part of the path, to record_tol.
  REQUIRE(recorded.size() == 2);
  CHECK(ids == std::vector<int>{7, 3});
  CHECK(recorded[0].first == "u");
  CHECK(recorded[0].second.u == Approx(2.0).margin(opt.record_tol));
  CHECK_FALSE(recorded[0].second.stable);
  CHECK(recorded[1].first == "a");
  CHECK(recorded[1].second.a == Approx(0.74).margin(opt.record_tol));
  CHECK(recorded[1].second.stable);

  // Every traced state is an equilibrium and consecutive states are close: the path is
  // continuous, no branch was skipped. SNES stops at a residual norm of 1e-8 (its default
  // atol here), a residual r moves z by r / (k - T') and u(z) by at most r / k = 2e-8.
  cgc::model::InteractionLaw law;
  for (size_t i = 1; i < pts.size(); ++i) {
    CAPTURE(i, pts[i].u, pts[i].a);
    CHECK(std::abs(u_of_height(pts[i].a) - pts[i].u) < 3e-8);
    CHECK(std::hypot(pts[i].u - pts[i - 1].u, pts[i].a - pts[i - 1].a) < 2.5 * opt.ds_max);
  }

  // The limit points, at T'(z) = k on either side of the maximum of T' (at z = 2^(-1/6)).
  const double z_in = limit_height(0.891, 3.0), z_off = limit_height(0.766, 0.891);
  const auto jumps = cgc::path::find_jumps(pts);
  REQUIRE(jumps.size() == 2);  // jump-in on approach, pull-off on retraction
  CHECK(jumps[0].kind == cgc::path::Jump::Kind::jump_in);
  CHECK(jumps[1].kind == cgc::path::Jump::Kind::pull_off);
  CHECK(std::string(cgc::path::to_string(jumps[0].kind)) == "jump-in");  // as the output writes them
  CHECK(std::string(cgc::path::to_string(jumps[1].kind)) == "pull-off");
  // The jump is reported at the last stable traced state before the limit point; steps across
  // it are at most limit_ds = 4e-4 long, and u(z) curves with |u''| = |T''|/k < 130 there, so
  // the sampled limit lies within 130 * limit_ds^2 / 2 = 1e-5 of the true one.
  CHECK(jumps[0].u == Approx(u_of_height(z_in)).margin(1e-4));
  CHECK(jumps[1].u == Approx(u_of_height(z_off)).margin(1e-4));
  // The load at each limit point, T at its height, located by the parabola u(P) through three
  // states around it: the extremum of a parabola through points dP apart is off by
  // ~ |u_PPP / (6 u_PP)| dP^2, here dP ~ 5e-3 (what the last stable state's own load P_from
  // misses by) and the coefficient ~2 for this law (measured errors 2e-6 to 7e-5): within 1e-4,
  // and never further than the sampled P_from.
  for (size_t i = 0; i < 2; ++i) {
    const double P_exact = cgc::model::surface_traction(law, i == 0 ? z_in : z_off).value;
    CAPTURE(i, jumps[i].P_limit - P_exact, jumps[i].P_from - P_exact);
    CHECK(jumps[i].P_limit == Approx(P_exact).margin(1e-4));
    CHECK(std::abs(jumps[i].P_limit - P_exact) < std::abs(jumps[i].P_from - P_exact));
  }
  CHECK(jumps[0].landed);
  CHECK(jumps[1].landed);
  // The jump-in lands in contact (below the pull-off height), the pull-off lands far away.
  CHECK(jumps[0].a_to < z_off);
  CHECK(jumps[1].a_to > z_in);
}

TEST_CASE("a path started between its limit points passes below its start on the unstable branch") {
  // Started at a u between the pull-off and the jump-in, the unstable branch after the jump-in
  // goes back below the start on its way to the pull-off's limit point (as strong adhesion's
  // does in the scenes), at a load far from the start's: the path goes on through it instead
  // of taking it for a retrace of the approach.
  const double z_in = limit_height(0.891, 3.0), z_off = limit_height(0.766, 0.891);
  const double u_in = u_of_height(z_in), u_off = u_of_height(z_off);
  REQUIRE(u_off < u_in - 0.5);  // room for a start between them
  SpringsOnWall sys(3);
  cgc::path::PathOptions opt = springs_path(0.02, 0.02);
  opt.u_start = u_in - 0.5;
  opt.limit_ds = 4e-4;
  cgc::path::PathFollower path(sys, opt);
  REQUIRE(path.setup() == 0);
  REQUIRE(path.run([](const cgc::path::PathPoint&) { return 0; }, nullptr) == 0);
  CAPTURE(path.diagnosis());
  REQUIRE(path.completed());
  const auto& pts = path.path();
  double least_u = opt.u_start;  // on the approach
  for (const auto& p : pts)
    if (!p.retracting) least_u = std::min(least_u, p.u);
  CHECK(least_u < opt.u_start - 0.4);  // the unstable branch went well below the start
  // The same limit points as from a start far apart, to what limit_ds leaves (first test case).
  const auto jumps = cgc::path::find_jumps(pts);
  REQUIRE(jumps.size() == 2);
  CHECK(jumps[0].u == Approx(u_in).margin(1e-4));
  CHECK(jumps[1].u == Approx(u_off).margin(1e-4));
}

namespace {
// The springs with a residual that cannot fall below `floor`: a rough term of that size, as
// roundoff in the assembled residual of a large nearly incompressible body (the sphere scene at
// nu = 0.499, small strain: 4e-8 E r0^2), above SNES's absolute tolerance of 1e-8.
class RoughSprings : public SpringsOnWall {
public:
  RoughSprings(PetscInt n_local, double floor) : SpringsOnWall(n_local), floor_(floor) {}
  PetscErrorCode residual(Vec x, double u, Vec r, bool* dom) override {
    const PetscScalar* z;
    PetscScalar* out;
    PetscInt n;
    PetscFunctionBeginUser;
    PetscCall(SpringsOnWall::residual(x, u, r, dom));
    PetscCall(VecGetLocalSize(x, &n));
    PetscCall(VecGetArrayRead(x, &z));
    PetscCall(VecGetArray(r, &out));
    for (PetscInt i = 0; i < n; ++i) out[i] += floor_ * std::sin(1e9 * PetscRealPart(z[i]));
    PetscCall(VecRestoreArray(r, &out));
    PetscCall(VecRestoreArrayRead(x, &z));
    PetscFunctionReturn(0);
  }

private:
  double floor_;
};
}  // namespace

namespace {
// The springs with states they cannot represent (as an inverted cell) once `good` more residuals
// have been evaluated, found on rank 0 alone: its part of the mesh holds the cell.
class TurnsBad : public SpringsOnWall {
public:
  using SpringsOnWall::SpringsOnWall;
  void arm(int good) { good_ = good; }
  PetscErrorCode residual(Vec x, double u, Vec r, bool* dom) override {
    PetscMPIInt rank;
    PetscFunctionBeginUser;
    PetscCall(SpringsOnWall::residual(x, u, r, dom));
    PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
    const bool bad = good_ == 0;
    if (good_ > 0) --good_;
    if (rank == 0 && bad) *dom = true;
    PetscFunctionReturn(0);
  }

private:
  int good_ = -1;  // (-1: never bad)
};
}  // namespace

TEST_CASE("a state one rank cannot represent fails every rank's solve alike") {
  // SNES's domain errors are collective: reported on rank 0 alone at a line search's trial
  // state, the ranks' line searches part ways (the full step fails on one rank and is taken on
  // the other) and their collective calls no longer match: the coarse finite-strain sphere
  // scene deadlocked on 2 ranks in the trace's full-step correctors. Every rank must end the
  // solve the same way, in as many iterations, with either line search.
  TurnsBad sys(3);
  cgc::path::BorderedSystem b(sys, 0, 1e-8);
  REQUIRE(b.setup() == 0);
  cgc::OwnedVec guess;
  REQUIRE(b.duplicate(&guess) == 0);
  for (bool full : {false, true}) {
    CAPTURE(full);
    REQUIRE(b.full_steps(full) == 0);
    REQUIRE(b.initial_state(1.0, guess) == 0);
    sys.arm(1);  // the first residual (at the guess) is good, the trial states after it not
    int its = -1;
    bool ok = true;
    REQUIRE(b.solve_at_u(1.0, guess, &its, &ok) == 0);
    sys.arm(-1);
    CHECK_FALSE(ok);
    int mine[2] = {its, ok ? 1 : 0}, least[2], most[2];
    MPI_Allreduce(mine, least, 2, MPI_INT, MPI_MIN, PETSC_COMM_WORLD);
    MPI_Allreduce(mine, most, 2, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
    CHECK(least[0] == most[0]);
    CHECK(least[1] == most[1]);
  }
  REQUIRE(b.full_steps(false) == 0);
}

TEST_CASE("a residual floor above -snes_atol is met from the first state on, with the floor on") {
  // The first solve has no floor learned yet: Newton stalls at the rough term and its line
  // search fails; with the floor on that state is taken as converged at its floor (and the floor
  // learned), so the path starts and completes; without it no state converges.
  const bool floor_on = GENERATE(true, false);
  CAPTURE(floor_on);
  RoughSprings sys(3, 4e-8);
  cgc::path::PathOptions opt = springs_path(0.02, 0.02);
  opt.residual_floor = floor_on;
  opt.limit_ds = 4e-4;
  cgc::path::PathFollower path(sys, opt);
  REQUIRE(path.setup() == 0);
  REQUIRE(path.run([](const cgc::path::PathPoint&) { return 0; }, nullptr) == 0);
  CAPTURE(path.diagnosis());
  if (!floor_on) {  // the path does not get past its two starting states
    CHECK_FALSE(path.completed());
    CHECK(path.path().size() < 2);
    return;
  }
  REQUIRE(path.completed());
  // Still the springs' path: a state accepted at the floor (within floor_margin = 2 of it, with
  // the rough term itself 4e-8 per mass) has a residual of at most 1.2e-7 per mass, which moves
  // u(z) = H - z + T(z)/k by at most 1.2e-7 / k = 2.4e-7.
  for (const auto& p : path.path()) CHECK(std::abs(u_of_height(p.a) - p.u) < 2.5e-7);
  const auto jumps = cgc::path::find_jumps(path.path());
  REQUIRE(jumps.size() == 2);
  CHECK(jumps[0].kind == cgc::path::Jump::Kind::jump_in);
  CHECK(jumps[1].kind == cgc::path::Jump::Kind::pull_off);
}

TEST_CASE("path follower turns at limit points that its steps jump over") {
  // Steps 10 times longer than above (ds_max 0.2, limit_ds 0.05): a step can land past a limit
  // point, where the tangent turns from the secant (such steps are repeated shorter) or the
  // secant says little about the tangent's orientation. The identical masses make each limit
  // point a bifurcation point too (all masses can snap independently), where the bordered
  // determinant changes sign. The path must still trace the whole S: every state an
  // equilibrium, approach and retraction completed, both jumps found.
  const auto prediction = GENERATE(cgc::path::PathOptions::Prediction::tangent, cgc::path::PathOptions::Prediction::quadratic);
  CAPTURE(static_cast<int>(prediction));
  SpringsOnWall sys(2);
  cgc::path::PathOptions opt = springs_path(0.1, 0.2);
  opt.limit_ds = 0.05;
  opt.prediction = prediction;
  cgc::path::PathFollower path(sys, opt);
  REQUIRE(path.setup() == 0);
  REQUIRE(path.run([](const cgc::path::PathPoint&) { return 0; },
                   [](const cgc::path::RecordTarget&, const cgc::path::PathPoint&, Vec) { return 0; }) == 0);
  CAPTURE(path.diagnosis());
  REQUIRE(path.completed());
  const auto& pts = path.path();
  for (size_t i = 1; i < pts.size(); ++i) {
    CAPTURE(i, pts[i].u, pts[i].a);
    CHECK(std::abs(u_of_height(pts[i].a) - pts[i].u) < 3e-8);  // as above
  }
  const auto jumps = cgc::path::find_jumps(pts);
  REQUIRE(jumps.size() == 2);
  CHECK(jumps[0].kind == cgc::path::Jump::Kind::jump_in);
  CHECK(jumps[1].kind == cgc::path::Jump::Kind::pull_off);
}

TEST_CASE("path followed as the experiment: stable states, jumps at the limit points") {
  // Following::jump on the S-curve: only states on the stable branches, the jump-in and the
  // pull-off located to jump_du in u, and each landing on the other stable branch at that u.
  SpringsOnWall sys(3);
  cgc::path::PathOptions opt = springs_path(0.02, 0.05);
  opt.following = cgc::path::PathOptions::Following::jump;
  opt.jump_du = 1e-4;
  using T = cgc::path::RecordTarget;
  // Height 0.65 on the contact branch: reached after the jump-in lands (at 0.66).
  opt.record = {T{T::Quantity::a, 0.65, T::Branch::any, "a"}};
  cgc::path::PathFollower path(sys, opt);
  REQUIRE(path.setup() == 0);
  int recorded = 0;
  REQUIRE(path.run([](const cgc::path::PathPoint&) { return 0; },
                   [&](const T&, const cgc::path::PathPoint& p, Vec) {
                     CHECK(p.a == Approx(0.65).margin(opt.record_tol));
                     return ++recorded, 0;
                   }) == 0);
  CAPTURE(path.diagnosis());
  REQUIRE(path.completed());
  CHECK(recorded == 1);
  const double z_in = limit_height(0.891, 3.0), z_off = limit_height(0.766, 0.891);
  // Every state an equilibrium (as in the first test) on a stable branch: above the jump-in
  // height or below the pull-off height, never between them.
  for (const cgc::path::PathPoint& p : path.path()) {
    CAPTURE(p.u, p.a);
    CHECK(std::abs(u_of_height(p.a) - p.u) < 3e-8);
    CHECK((p.a >= z_in || p.a <= z_off));
    CHECK(p.stable);
  }
  const auto jumps = path.jumps();
  REQUIRE(jumps.size() == 2);
  CHECK(jumps[0].kind == cgc::path::Jump::Kind::jump_in);
  CHECK(jumps[1].kind == cgc::path::Jump::Kind::pull_off);
  // Each jump leaves from the last stable state before its limit point, which lies at most
  // jump_du beyond it; Newton on the quadratic fold converges right up to the limit point
  // (from outside the two nearby roots it goes to the nearer one), so nothing is lost before.
  CHECK(jumps[0].u <= u_of_height(z_in));
  CHECK(jumps[0].u > u_of_height(z_in) - opt.jump_du);
  CHECK(jumps[1].u >= u_of_height(z_off));
  CHECK(jumps[1].u < u_of_height(z_off) + opt.jump_du);
  // P at the limit point: the last two states extrapolate it along their softening lambda, here
  // k - T'(z) for every mass (the stiffness is diagonal), computed by the follower by inverse
  // iteration from the tangent.
  cgc::model::InteractionLaw law;
  for (size_t i = 0; i < 2; ++i) {
    const cgc::path::Jump& j = jumps[i];
    const auto& pts = path.path();
    const auto last = std::find_if(pts.begin(), pts.end(), [&](const cgc::path::PathPoint& p) { return p.u == j.u; });
    REQUIRE(last != pts.end());
    REQUIRE(last != pts.begin());
    const cgc::path::PathPoint &p1 = *(last - 1), &p2 = *last;
    const double l1 = k - cgc::model::surface_traction(law, p1.a).derivative;
    const double l2 = k - cgc::model::surface_traction(law, p2.a).derivative;
    const double P_f = cgc::model::surface_traction(law, i == 0 ? z_in : z_off).value;
    CAPTURE(i, p1.u, p2.u, j.P_from - P_f, j.P_limit - P_f);
    // Against the same extrapolation with the exact lambda of the states' heights. The
    // follower's lambda is that of the Jacobian at Newton's last iterate, a correction away from
    // the state, where lambda itself is small: measured 7e-6 and 1.2e-6 apart, against the last
    // state's errors of 1.9e-3 and 4.9e-4 (a tenth of which is the margin).
    const double P_exact_lambda = p2.P - l2 * (p1.P - p2.P) / (l1 - l2);
    CHECK(j.P_limit == Approx(P_exact_lambda).margin(0.1 * std::abs(j.P_from - P_f)));
    // The extrapolation's error is of second order in the states' distance from the limit
    // point, the last state's own of first (P ~ sqrt of the distance in u): measured 1.2e-5
    // against 1.9e-3 at the jump-in (the states 1.8e-5 and 1.2e-4 in u from it), 9.5e-5
    // against 4.9e-4 at the pull-off (7.0e-5 and 3.9e-4).
    CHECK(std::abs(j.P_limit - P_f) < 0.25 * std::abs(j.P_from - P_f));
  }
  // The landings: in contact after the jump-in, far away after the pull-off.
  CHECK(jumps[0].a_to < z_off);
  CHECK(jumps[1].a_to > z_in);
}

TEST_CASE("the least force between states is located to minimum_du, traced and as the experiment") {
  // P = T(z) is least where T'(z) = 0, at z_m below the pull-off height (a stable contact
  // state). The traced path passes it on approach and on retraction. The experiment only on
  // retraction (its jump-in lands below z_m), and with the springs stiffened 4 times: with k the
  // pull-off comes 3e-3 in u after z_m, closer than the states, and the minimum is then not
  // bracketed by states (the jump leaves before a state past it). Located to du = 1e-6 (within
  // 2e-6 in u, and |dz/du| = 1 / |-1 + T'/k| <= 1 at z_m) P is T(z_m) to
  // |T''| (2e-6)^2 / 2 = 1.2e-10 (|T''| < 61 there), and z is z_m to 2e-6 plus Newton's 2e-8
  // (first test); the states, 0.02 or 0.005 apart, miss it by up to |T''| (0.01)^2 / 2 = 3e-3.
  const double z_m = limit_height(0.7, 0.766, 0.0);
  cgc::model::InteractionLaw law;
  const double P_m = cgc::model::surface_traction(law, z_m).value;
  for (auto following : {cgc::path::PathOptions::Following::trace, cgc::path::PathOptions::Following::jump}) {
    const bool trace = following == cgc::path::PathOptions::Following::trace;
    CAPTURE(trace);
    const double stiffness = trace ? k : 4 * k;
    SpringsOnWall sys(3, stiffness);
    cgc::path::PathOptions opt = springs_path(0.02, trace ? 0.02 : 0.005);
    opt.following = following;
    opt.limit_ds = std::min(opt.limit_ds, opt.ds_max);  // (traced paths only)
    opt.minimum_du = 1e-6;
    cgc::path::PathFollower path(sys, opt);
    REQUIRE(path.setup() == 0);
    REQUIRE(path.run([](const cgc::path::PathPoint&) { return 0; },
                     [](const cgc::path::RecordTarget&, const cgc::path::PathPoint&, Vec) { return 0; }) == 0);
    REQUIRE(path.completed());
    const auto& minima = path.minima();
    REQUIRE(minima.size() == (trace ? 2u : 1u));
    for (const cgc::path::PathPoint& m : minima) {
      CAPTURE(m.u, m.a, m.P - P_m);
      CHECK(std::abs(m.P - P_m) < 2e-10);
      CHECK(std::abs(m.a - z_m) < 2.1e-6);
      CHECK(std::abs(u_of_height(m.a, stiffness) - m.u) < 3e-8);  // an equilibrium
      CHECK(m.newton_its > 0);
    }
    CHECK(minima.back().retracting);
    // The states themselves stay above the located minimum.
    for (const cgc::path::PathPoint& p : path.path()) CHECK(p.P >= minima.back().P);
  }
}

namespace {
// The springs, counting their Jacobian evaluations: one per Newton iteration of any solve, the
// iterations that failed or were rejected included, and one per relaxation damping
// (JumpStrategy: the stiffness diagonal at the start).
class CountedSprings : public SpringsOnWall {
public:
  using SpringsOnWall::SpringsOnWall;
  PetscErrorCode jacobian(Vec x, double u, Mat J, PetscInt col_u, bool* dom) override {
    ++evaluations;
    return SpringsOnWall::jacobian(x, u, J, col_u, dom);
  }
  PetscErrorCode pattern(Vec x, double u, Mat pre, PetscInt col_u) override {  // (not counted)
    bool dom = false;
    return SpringsOnWall::jacobian(x, u, pre, col_u, &dom);
  }
  long evaluations = 0;
};
}  // namespace

TEST_CASE("every Newton iteration a path spends is charged to the state it led to, rejected tries included") {
  // The cost reported per state (curve.csv's newton_its, summary.json's sum) must be what the
  // path spent: the halved static steps that locate a limit point, the shortened steps of the
  // trace, the regula falsi steps that land on a target, the static step before a relaxation.
  // Independent count: the system's Jacobian evaluations (a Newton iteration evaluates one, a
  // tangent solve none). Exact: both are integers counted per iteration.
  for (auto following : {cgc::path::PathOptions::Following::trace, cgc::path::PathOptions::Following::jump}) {
    const bool trace = following == cgc::path::PathOptions::Following::trace;
    CAPTURE(trace);
    CountedSprings sys(3);
    cgc::path::PathOptions opt = springs_path(0.02, trace ? 0.02 : 0.05);
    opt.following = following;
    opt.limit_ds = 4e-4;
    opt.jump_du = 1e-4;
    opt.minimum_du = 1e-6;
    using T = cgc::path::RecordTarget;
    opt.record = {T{T::Quantity::a, 0.65, T::Branch::any, "a"}};
    cgc::path::PathFollower path(sys, opt);
    REQUIRE(path.setup() == 0);
    REQUIRE(path.run([](const cgc::path::PathPoint&) { return 0; },
                     [](const T&, const cgc::path::PathPoint&, Vec) { return 0; }) == 0);
    REQUIRE(path.completed());
    long charged = 0;
    for (const cgc::path::PathPoint& p : path.path()) charged += p.newton_its;
    for (const cgc::path::PathPoint& m : path.minima()) charged += m.newton_its;
    const long damping = trace ? 0 : 1;
    CAPTURE(charged, sys.evaluations, path.path().size());
    CHECK(charged == sys.evaluations - damping);
  }
}

TEST_CASE("a checkpoint resumes into a run that records more targets, appended after its own") {
  // A newer app may add a state to record; an older checkpoint then resumes with the new
  // target unrecorded, and the path records it where it crosses it.
  SpringsOnWall sys(3);
  cgc::path::PathOptions opt = springs_path(0.02, 0.05);
  auto no_point = [](const cgc::path::PathPoint&) { return PetscErrorCode(0); };
  auto no_state = [](const cgc::path::RecordTarget&, const cgc::path::PathPoint&, Vec) { return PetscErrorCode(0); };
  cgc::path::PathOptions first_part = opt;
  first_part.max_steps = 5;
  cgc::path::PathCheckpoint cp;
  {
    cgc::path::PathFollower part(sys, first_part);
    REQUIRE(part.setup() == 0);
    REQUIRE(part.run(no_point, no_state) == 0);
    REQUIRE(part.checkpoint(&cp) == 0);
  }
  REQUIRE(cp.recorded.empty());
  using T = cgc::path::RecordTarget;
  opt.record = {T{T::Quantity::u, 1.0, T::Branch::any, "u = 1"}};
  cgc::path::PathFollower rest(sys, opt);
  REQUIRE(rest.setup() == 0);
  REQUIRE(rest.resume(cp) == 0);
  int recorded = 0;
  REQUIRE(rest.run(no_point, [&](const T&, const cgc::path::PathPoint& p, Vec) {
    CHECK(p.u == Approx(1.0).margin(opt.record_tol));
    return ++recorded, PetscErrorCode(0);
  }) == 0);
  CHECK(rest.completed());
  CHECK(recorded == 1);
  // The other way round, a checkpoint with a target this run does not have, is refused.
  cgc::path::PathCheckpoint more = cp;
  more.recorded = {false, false};
  cgc::path::PathFollower other(sys, opt);
  REQUIRE(other.setup() == 0);
  PetscPushErrorHandler(PetscReturnErrorHandler, nullptr);
  CHECK(other.resume(more) != 0);
  PetscPopErrorHandler();
}

TEST_CASE("a stop signal ends the path after the state it is on, on every rank") {
  // Rank 0 alone is signalled while the third state is accepted; both ranks stop there (else
  // the other would wait in a collective operation), and the run ends as one that did not
  // complete, its states kept.
  int rank;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  cgc::catch_stop_signals();
  for (auto following : {cgc::path::PathOptions::Following::trace, cgc::path::PathOptions::Following::jump}) {
    SpringsOnWall sys(3);
    cgc::path::PathOptions opt = springs_path(0.02, 0.05);
    opt.following = following;
    cgc::path::PathFollower path(sys, opt);
    REQUIRE(path.setup() == 0);
    int points = 0;
    REQUIRE(path.run(
                [&](const cgc::path::PathPoint&) {
                  if (++points == 3 && rank == 0) std::raise(SIGUSR1);
                  return 0;
                },
                [](const cgc::path::RecordTarget&, const cgc::path::PathPoint&, Vec) { return 0; }) == 0);
    cgc::forget_stop_request();
    CAPTURE(path.diagnosis());
    CHECK(!path.completed());
    CHECK(path.diagnosis().rfind("stopped by a signal", 0) == 0);
    CHECK(path.path().size() == 3);
  }
}

TEST_CASE("a path resumed from a checkpoint goes on as if it had not stopped") {
  // A run stopped by max_steps at state m, its checkpoint handed to a new follower: the resumed
  // run's states are the uninterrupted run's, before the jump-in, on the contact branch and
  // after the turn, traced and followed as the experiment. The same factorisations see the same
  // matrices, so the states agree to rounding (1e-12: a fresh matrix assembles its entries in
  // another order than one kept since the start).
  // The quadratic prediction needs the state before the last one, which the checkpoint keeps.
  const auto prediction = GENERATE(cgc::path::PathOptions::Prediction::tangent, cgc::path::PathOptions::Prediction::quadratic);
  for (auto following : {cgc::path::PathOptions::Following::trace, cgc::path::PathOptions::Following::jump}) {
    cgc::path::PathOptions opt = springs_path(0.02, 0.05);
    opt.following = following;
    opt.prediction = prediction;
    opt.minimum_du = 1e-6;  // the located minima (traced: two) are part of the checkpoint too
    auto no_point = [](const cgc::path::PathPoint&) { return PetscErrorCode(0); };
    auto no_state = [](const cgc::path::RecordTarget&, const cgc::path::PathPoint&, Vec) { return PetscErrorCode(0); };
    SpringsOnWall sys(3);
    cgc::path::PathFollower whole(sys, opt);
    REQUIRE(whole.setup() == 0);
    REQUIRE(whole.run(no_point, no_state) == 0);
    REQUIRE(whole.completed());
    const auto& ref = whole.path();
    const int n = static_cast<int>(ref.size());
    for (int m : {3, n / 2, n - 4}) {
      CAPTURE(static_cast<int>(following), static_cast<int>(prediction), m, n);
      cgc::path::PathOptions first_part = opt;
      first_part.max_steps = m;
      cgc::path::PathCheckpoint cp;
      {
        cgc::path::PathFollower part(sys, first_part);
        REQUIRE(part.setup() == 0);
        REQUIRE(part.run(no_point, no_state) == 0);
        REQUIRE(!part.completed());
        REQUIRE(part.checkpoint(&cp) == 0);
      }
      REQUIRE(cp.path.size() == static_cast<size_t>(m));
      cgc::path::PathFollower rest(sys, opt);
      REQUIRE(rest.setup() == 0);
      REQUIRE(rest.resume(cp) == 0);
      int settled = 0;
      REQUIRE(rest.run(no_point, no_state, [&] { return ++settled, PetscErrorCode(0); }) == 0);
      CHECK(rest.completed());
      REQUIRE(rest.path().size() == ref.size());
      CHECK(settled == n - m - 1);  // after each new state but the last (the run then ends)
      for (int i = 0; i < n; ++i) {
        CAPTURE(i);
        CHECK(rest.path()[i].u == Approx(ref[i].u).margin(1e-12));
        CHECK(rest.path()[i].P == Approx(ref[i].P).margin(1e-12));
        CHECK(rest.path()[i].retracting == ref[i].retracting);
      }
      CHECK(rest.jumps().size() == whole.jumps().size());
      REQUIRE(rest.minima().size() == whole.minima().size());
      if (following == cgc::path::PathOptions::Following::trace) REQUIRE(!rest.minima().empty());  // (previous test)
      for (size_t i = 0; i < rest.minima().size(); ++i) CHECK(rest.minima()[i].P == Approx(whole.minima()[i].P).margin(1e-12));
    }
  }
}

TEST_CASE("the quadratic prediction is exact to second order along a known curve") {
  // A curve in the plane of the metric's deformation (a, b) = (z + u, u) of SpringsOnWall (its
  // rigid motion is -1 per unit u on every z, its weights 1/n on z and 1 on u, so the plane is
  // Euclidean): b = a^2 / 2 + q a^3, passing the origin with the tangent (1, 0). From the states
  // at a = 0 and a = -h, the prediction at s along the tangent lies at a = s (its correction is
  // normal to the tangent) and b = s^2 (1/2 - q h): it misses the curve by exactly q s^2 (s + h),
  // third order, and reproduces a parabola (q = 0) exactly; along the tangent alone it misses
  // by s^2 / 2 + q s^3. Compared to roundoff (the entries are of order 1).
  SpringsOnWall sys(2);
  cgc::path::BorderedLayout layout;
  REQUIRE(cgc::path::BorderedLayout::around(PETSC_COMM_WORLD, sys.template_vector(), &layout) == 0);
  cgc::path::Metric metric;
  REQUIRE(metric.setup(layout, sys) == 0);
  cgc::OwnedVec Xk, T, before, out;
  for (cgc::OwnedVec* v : {&Xk, &T, &before, &out}) REQUIRE(layout.create(v) == 0);
  auto point = [&](Vec X, double a, double b) {  // X with the deformation (a, b)
    VecSet(X, a - b);
    return layout.set_u(X, b);
  };
  auto deformation = [&](Vec X, double* a, double* b) {
    REQUIRE(layout.component(X, 0, a) == 0);
    REQUIRE(layout.get_u(X, b) == 0);
    *a += *b;
  };
  for (double q : {0.0, 0.7}) {
    const double h = 0.1;
    REQUIRE(point(Xk, 0.0, 0.0) == 0);
    REQUIRE(point(T, 1.0, 0.0) == 0);
    REQUIRE(point(before, -h, h * h / 2 - q * h * h * h) == 0);
    double t_norm;
    REQUIRE(metric.norm(T, &t_norm) == 0);
    CHECK(t_norm == Approx(1.0).margin(1e-15));  // (a unit tangent, as the follower's)
    for (auto kind : {cgc::path::Predictor::Kind::tangent, cgc::path::Predictor::Kind::quadratic}) {
      cgc::path::Predictor predictor;
      REQUIRE(predictor.setup(Xk) == 0);
      REQUIRE(predictor.bend(kind, 0.9, metric, Xk, T, before) == 0);
      CHECK(predictor.curved() == (kind == cgc::path::Predictor::Kind::quadratic));
      for (double s : {0.05, 0.1, 0.15}) {
        CAPTURE(q, s, static_cast<int>(kind));
        REQUIRE(predictor.predict(s, Xk, T, out) == 0);
        double a, b;
        deformation(out, &a, &b);
        CHECK(a == Approx(s).margin(1e-14));
        const double on_curve = s * s / 2 + q * s * s * s;
        const double miss = kind == cgc::path::Predictor::Kind::quadratic ? q * s * s * (s + h) : on_curve;
        CHECK(on_curve - b == Approx(miss).margin(1e-14));
      }
    }
    // A state before that lies off the tangent's line by more than the turn limit (here 45
    // degrees, cos 0.71 < 0.9) says nothing about the path ahead: the prediction is the tangent's.
    REQUIRE(point(before, -h, h) == 0);
    cgc::path::Predictor predictor;
    REQUIRE(predictor.setup(Xk) == 0);
    REQUIRE(predictor.bend(cgc::path::Predictor::Kind::quadratic, 0.9, metric, Xk, T, before) == 0);
    CHECK_FALSE(predictor.curved());
  }
}

namespace {
// The springs with their height observed in steps of 0.1, as a contact radius is on a mesh
// (it moves node by node): a value between two steps is crossed but never landed on.
class SteppedHeight : public SpringsOnWall {
public:
  using SpringsOnWall::SpringsOnWall;
  PetscErrorCode observe(Vec x, double u, cgc::assembly::Observation* obs) override {
    PetscFunctionBeginUser;
    PetscCall(SpringsOnWall::observe(x, u, obs));
    obs->a = 0.1 * std::floor(10 * obs->a);
    PetscFunctionReturn(0);
  }
};
}  // namespace

TEST_CASE("a target inside a jump of its quantity is passed unrecorded, traced and as the experiment") {
  // Before the fix the experiment's path repeated the step at jump_du forever (the hard-case
  // matrix's sphere at gamma_W = 2.17, -path jump: a record_a target between two nodes).
  using F = cgc::path::PathOptions::Following;
  for (F following : {F::trace, F::jump}) {
    SteppedHeight sys(2);
    cgc::path::PathOptions opt = springs_path(0.02, 0.05);
    opt.following = following;
    using T = cgc::path::RecordTarget;
    opt.record = {T{T::Quantity::a, 3.05, T::Branch::any, "a"}};  // between the steps 3.0 and 3.1
    cgc::path::PathFollower path(sys, opt);
    REQUIRE(path.setup() == 0);
    int recorded = 0;
    REQUIRE(path.run([](const cgc::path::PathPoint&) { return 0; },
                     [&](const T&, const cgc::path::PathPoint&, Vec) { return ++recorded, 0; }) == 0);
    CAPTURE(following == F::trace ? "trace" : "jump", path.diagnosis());
    CHECK(path.completed());
    CHECK(recorded == 0);
    bool above = false, below = false;  // (the path went through the target's height)
    for (const auto& p : path.path()) {
      above = above || p.a > 3.05;
      below = below || p.a < 3.05;
    }
    CHECK((above && below));
  }
}
