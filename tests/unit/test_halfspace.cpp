// Tests of the half-space oracle (cgc/model/halfspace.hpp, halfspace_path.hpp). References
// derived here independently: the ring influence by GSL quadrature of the Boussinesq ring-load
// kernel (K by the arithmetic-geometric mean, not GSL's elliptic integrals), Hertz with the
// repulsive wall alone, the DMT (2 pi R dgamma) and JKR (1.5 pi R dgamma) limits of the pull-off
// as the Tabor parameter shrinks and grows, ring refinement, and the load as the integral of the
// traction of the interpolated gap.
#include <catch2/catch.hpp>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_spline.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include "cgc/core/math.hpp"
#include "cgc/model/halfspace.hpp"
#include "cgc/model/halfspace_path.hpp"
#include "cgc/model/law.hpp"
#include "cgc/model/maugis.hpp"
#include "cgc/scene/halfspace_scene.hpp"
#include "relative_error.hpp"

namespace {
namespace hs = cgc::model::halfspace;
using cgc::pi;
using cgc::fixtures::rel_error;
using cgc::model::InteractionLaw;

// GSL adaptive quadrature over the pieces between `points` (QAGP: integrable singularities at
// the break points).
double integrate(std::function<double(double)> f, std::vector<double> points, double epsrel) {
  gsl_set_error_handler_off();
  std::unique_ptr<gsl_integration_workspace, decltype(&gsl_integration_workspace_free)> ws(
      gsl_integration_workspace_alloc(2000), &gsl_integration_workspace_free);
  gsl_function fn{[](double x, void* p) { return (*static_cast<std::function<double(double)>*>(p))(x); }, &f};
  double value = 0, error = 0;
  const int status = gsl_integration_qagp(&fn, points.data(), points.size(), 0.0, epsrel, 2000, ws.get(), &value, &error);
  CAPTURE(points);
  REQUIRE(status == GSL_SUCCESS);
  return value;
}

// K(k) from the complementary modulus k' by the arithmetic-geometric mean, K = pi / (2 AGM(1, k')):
// exact near k = 1, where the ring-load kernel has its logarithm.
double ellint_K_complementary(double k_prime) {
  double x = 1.0, y = k_prime;
  while (std::abs(x - y) > 1e-15 * x) {
    const double m = 0.5 * (x + y);
    y = std::sqrt(x * y);
    x = m;
  }
  return pi / (2 * x);
}

// Boussinesq for a ring of radius t carrying unit pressure per unit radius, seen at radius rho
// (times E*): (4/pi) t K(k)/(rho + t), k' = |rho - t|/(rho + t).
double ring_kernel(double rho, double t) {
  return 4.0 / pi * t * ellint_K_complementary(std::abs(rho - t) / (rho + t)) / (rho + t);
}

// The law at r0 = w0 = 1, and the E* that gives Tabor's parameter mu at radius R.
double modulus_for_tabor(double mu, double R) {
  const InteractionLaw law;
  const double dg = cgc::model::work_of_adhesion(law), z0 = cgc::model::equilibrium_gap(law);
  return std::sqrt(R * dg * dg / (mu * mu * mu * z0 * z0 * z0));
}

hs::HalfSpace paraboloid(double R, const InteractionLaw& law, double E_star, int rings, double fine) {
  hs::Profile p;
  p.shape = hs::Profile::Shape::paraboloid;
  p.R1 = R;
  return hs::HalfSpace(p, law, E_star, hs::graded_rings(rings, fine * R, 3 * R));
}

// The least load along the path from u_start until the contact radius reaches JKR's at zero
// load (past the pull-off at every mu), over pi R dgamma.
struct Pulloff {
  double Pbar;
  size_t limit_points;
};
Pulloff reduced_pulloff(double mu, int rings, double u_start) {
  const double R = 100.0, E_star = modulus_for_tabor(mu, R);
  const InteractionLaw law;
  const hs::HalfSpace s = paraboloid(R, law, E_star, rings, 0.3);
  hs::TraceOptions o;
  o.u_start = u_start;
  o.ds_max = 0.5;
  o.a_end = std::cbrt(9 * pi * cgc::model::work_of_adhesion(law) * R * R / (8 * E_star));
  const hs::Trace t = hs::trace_path(s, o);
  REQUIRE(t.completed);
  const double P = hs::least_load(s, t, o.tolerance).P;
  return {-P / (pi * R * cgc::model::work_of_adhesion(law)), hs::limit_points(s, t, o.tolerance).size()};
}
}  // namespace

