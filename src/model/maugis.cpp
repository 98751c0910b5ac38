#include "cgc/model/maugis.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cgc/core/math.hpp"

namespace cgc::model::maugis {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();

std::string fmt(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

[[noreturn]] void fail(const std::string& what) { throw std::invalid_argument("maugis: " + what); }

void require_positive(const char* name, double x) {
  if (!(x > 0) || !std::isfinite(x)) fail(std::string(name) + " must be > 0 and finite, got " + fmt(x));
}

// ------------------------------------------------------------------ GSL Brent, bracketed root

double brent_trampoline(double x, void* f) { return (*static_cast<std::function<double(double)>*>(f))(x); }

// GSL's default handler aborts; while a solver runs, errors come back as codes instead.
class GslErrorsAsCodes {
 public:
  GslErrorsAsCodes() : previous_(gsl_set_error_handler_off()) {}
  ~GslErrorsAsCodes() { gsl_set_error_handler(previous_); }
  GslErrorsAsCodes(const GslErrorsAsCodes&) = delete;
  GslErrorsAsCodes& operator=(const GslErrorsAsCodes&) = delete;

 private:
  gsl_error_handler_t* previous_;
};

void gsl_check(int status, const char* what) {
  if (status != GSL_SUCCESS)
    throw std::runtime_error(std::string("maugis: GSL Brent ") + what + ": " + gsl_strerror(status));
}

// Root of f in [lo, hi] (f(lo), f(hi) of opposite signs, checked by the caller), to relative
// width epsrel of the bracket.
double brent(std::function<double(double)> f, double lo, double hi, double epsrel) {
  const GslErrorsAsCodes guard;
  std::unique_ptr<gsl_root_fsolver, void (*)(gsl_root_fsolver*)> solver(
      gsl_root_fsolver_alloc(gsl_root_fsolver_brent), gsl_root_fsolver_free);
  if (!solver) throw std::bad_alloc();
  gsl_function fn{&brent_trampoline, &f};
  gsl_check(gsl_root_fsolver_set(solver.get(), &fn, lo, hi), "set-up");
  for (int it = 0; it < 300; ++it) {
    gsl_check(gsl_root_fsolver_iterate(solver.get()), "iteration");
    lo = gsl_root_fsolver_x_lower(solver.get());
    hi = gsl_root_fsolver_x_upper(solver.get());
    if (gsl_root_test_interval(lo, hi, 0.0, epsrel) == GSL_SUCCESS) return gsl_root_fsolver_root(solver.get());
  }
  throw std::runtime_error("maugis: GSL Brent did not converge in 300 iterations");
}

// ------------------------------------------------------------------------ (M1) in (A, q)

void check_lambda_A(double lambda, double A) {
  require_positive("lambda", lambda);
  if (!(A >= 0) || !std::isfinite(A)) fail("A must be >= 0 and finite, got " + fmt(A));
}

// Residual of (M1) and its partial derivatives at fixed lambda.
struct M1 {
  double F, F_A, F_q;
};

M1 m1(double lambda, double A, double q) {
  const double theta = std::atan2(q, A), C = std::hypot(A, q), C2 = C * C;
  const double c_minus_a = q * q / (C + A);  // C - A without cancellation as q -> 0
  const double G1 = A * q + (q * q - A * A) * theta, G2 = q * theta - c_minus_a;
  M1 r{0.5 * lambda * G1 + 4.0 * lambda * lambda / 3.0 * G2 - 1.0, 0.0, 0.0};
  if (C2 > 0) {
    const double G1_q = 2.0 * q * theta + 2.0 * A * q * q / C2;
    const double G1_A = -2.0 * A * theta + 2.0 * A * A * q / C2;
    const double G2_q = theta - q * c_minus_a / C2, G2_A = -A * c_minus_a / C2;
    r.F_q = 0.5 * lambda * G1_q + 4.0 * lambda * lambda / 3.0 * G2_q;
    r.F_A = 0.5 * lambda * G1_A + 4.0 * lambda * lambda / 3.0 * G2_A;
  }
  return r;
}

double edge_q(double lambda) {
  const double a = pi * lambda / 4.0, b = 4.0 * lambda * lambda / 3.0 * (pi / 2.0 - 1.0);
  return 2.0 / (b + std::sqrt(b * b + 4.0 * a));  // root of a q^2 + b q - 1, no cancellation
}

// F(A, q) rises strictly in q from F(A, 0) = -1 to infinity (both brackets of M1 increase with
// m), so the root is unique: bracket by doubling, Brent, then one Newton step to full precision.
double solve_q(double lambda, double A) {
  if (A == 0.0) return edge_q(lambda);
  double hi = std::max(1.0, edge_q(lambda));
  while (m1(lambda, A, hi).F < 0) hi *= 2.0;
  double q = brent([&](double x) { return m1(lambda, A, x).F; }, 0.0, hi, 1e-14);
  const M1 r = m1(lambda, A, q);
  if (r.F_q > 0) q -= r.F / r.F_q;
  return q;
}

State state_from(double lambda, double A, double q) {
  const double theta = std::atan2(q, A), C = std::hypot(A, q);
  return {A, C, A > 0 ? C / A : inf,
          A * A * A - lambda * (A * q + C * C * theta),  // (M2)
          A * A - 4.0 / 3.0 * lambda * q};               // (M3)
}

Slope slope_from(double lambda, double A, double q) {
  const M1 r = m1(lambda, A, q);
  const double theta = std::atan2(q, A), C = std::hypot(A, q);
  const double dq = -r.F_A / r.F_q;
  return {(A + q * dq) / C,
          3.0 * A * A - 2.0 * lambda * A * theta - 2.0 * lambda * (A + q * theta) * dq,
          2.0 * A - 4.0 / 3.0 * lambda * dq};
}

// -------------------------------------------------------------------- stationary points

enum class Quantity { load, approach };

double derivative(double lambda, double A, Quantity what) {
  const Slope s = slope(lambda, A);
  return what == Quantity::load ? s.dPbar_dA : s.dDbar_dA;
}

// Sign changes of d(what)/dA, each refined by Brent, in increasing A. The bracketing grid is
// geometric over [1e-4, 8]: every stationary point of the Maugis curve lies between the JKR
// (A = 1.145 for Pbar, 0.55 for Dbar) and DMT (none) limits; as A -> 0 both derivatives are
// O(A) with the sign of the curvature at the edge, which the grid's first point samples.
// Two stationary points closer than one grid cell (4.7%) are missed: near the lambda where they
// merge, the curve is flat there anyway.
struct Stationary {
  double A;
  bool minimum;
};

std::vector<Stationary> stationary_points(double lambda, Quantity what) {
  constexpr int n = 240;
  constexpr double A_lo = 1e-4, A_hi = 8.0;
  std::vector<Stationary> out;
  double A0 = A_lo, d0 = derivative(lambda, A0, what);
  for (int i = 1; i <= n; ++i) {
    const double A1 = A_lo * std::pow(A_hi / A_lo, double(i) / n);
    const double d1 = derivative(lambda, A1, what);
    if ((d0 < 0) != (d1 < 0)) {
      const double A = brent([&](double x) { return derivative(lambda, x, what); }, A0, A1, 1e-13);
      out.push_back({A, d0 < 0});
    }
    A0 = A1;
    d0 = d1;
  }
  return out;
}

Transition retraction_instability(double lambda, Quantity what) {
  const std::vector<Stationary> points = stationary_points(lambda, what);
  if (points.empty()) return {Where::contact_edge, contact_edge(lambda)};
  return {Where::stationary, solve(lambda, points.back().A)};
}

// The state with Dbar = target on the stable branch beyond A_from (Dbar rising there).
State landing(double lambda, double A_from, double target) {
  const auto excess = [&](double A) { return solve(lambda, A).Dbar - target; };
  if (!(excess(A_from) < 0)) throw std::logic_error("maugis: no stable branch below the jump-in");
  double hi = std::max(2.0 * A_from, 1.0);
  while (excess(hi) < 0) hi *= 2.0;
  return solve(lambda, brent(excess, A_from, hi, 1e-13));
}
}  // namespace

// ------------------------------------------------------------------------- nondimensional

State solve(double lambda, double A) {
  check_lambda_A(lambda, A);
  return state_from(lambda, A, solve_q(lambda, A));
}

Slope slope(double lambda, double A) {
  check_lambda_A(lambda, A);
  return slope_from(lambda, A, solve_q(lambda, A));
}

State contact_edge(double lambda) {
  require_positive("lambda", lambda);
  return state_from(lambda, 0.0, edge_q(lambda));
}

std::vector<State> sample_curve(double lambda, double A_max, int n) {
  require_positive("A_max", A_max);
  if (n < 1) fail("n (samples) must be >= 1, got " + std::to_string(n));
  std::vector<State> curve;
  curve.reserve(n);
  for (int k = 1; k <= n; ++k) curve.push_back(solve(lambda, A_max * std::pow(double(k) / n, 2)));
  return curve;
}

Transition load_control_pulloff(double lambda) {
  require_positive("lambda", lambda);
  return retraction_instability(lambda, Quantity::load);
}

Transition displacement_control_pulloff(double lambda) {
  require_positive("lambda", lambda);
  return retraction_instability(lambda, Quantity::approach);
}

JumpIn displacement_control_jump_in(double lambda) {
  require_positive("lambda", lambda);
  const std::vector<Stationary> points = stationary_points(lambda, Quantity::approach);
  const State edge = contact_edge(lambda);
  if (points.empty()) return {Where::none, edge, edge};
  const double A_min = points.back().A;  // onset of the stable large-A branch
  if (!points.front().minimum) {
    const State from = solve(lambda, points.front().A);
    return {Where::stationary, from, landing(lambda, A_min, from.Dbar)};
  }
  return {Where::contact_edge, edge, landing(lambda, A_min, edge.Dbar)};
}

const char* to_string(Where where) {
  switch (where) {
    case Where::stationary: return "stationary";
    case Where::contact_edge: return "contact_edge";
    case Where::none: return "none";
  }
  return "unknown";
}

// ---------------------------------------------------------------------------- dimensional

double effective_modulus(double E1, double nu1, double E2, double nu2) {
  return 1.0 / ((1.0 - nu1 * nu1) / E1 + (1.0 - nu2 * nu2) / E2);  // E = inf adds 0
}

double maugis_lambda(double sigma0, double dgamma, double R, double E_star) {
  require_positive("sigma0", sigma0);
  require_positive("dgamma", dgamma);
  require_positive("R", R);
  require_positive("E_star", E_star);
  const double K = 4.0 * E_star / 3.0;
  return 2.0 * sigma0 * std::cbrt(R / (pi * dgamma * K * K));
}

double dugdale_stress(double lambda, double dgamma, double R, double E_star) {
  require_positive("lambda", lambda);
  require_positive("dgamma", dgamma);
  require_positive("R", R);
  require_positive("E_star", E_star);
  const double K = 4.0 * E_star / 3.0;
  return 0.5 * lambda * std::cbrt(pi * dgamma * K * K / R);
}

namespace {
void check_modulus(const char* name, double E) {
  if (!(E > 0)) fail(std::string(name) + " must be > 0 (+inf: rigid), got " + fmt(E));
}
void check_poisson(const char* name, double nu) {
  if (!(nu > -1.0 && nu < 0.5)) fail(std::string(name) + " must be in (-1, 0.5), got " + fmt(nu));
}
}  // namespace

void Parameters::validate() const {
  require_positive("R", R);
  if (E_star) {
    require_positive("E_star", *E_star);
  } else {
    check_modulus("E1", E1);
    check_modulus("E2", E2);
    if (std::isinf(E1) && std::isinf(E2)) fail("E1 and E2 are both rigid (+inf): E* is undefined");
    check_poisson("nu1", nu1);
    check_poisson("nu2", nu2);
  }
  if (!(dgamma >= 0) || !std::isfinite(dgamma))
    fail("dgamma must be >= 0 and finite, got " + fmt(dgamma));
  if (sigma0.has_value() == lambda.has_value())
    fail("give exactly one of sigma0 and lambda (got " +
         std::string(sigma0 ? "both" : "neither") + ")");
  if (sigma0) require_positive("sigma0", *sigma0);
  if (lambda) require_positive("lambda", *lambda);
}

Model::Model(const Parameters& p) {
  p.validate();
  R_ = p.R;
  E_star_ = p.E_star ? *p.E_star : effective_modulus(p.E1, p.nu1, p.E2, p.nu2);
  w_ = p.dgamma;
  if (p.sigma0) {
    sigma0_ = *p.sigma0;
    lambda_ = w_ > 0 ? maugis_lambda(sigma0_, w_, R_, E_star_) : inf;
  } else {
    lambda_ = *p.lambda;
    sigma0_ = w_ > 0 ? dugdale_stress(lambda_, w_, R_, E_star_) : 0.0;
  }
}

double Model::length_scale() const { return std::cbrt(pi * w_ * R_ * R_ / K()); }
double Model::force_scale() const { return pi * w_ * R_; }
double Model::approach_scale() const { return std::cbrt(pi * pi * w_ * w_ * R_ / (K() * K())); }

ContactState Model::at_contact_radius(double a) const {
  if (!(a >= 0) || !std::isfinite(a)) fail("contact radius a must be >= 0 and finite, got " + fmt(a));
  if (w_ == 0.0) return {a, a, a, K() * a * a * a / R_, a * a / R_};  // Hertz
  return dimensional(solve(lambda_, a / length_scale()));
}

ContactState Model::dimensional(const State& s) const {
  const double L = length_scale(), a = s.A * L, c = s.C * L;
  return {a, c, sign_change_radius(a, c), s.Pbar * force_scale(), s.Dbar * approach_scale()};
}

double Model::pressure(const ContactState& s, double r) const {
  if (!(r >= 0)) fail("radius r must be >= 0, got " + fmt(r));
  if (r < s.a) {
    const double u = std::sqrt((s.a - r) * (s.a + r)), v = std::sqrt((s.c - s.a) * (s.c + s.a));
    return 3.0 * K() / (2.0 * pi * R_) * u - 2.0 * sigma0_ / pi * std::atan2(v, u);
  }
  return r <= s.c ? -sigma0_ : 0.0;
}

// p(r) falls strictly with r inside the Hertz zone (both parts do) from its axis value to -sigma0
// at r = a, so there is at most one sign change; in u = sqrt(a^2 - r^2) the root is bracketed.
double Model::sign_change_radius(double a, double c) const {
  if (a == 0.0) return 0.0;
  const ContactState s{a, c, 0.0, 0.0, 0.0};
  const auto p_of_u = [&](double u) { return pressure(s, std::sqrt((a - u) * (a + u))); };
  if (c == a) return a;       // no cohesive zone: Hertz, p > 0 up to the edge
  if (!(p_of_u(a) > 0)) return 0.0;  // tensile over the whole zone
  const double u = brent(p_of_u, 0.0, a, 1e-14);
  return std::sqrt((a - u) * (a + u));
}

ContactState Model::load_control_pulloff() const {
  if (w_ == 0.0) return {0, 0, 0, 0, 0};
  return dimensional(maugis::load_control_pulloff(lambda_).state);
}

ContactState Model::displacement_control_pulloff() const {
  if (w_ == 0.0) return {0, 0, 0, 0, 0};
  return dimensional(maugis::displacement_control_pulloff(lambda_).state);
}

std::pair<ContactState, ContactState> Model::jump_in() const {
  if (w_ == 0.0) return {{0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}};
  const JumpIn j = displacement_control_jump_in(lambda_);
  return {dimensional(j.from), dimensional(j.to)};
}

// ------------------------------------------------------------------------ law mapping

LawMapping map_law(const InteractionLaw& law) {
  law.validate();
  const double w = work_of_adhesion(law), s = max_tension(law);
  return {w, s, s > 0 ? w / s : 0.0};
}

double implied_lambda(const InteractionLaw& law, double R, double E_star) {
  const LawMapping m = map_law(law);
  return maugis_lambda(m.sigma0, m.dgamma, R, E_star);
}

}  // namespace cgc::model::maugis