TEST_CASE("halfspace: the ring influence is the Boussinesq ring-load kernel integrated over the ring", "[halfspace]") {
  const hs::Rings rings = hs::graded_rings(60, 20.0, 50.0);
  const double E_star = 0.7;
  const Eigen::MatrixXd C = hs::influence_matrix(rings, E_star);
  for (auto [i, j] : std::vector<std::pair<int, int>>{{0, 0}, {7, 7}, {7, 8}, {8, 7}, {30, 2}, {2, 30}, {55, 10}, {10, 59}, {59, 59}}) {
    CAPTURE(i, j);
    const double rho = rings.centre[i], lo = rings.edge[j], hi = rings.edge[j + 1];
    std::vector<double> points{lo, hi};
    if (rho > lo && rho < hi) points.insert(points.begin() + 1, rho);
    const double reference = integrate([rho](double t) { return ring_kernel(rho, t); }, points, 1e-13) / E_star;
    // Quadrature to 1e-13; the closed form subtracts two discs, whose displacements are up to
    // rho/width ~ 100 times the ring's: 1e-13 is left of double precision.
    CHECK(rel_error(C(i, j), reference, 0.0) < 1e-11);
  }
  // Two closed forms of a uniform disc (Johnson §3.4): 2a at its centre, a^2/rho far away (a
  // point load P/(pi E* rho) of P = pi a^2).
  CHECK(rel_error(hs::disc_displacement(0.0, 3.0), 6.0, 0.0) < 1e-15);
  CHECK(rel_error(hs::disc_displacement(3e4, 3.0), 9.0 / 3e4, 0.0) < 1e-8);  // (next term (a/rho)^2 / 8)
}

TEST_CASE("halfspace: the rings are one C1 map, halved by doubling n", "[halfspace]") {
  const hs::Rings coarse = hs::graded_rings(40, 10.0, 60.0), fine = hs::graded_rings(80, 10.0, 60.0);
  for (int j = 0; j <= 40; ++j) CHECK(std::abs(fine.edge[2 * j] - coarse.edge[j]) < 1e-12 * 60.0);
  // Equal widths up to the fine radius (0.8 n rings), the outer edge; the map is C1 there, so
  // the step in width from one ring to the next is O(1/n): it halves as n doubles.
  CHECK(std::abs(coarse.edge[32] - 10.0) < 1e-12);
  CHECK(std::abs(coarse.edge[31] - coarse.edge[30] - 10.0 / 32) < 1e-12);
  CHECK(coarse.edge.back() == 60.0);
  const auto step = [](const hs::Rings& r, int j) { return (r.edge[j + 1] - r.edge[j]) / (r.edge[j] - r.edge[j - 1]) - 1; };
  CHECK(step(fine, 64) < 0.55 * step(coarse, 32));
  double area = 0;
  for (double A : coarse.area) area += A;
  CHECK(rel_error(area, pi * 3600.0, 0.0) < 1e-13);
}

TEST_CASE("halfspace: the profiles and the truncated attraction in closed form", "[halfspace]") {
  hs::Profile two;
  two.R1 = 30.0, two.R2 = 60.0;
  CHECK(rel_error(two.R(), 20.0, 0.0) < 1e-15);
  CHECK(two.extent() == 30.0);
  CHECK(rel_error(two.gap(12.0), 30.0 - std::sqrt(900.0 - 144.0) + 60.0 - std::sqrt(3600.0 - 144.0), 0.0) < 1e-14);
  two.shape = hs::Profile::Shape::paraboloid;
  CHECK(rel_error(two.gap(12.0), 144.0 / 40.0, 0.0) < 1e-15);
  // For the paraboloid 2 pi rho drho = 2 pi R dg: the load beyond rho_m at approach u is
  // 2 pi R times the interaction energy per area at the gap there (law.hpp, surface_energy).
  InteractionLaw law;
  const hs::HalfSpace s = paraboloid(50.0, law, 1.0, 60, 0.5);
  const double u = 0.3, g = 150.0 * 150.0 / 100.0 - u;
  CHECK(rel_error(hs::truncated_load(s, u), 2 * pi * 50.0 * cgc::model::surface_energy(law, g), 0.0) < 1e-7);
}

TEST_CASE("halfspace: Hertz is recovered with the repulsive wall alone", "[halfspace]") {
  // R = 200 r0, E* = 1, a wall T = (pi w0/45) (r0/h)^9 with w0 = 1e-5 E r0: at delta ~ 15 r0 the
  // contact radius is ~ 55 r0 >> r0.
  const double R = 200.0, E_star = 1.0;
  InteractionLaw wall;
  wall.w0 = 1e-5;
  wall.attraction = false;
  const hs::HalfSpace s = paraboloid(R, wall, E_star, 200, 0.5);
  hs::TraceOptions o;
  o.u_start = -2.0;
  o.ds_max = 0.5;
  o.u_end = 15.0;
  const hs::Trace t = hs::trace_path(s, o);
  REQUIRE(t.completed);
  int checked = 0;
  for (const hs::PathState& st : t.states) {
    const double delta = st.u + st.h(0);  // Hertz's approach: the displacement at the centre, w(0) = u + h(0)
    if (delta < 5.0) continue;
    CAPTURE(st.u, delta);
    const double P_hertz = 4.0 / 3.0 * E_star * std::sqrt(R) * std::pow(delta, 1.5);
    // The wall is a gap h(p) = (pi w0/(45 p))^(1/9) that grows from the centre toward the edge:
    // an extra profile of at most Dh, its growth out to 0.95 a (Hertz p = 0.31 p0 there),
    // which blunts the sphere. So P >= P_hertz(delta) and P <= P_hertz(delta + Dh), i.e.
    // within 1.5 Dh/delta; a changes half as much as delta (a^2 = R delta), and the radius
    // sqrt(3P/(2 pi p0)) of the Hertz pressure with this P and centre pressure p0 as much again.
    const double Dh = st.h(0) * (std::pow(0.31, -1.0 / 9.0) - 1.0);
    CHECK(st.P >= P_hertz);
    CHECK(st.P / P_hertz - 1 <= 1.5 * Dh / delta);
    const double a_of_P = std::cbrt(3 * st.P * R / (4 * E_star));
    const double a_of_p0 = std::sqrt(3 * st.P / (2 * pi * s.traction(st.h)(0)));
    CHECK(std::abs(a_of_p0 / a_of_P - 1) <= Dh / delta);
    ++checked;
  }
  CHECK(checked >= 10);
}

TEST_CASE("halfspace: the pull-off tends to DMT's 2 pi R dgamma as the Tabor parameter shrinks", "[halfspace]") {
  // mu = 0.1, 0.05, 0.025: the sphere stays nearly rigid, and for a rigid paraboloid the force
  // is exactly 2 pi R times the energy per area at the central gap (Derjaguin), at most 2 pi R
  // dgamma. The deformation lowers it by a power of mu, so each halving of mu divides the
  // shortfall by the same factor.
  std::vector<double> P;
  for (double mu : {0.1, 0.05, 0.025}) {
    const Pulloff p = reduced_pulloff(mu, 200, -3.0);
    CHECK(p.limit_points == 0);  // (no hysteresis in the DMT regime)
    CHECK(p.Pbar < 2.0);
    P.push_back(p.Pbar);
  }
  // Observed order of the approach, and the limit by Aitken's extrapolation of the three.
  const double d1 = P[1] - P[0], d2 = P[2] - P[1], order = std::log2(d1 / d2);
  const double limit = P[2] + d2 * d2 / (d1 - d2);
  CAPTURE(P, order, limit);
  CHECK(order > 1.2);
  CHECK(order < 1.8);
  // The rings' own error in each value: 2e-4 between 100 and 200 rings (measured), and less in
  // the extrapolation, which weights the values by at most 1 + 1/(2^1.2 - 1).
  CHECK(std::abs(limit - 2.0) < 5e-4);
}

TEST_CASE("halfspace: the pull-off tends to JKR's 1.5 pi R dgamma as the Tabor parameter grows", "[halfspace]") {
  // mu = 1, 2, 3 (E* = 19, 6.7, 3.7 w0/r0, R = 100 r0): the cohesive zone narrows toward the
  // JKR crack tip; the rings must resolve it (150 rings: 0.25 r0, two limit points of u).
  std::vector<double> excess, maugis_gap;
  for (auto [mu, rings] : std::vector<std::pair<double, int>>{{1.0, 100}, {2.0, 100}, {3.0, 150}}) {
    const Pulloff p = reduced_pulloff(mu, rings, -12.0);
    CHECK(p.limit_points == 2);  // (one hysteresis loop: jump-in and pull-off)
    excess.push_back(p.Pbar - 1.5);
    // Maugis at the lambda the law implies (sigma0 = its maximum tension, the same dgamma).
    const double lambda = cgc::model::maugis::implied_lambda(InteractionLaw{}, 100.0, modulus_for_tabor(mu, 100.0));
    maugis_gap.push_back(std::abs(p.Pbar + cgc::model::maugis::load_control_pulloff(lambda).state.Pbar));
  }
  CAPTURE(excess, maugis_gap);
  // Above JKR and falling at least as fast as 1/mu: mu (Pbar - 1.5) does not grow.
  CHECK(excess[0] > 0);
  CHECK(excess[1] * 2.0 <= excess[0]);
  CHECK(excess[2] * 3.0 <= excess[1] * 2.0);
  CHECK(excess[2] > 0);
  // The smooth law and the Dugdale zone meet in the limit: their difference shrinks too.
  CHECK(maugis_gap[1] < maugis_gap[0]);
  CHECK(maugis_gap[2] < maugis_gap[1]);
}

namespace {
// The sphere scene's defaults (data/sphere.yaml, nu = 0: E* = E/2; gamma_L = 52.5, gamma_W = 11.55)
// on n rings, 80 % of them within 0.3 R0, traced past the load-control pull-off (a = 0.12 R0).
struct Refinement {
  int rings;
  double P_min, u_jump_in, P_pulloff;  // least load; the two limit points of u
  double P_quadrature;                 // the load as the integral of T(h(rho)), h interpolated
};

// int 2 pi rho T(h(rho)) drho with h the cubic spline through the collocation values (mirrored
// about the axis, where h is even in rho), out to the last collocation radius; the last half
// ring, at a gap of nearly R0, adds T there times its area.
double load_by_quadrature(const hs::HalfSpace& s, const Eigen::VectorXd& h) {
  const hs::Rings& r = s.rings();
  std::vector<double> x{-r.centre[0]}, y{h(0)};
  for (int i = 0; i < s.size(); ++i) x.push_back(r.centre[i]), y.push_back(h(i));
  std::unique_ptr<gsl_spline, decltype(&gsl_spline_free)> spline(gsl_spline_alloc(gsl_interp_cspline, x.size()), &gsl_spline_free);
  std::unique_ptr<gsl_interp_accel, decltype(&gsl_interp_accel_free)> acc(gsl_interp_accel_alloc(), &gsl_interp_accel_free);
  gsl_spline_init(spline.get(), x.data(), y.data(), x.size());
  const auto f = [&](double rho) {
    return 2 * pi * rho * cgc::model::surface_traction(s.law(), gsl_spline_eval(spline.get(), rho, acc.get())).value;
  };
  std::vector<double> points{0.0};
  for (int i = 0; i < s.size(); ++i) points.push_back(r.centre[i]);
  const double last = r.edge.back(), outer = r.centre.back();
  return integrate(f, points, 1e-12) + cgc::model::surface_traction(s.law(), h(s.size() - 1)).value * pi * (last - outer) * (last + outer);
}

const std::vector<Refinement>& refinements() {
  static const std::vector<Refinement> runs = [] {
    std::vector<Refinement> out;
    for (int n : {100, 200, 400}) {
      hs::Profile sphere;
      sphere.R1 = 52.5;
      const hs::HalfSpace s(sphere, cgc::model::scene_law(1.0 / 11.55, 1e300), 0.5, hs::graded_rings(n, 0.3 * 52.5, 52.5));
      hs::TraceOptions o;
      o.a_end = 0.2 * 52.5;
      const hs::Trace t = hs::trace_path(s, o);
      REQUIRE(t.completed);
      const std::vector<hs::PathState> limits = hs::limit_points(s, t, o.tolerance);
      REQUIRE(limits.size() == 2);
      const hs::PathState least = hs::least_load(s, t, o.tolerance);
      out.push_back({n, least.P, limits[0].u, limits[1].P, load_by_quadrature(s, least.h)});
    }
    return out;
  }();
  return runs;
}
}  // namespace

TEST_CASE("halfspace: ring refinement converges at second order", "[halfspace]") {
  const std::vector<Refinement>& r = refinements();
  // Piecewise-constant traction collocated at mid-ring: O(width^2) once the rings resolve the
  // law (0.2 r0 and finer here). Each quantity's successive differences shrink by 2^p.
  const std::vector<std::pair<const char*, double Refinement::*>> quantities{
      {"least load", &Refinement::P_min}, {"jump-in u", &Refinement::u_jump_in}, {"pull-off P", &Refinement::P_pulloff}};
  for (const auto& [name, q] : quantities) {
    const double d1 = r[1].*q - r[0].*q, d2 = r[2].*q - r[1].*q;
    CAPTURE(name, r[0].*q, r[1].*q, r[2].*q);
    const double order = std::log2(std::abs(d1 / d2));
    CHECK(order > 1.7);  // (measured: 2.0 to 2.05 for all three)
    CHECK(order < 2.3);
    // What is left at 400 rings (Richardson at the observed order) against the value.
    CHECK(std::abs(d2 / (std::pow(2.0, order) - 1)) < 1e-4 * std::abs(r[2].*q));
  }
}

TEST_CASE("halfspace: the load is the integral of 2 pi rho p over the surface", "[halfspace]") {
  // P = sum_j T(h_j) area_j is the midpoint rule of int 2 pi rho T(h(rho)) drho: at the pull-off
  // the two differ by the rule's O(width^2) error, which halves and halves again per doubling.
  const std::vector<Refinement>& r = refinements();
  std::vector<double> gap;
  for (const Refinement& x : r) gap.push_back(std::abs(x.P_quadrature / x.P_min - 1));
  CAPTURE(gap);
  CHECK(gap[0] < 1e-3);
  CHECK(gap[1] < gap[0] / 3);
  CHECK(gap[2] < gap[1] / 3);
}

namespace {
// The sphere scene's defaults at 150 rings within 0.3 R0 (rings of 0.13 r0), to a = 0.25 R0 (past
// the state with Maugis' load at a = 0.05 R0 beyond the least load, 0.22 R0), with the states
// Maugis has at a = 0.05 R0 and 0.1 R0 (tensile throughout: paired by load) and 0.186 R0 (r_s =
// 0.132 R0: paired by contact radius).
struct CoarseOracle {
  cgc::scene::HalfSpaceSceneOptions opt;
  cgc::scene::HalfSpaceScene scene;
  cgc::scene::HalfSpaceResults r;
};
const CoarseOracle& coarse_oracle() {
  static const CoarseOracle o = [] {
    cgc::scene::HalfSpaceSceneOptions opt;
    opt.rings = 150;
    opt.sphere.mesh.fine_extent = 0.3;
    opt.sphere.record_a = {0.05, 0.186, 0.1};
    opt.validate();
    cgc::scene::HalfSpaceScene scene = cgc::scene::halfspace_scene(opt);
    scene.trace.a_end = 0.25 * opt.sphere.R();
    cgc::scene::HalfSpaceResults r = cgc::scene::run_halfspace(scene);
    return CoarseOracle{opt, scene, std::move(r)};
  }();
  return o;
}
}  // namespace

TEST_CASE("halfspace scene: the located states are what they claim", "[halfspace]") {
  const cgc::scene::HalfSpaceScene& scene = coarse_oracle().scene;
  const cgc::scene::HalfSpaceResults& r = coarse_oracle().r;
  REQUIRE(r.trace.completed);
  REQUIRE(r.limit_points == 2);
  REQUIRE(r.jump_in);
  REQUIRE(r.jump_in_lands);
  REQUIRE(r.pulloff);
  REQUIRE(r.pulloff_lands);
  REQUIRE(r.recorded.size() == 3);
  REQUIRE(r.recorded[1]);
  REQUIRE(r.recorded[2]);
  const double tol = scene.trace.tolerance;
  // Every located state is an equilibrium (to the Newton tolerance, in r0).
  for (const hs::PathState* st : {&r.load_pulloff, &*r.jump_in, &*r.jump_in_lands, &*r.pulloff, &*r.pulloff_lands, &r.recorded[1]->state, &r.recorded[2]->state})
    CHECK(scene.system.residual(st->h, st->u).lpNorm<Eigen::Infinity>() <= tol);
  // Limit points of u in order (a maximum, then a minimum), and the experiment lands at their u:
  // from the jump-in on the stable contact branch, from the pull-off on the branch apart.
  CHECK(std::abs(r.jump_in->du) < 1e-9);
  CHECK(std::abs(r.pulloff->du) < 1e-9);
  CHECK(r.pulloff->u < r.jump_in->u);
  CHECK(std::abs(r.jump_in_lands->u - r.jump_in->u) < 1e-9);
  CHECK(r.jump_in_lands->stable());
  CHECK(r.jump_in_lands->folds == 2);
  CHECK(r.jump_in_lands->P < r.jump_in->P);  // (pulled in: more attraction)
  CHECK(std::abs(r.pulloff_lands->u - r.pulloff->u) < 1e-9);
  CHECK(r.pulloff_lands->folds == 0);
  CHECK(r.pulloff_lands->P > r.pulloff->P);
  // The least load is a stationary point of P on the stable contact branch, below every state.
  CHECK(std::abs(r.load_pulloff.dP) < 1e-9 * std::abs(r.load_pulloff.P));
  CHECK(r.load_pulloff.folds == 2);
  for (const hs::PathState& st : r.trace.states) CHECK(st.P >= r.load_pulloff.P);
}

TEST_CASE("halfspace scene: a state is paired on Maugis' branch and side of the least load, or not at all", "[halfspace]") {
  namespace mg = cgc::model::maugis;
  using T = cgc::path::RecordTarget;
  const CoarseOracle& o = coarse_oracle();
  const cgc::scene::HalfSpaceResults& r = o.r;
  REQUIRE(r.pulloff);
  REQUIRE(r.recorded.size() == 3);
  REQUIRE(r.at_maugis_u.size() == 3);
  const double R = o.opt.sphere.R(), gap = cgc::model::equilibrium_gap(o.scene.system.law());
  // Maugis' own classification: at lambda = 1.3 his approach delta(a) falls from the contact
  // edge (the edge is his jump-in) to its minimum (his displacement-controlled pull-off) and
  // rises beyond: rising, a state is on his contact branch; P(a) falls to his least load and
  // rises beyond.
  REQUIRE(mg::displacement_control_jump_in(o.scene.maugis.lambda()).where == mg::Where::contact_edge);
  const auto maugis = [&](size_t k) { return o.scene.maugis.at_contact_radius(o.opt.sphere.record_a[k] * R); };
  const auto slope = [&](size_t k) {
    return mg::slope(o.scene.maugis.lambda(), o.opt.sphere.record_a[k] * R / o.scene.maugis.length_scale());
  };
  for (size_t k = 0; k < 3; ++k) {
    const T& t = o.scene.record[k];
    CAPTURE(t.label);
    CHECK(t.branch == (slope(k).dDbar_dA > 0 ? T::Branch::contact : T::Branch::unstable));
    if (t.quantity == T::Quantity::P)
      CHECK(t.side == (slope(k).dPbar_dA < 0 ? T::Side::before_least_load : T::Side::beyond_least_load));
  }
  // a = 0.05 R0: tensile throughout, just past Maugis' displacement-controlled pull-off, before
  // his least load, by load.
  REQUIRE(maugis(0).r_s == 0);
  REQUIRE(o.scene.record[0].quantity == T::Quantity::P);
  REQUIRE(o.scene.record[0].branch == T::Branch::contact);
  REQUIRE(o.scene.record[0].side == T::Side::before_least_load);
  // The oracle's contact branch starts at its displacement-controlled pull-off and P falls along
  // it to the least load: P there lies between the two. Maugis' load lies above (his pull-off
  // is 9 % weaker), so no state on that part carries it, and none is paired -- not the state
  // with that load beyond the least load (a = 0.22 R0), nor the one on the unstable branch.
  CHECK(maugis(0).P > r.pulloff->P);
  CHECK_FALSE(r.recorded[0]);
  // Nor at his approach: it lies below the pull-off's u, where the contact branch starts.
  CHECK(maugis(0).delta - gap < r.pulloff->u);
  CHECK_FALSE(r.at_maugis_u[0]);
  // a = 0.186 R0: by r_s on the contact branch (folds: the limit points of u passed, exactly);
  // at Maugis' u on it too, beyond the least load as his state is (P rising along the path).
  REQUIRE(r.recorded[1]);
  CHECK(r.recorded[1]->state.a == Approx(maugis(1).r_s).margin(1e-8 * R));
  CHECK(r.recorded[1]->state.folds == 2);
  REQUIRE(r.at_maugis_u[1]);
  CHECK(r.at_maugis_u[1]->state.u == Approx(maugis(1).delta - gap).margin(1e-8 * R));
  CHECK(r.at_maugis_u[1]->state.folds == 2);
  CHECK(r.at_maugis_u[1]->state.dP > 0);
  CHECK(slope(1).dPbar_dA > 0);
  // a = 0.1 R0: tensile throughout, before Maugis' least load, by load; his load is carried by
  // the oracle on its contact branch twice, before its least load and beyond (at a = 0.18 R0):
  // paired with the first, where P falls.
  REQUIRE(maugis(2).r_s == 0);
  REQUIRE(o.scene.record[2].side == T::Side::before_least_load);
  REQUIRE(r.recorded[2]);
  CHECK(r.recorded[2]->state.P == Approx(maugis(2).P).margin(1e-8 * std::abs(maugis(2).P)));
  CHECK(r.recorded[2]->state.folds == 2);
  CHECK(r.recorded[2]->state.dP < 0);
  std::vector<hs::PathState> on_contact;
  for (hs::PathState& st : hs::crossings(o.scene.system, r.trace, [&](const hs::PathState& st) { return st.P - maugis(2).P; }, 1e-10))
    if (st.folds == 2) on_contact.push_back(std::move(st));
  REQUIRE(on_contact.size() == 2);
  CHECK(on_contact[0].u == Approx(r.recorded[2]->state.u).margin(1e-9 * R));
  CHECK(on_contact[1].dP > 0);
}
