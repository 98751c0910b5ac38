// Tests of the Maugis-Dugdale oracle (cgc/maugis.hpp). Expected values are derived here
// independently: limits by perturbation of (M1)-(M3), the load and approach from the pressure
// by quadrature and the Boussinesq kernel, reference states from a 40-digit mpmath solution of
// the original m-form of (M1)-(M3), the law constants by quadrature of (E4).
#include <catch2/catch.hpp>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_min.h>
#include <gsl/gsl_roots.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <vector>

#include "cgc/core/math.hpp"
#include "cgc/model/law.hpp"
#include "cgc/model/maugis.hpp"

namespace mg = cgc::model::maugis;

namespace {
using cgc::pi;

double call(double x, void* f) { return (*static_cast<std::function<double(double)>*>(f))(x); }

struct Quad {
  double value, error;
};

// GSL adaptive quadrature over [lo, hi] with the given interior break points (QAGP handles
// integrable singularities at the ends of each piece).
Quad integrate(std::function<double(double)> f, std::vector<double> points, double epsrel) {
  gsl_set_error_handler_off();
  gsl_integration_workspace* ws = gsl_integration_workspace_alloc(2000);
  gsl_function fn{&call, &f};
  Quad q{0, 0};
  const int status =
      gsl_integration_qagp(&fn, points.data(), points.size(), 0.0, epsrel, 2000, ws, &q.value, &q.error);
  gsl_integration_workspace_free(ws);
  CAPTURE(points);
  REQUIRE(status == GSL_SUCCESS);
  return q;
}

double bisect_root(std::function<double(double)> f, double lo, double hi) {
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    ((f(mid) < 0) == (f(lo) < 0) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Complete elliptic integral K(k) from the complementary modulus k' = sqrt(1 - k^2), by the
// arithmetic-geometric mean K = pi/(2 AGM(1, k')). For the Boussinesq kernel k' = |r-t|/(r+t)
// is exact, where k = 2 sqrt(rt)/(r+t) rounds to 1 near t = r and K(k) would lose the log.
double ellint_K(double k_prime) {
  double x = 1.0, y = k_prime;
  while (std::abs(x - y) > 1e-15 * x) {
    const double m = 0.5 * (x + y);
    y = std::sqrt(x * y);
    x = m;
  }
  return pi / (2 * x);
}

// A model with lambda given; E* = 0.7, R = 3, w = 0.02 (no special values).
mg::Model make_model(double lambda) {
  mg::Parameters p;
  p.R = 3.0;
  p.E_star = 0.7;
  p.dgamma = 0.02;
  p.lambda = lambda;
  return mg::Model(p);
}
}  // namespace

TEST_CASE("maugis: states agree with an independent high-precision solution", "[maugis]") {
  // mpmath, 40 digits, from the m-form (M1)-(M3) of Maugis (1992) with findroot in m.
  struct Ref {
    double lambda, A, m, Pbar, Dbar;
  };
  const Ref ref = GENERATE(Ref{1.3, 0.5, 1.6816238385609237, -1.1727446873854378, -0.92171882504363366},
                           Ref{1.3, 1e-4, 5432.2982002733251, -0.60260181230099947, -0.94159832876008324},
                           Ref{0.01, 0.0209, 539.664418424703, -1.9982877843182089, -0.14994941641565577},
                           Ref{20, 1.1435, 1.0016352464565185, -1.5004086638303338, -0.43698007789283684});
  CAPTURE(ref.lambda, ref.A);
  const mg::State s = mg::solve(ref.lambda, ref.A);
  // The root is polished by a Newton step to about 1e-16 relative; 1e-13 allows the condition
  // number of (M1) (|q/F_q| up to ~1e2 on these states).
  CHECK(s.m == Approx(ref.m).epsilon(1e-13));
  CHECK(s.Pbar == Approx(ref.Pbar).epsilon(1e-13));
  CHECK(s.Dbar == Approx(ref.Dbar).epsilon(1e-13));
  CHECK(s.C == Approx(ref.m * ref.A).epsilon(1e-13));
}

TEST_CASE("maugis: derivatives along the curve match central differences", "[maugis]") {
  const double lambda = GENERATE(0.05, 0.5, 1.3, 2.07, 10.0);
  const double A = GENERATE(take(6, random(0.01, 3.0)));
  CAPTURE(lambda, A);
  const mg::Slope d = mg::slope(lambda, A);
  // h = 1e-4 A: truncation ~h^2 f'''/6 ~ 1e-9, roundoff of the solved states ~1e-16/h ~ 1e-11.
  const double h = 1e-4 * A;
  const mg::State p = mg::solve(lambda, A + h), m = mg::solve(lambda, A - h), c = mg::solve(lambda, A);
  // Scale of each derivative: its own size or f/A, so that zeros of f' (the branch points) are
  // not tested to a relative accuracy they cannot have.
  const auto check = [&](double fd, double exact, double f) {
    const double scale = std::max(std::abs(exact), std::abs(f) / A + 1e-3);
    CHECK(std::abs(fd - exact) <= 1e-6 * scale);
  };
  check((p.C - m.C) / (2 * h), d.dC_dA, c.C);
  check((p.Pbar - m.Pbar) / (2 * h), d.dPbar_dA, c.Pbar);
  check((p.Dbar - m.Dbar) / (2 * h), d.dDbar_dA, c.Dbar);
}

TEST_CASE("maugis: contact edge A -> 0 is the closed-form limit", "[maugis]") {
  const double lambda = GENERATE(0.01, 0.5, 1.3, 20.0);
  CAPTURE(lambda);
  // Independent: q0 from the quadratic (pi l/4) q^2 + (4 l^2/3)(pi/2-1) q - 1 = 0.
  const double a = pi * lambda / 4, b = 4 * lambda * lambda / 3 * (pi / 2 - 1);
  const double q0 = (-b + std::sqrt(b * b + 4 * a)) / (2 * a);
  const mg::State e = mg::contact_edge(lambda);
  // Cancellation in the textbook root formula: ~1e-13 relative for lambda = 20.
  CHECK(e.C == Approx(q0).epsilon(1e-12));
  CHECK(e.Pbar == Approx(-pi * lambda / 2 * q0 * q0).epsilon(1e-12));
  CHECK(e.Dbar == Approx(-4.0 / 3.0 * lambda * q0).epsilon(1e-12));
  CHECK(std::isinf(e.m));
  // dC/dA, dPbar/dA, dDbar/dA vanish at A = 0, so the approach is O(A^2): doubling A
  // quadruples the deviation, up to the O(A^3) terms (e.g. -(2/3) lambda A^3/q0 in Pbar), i.e.
  // O(A/q0) relative, 2e-5 here; roundoff eps/(A/q0)^2 ~ 1e-6. Hence 1e-2.
  const double A1 = 1e-5 * std::min(1.0, q0);
  const mg::State s1 = mg::solve(lambda, A1), s2 = mg::solve(lambda, 2 * A1);
  CHECK((s2.Pbar - e.Pbar) / (s1.Pbar - e.Pbar) == Approx(4.0).epsilon(1e-2));
  CHECK((s2.C - e.C) / (s1.C - e.C) == Approx(4.0).epsilon(1e-2));
}

TEST_CASE("maugis: JKR limit at large lambda", "[maugis]") {
  // Perturbation in eps = 1/lambda^2 of (M1)-(M2) about JKR (s = sigma/lambda small):
  // Pbar = A^3 - 2 A^2 sigma - (2/3) eps A^2 sigma^3, (2/3) A sigma^2 + eps[(2/3) A^2 sigma^3 -
  // (5/18) A sigma^4] = 1. At the JKR pull-off A^3 = 3/2, sigma^2 = 3/(2A) the envelope theorem
  // gives Pbar_min = -3/2 + c2/lambda^2 with c2 = 9/(4A) - (13/8) sqrt(3A/2).
  const double A_jkr = std::cbrt(1.5);
  const double c2 = 9 / (4 * A_jkr) - 13.0 / 8.0 * std::sqrt(1.5 * A_jkr);
  REQUIRE(c2 == Approx(-0.1638).margin(1e-4));
  for (double lambda : {10.0, 20.0, 40.0}) {
    CAPTURE(lambda);
    const mg::Transition t = mg::load_control_pulloff(lambda);
    CHECK(t.where == mg::Where::stationary);
    // Next order is O(lambda^-4); its coefficient measured from lambda = 10, 20, 100 is 0.13.
    CHECK(std::abs(t.state.Pbar - (-1.5 + c2 / (lambda * lambda))) <= 0.2 / std::pow(lambda, 4));
    CHECK(t.state.A == Approx(A_jkr).epsilon(0.5 / (lambda * lambda)));  // O(lambda^-2) shift
    // Fixed grips (JKR: A^3 = 1/6, Pbar = -5/6). Correction O(lambda^-2), coefficient 0.038
    // measured at lambda = 20 and 100.
    const mg::Transition d = mg::displacement_control_pulloff(lambda);
    CHECK(std::abs(d.state.Pbar + 5.0 / 6.0) <= 0.05 / (lambda * lambda));
    // Its A shifts by 0.98/lambda^2 relative (measured at lambda = 10, 20, 40).
    CHECK(d.state.A == Approx(std::cbrt(1.0 / 6.0)).epsilon(1.5 / (lambda * lambda)));
  }
  // Dimensional: P = -1.5 pi w R; at lambda = 1000 the c2 correction is 1.6e-7.
  const mg::Model model = make_model(1000.0);
  CHECK(model.load_control_pulloff().P / (pi * 0.02 * 3.0) == Approx(-1.5).epsilon(2e-7));
}

TEST_CASE("maugis: DMT limit at small lambda", "[maugis]") {
  // At the contact edge Pbar0 = -2 x^2 with x^2 + beta x = 1, beta = (8/3)(pi/2-1) l^1.5/sqrt(pi)
  // (the quadratic of the edge in x = q0 sqrt(pi l)/2), so Pbar0 = -2 + 2 beta + O(beta^2).
  // The load-control pull-off lies a little below the edge value (a shallow interior minimum,
  // 4.5e-6 deep at lambda = 0.01) and above -2.
  for (double lambda : {0.0025, 0.01}) {
    CAPTURE(lambda);
    const double beta = 8.0 / 3.0 * (pi / 2 - 1) * std::pow(lambda, 1.5) / std::sqrt(pi);
    const double x = (-beta + std::sqrt(beta * beta + 4)) / 2;
    const mg::State edge = mg::contact_edge(lambda);
    CHECK(edge.Pbar == Approx(-2 * x * x).epsilon(1e-13));  // roundoff of the two closed forms
    const mg::Transition t = mg::load_control_pulloff(lambda);
    CHECK(t.state.Pbar > -2.0);
    CHECK(t.state.Pbar <= edge.Pbar);
    // Distance to DMT = 2 beta to O(beta) relative (beta = 1e-3 at lambda = 0.01): 1% bound.
    CHECK((t.state.Pbar + 2.0) == Approx(2 * beta).epsilon(1e-2));
    // No instability under displacement control below lambda ~ 0.938: Dbar(A) is monotonic.
    CHECK(mg::displacement_control_pulloff(lambda).where == mg::Where::contact_edge);
    CHECK(mg::displacement_control_jump_in(lambda).where == mg::Where::none);
  }
}

TEST_CASE("maugis: lambda = 1.3, between the limits", "[maugis]") {
  const mg::Transition load = mg::load_control_pulloff(1.3);
  const mg::Transition disp = mg::displacement_control_pulloff(1.3);
  CHECK(load.state.Pbar > -2.0);
  CHECK(load.state.Pbar < -1.5);
  CHECK(disp.state.Pbar > load.state.Pbar);  // fixed grips pull off less attractively
  // The pull-offs are stationary points: the derivative is zero to the root finder's accuracy
  // (1e-13 relative in A times a curvature of order 1).
  CHECK(std::abs(mg::slope(1.3, load.state.A).dPbar_dA) < 1e-10);
  CHECK(std::abs(mg::slope(1.3, disp.state.A).dDbar_dA) < 1e-10);
  // Above lambda ~ 0.938 the edge is unstable under fixed grips: the jump-in starts there and
  // lands on the rising branch (dDbar/dA > 0) at the same approach.
  const mg::JumpIn j = mg::displacement_control_jump_in(1.3);
  CHECK(j.where == mg::Where::contact_edge);
  CHECK(j.from.A == 0.0);
  CHECK(j.to.Dbar == Approx(j.from.Dbar).epsilon(1e-12));  // Brent to 1e-13 in A
  CHECK(j.to.A > disp.state.A);
  CHECK(mg::slope(1.3, j.to.A).dDbar_dA > 0);
}

TEST_CASE("maugis: JKR-limit jump-in lands on the JKR curve", "[maugis]") {
  // JKR: Dbar = A^2 - sqrt(8A/3). At lambda = 100 the edge approach is -1/(lambda(pi/2-1)) to
  // O(lambda^-2); the landing A is that of JKR at the same Dbar, to O(lambda^-2) (the Maugis
  // curve differs from JKR by that much near A = 1.4).
  const double lambda = 100.0;
  const mg::JumpIn j = mg::displacement_control_jump_in(lambda);
  CHECK(j.from.Dbar == Approx(-1 / (lambda * (pi / 2 - 1))).epsilon(5.0 / lambda));
  const double A_jkr = bisect_root([&](double A) { return A * A - std::sqrt(8 * A / 3) - j.from.Dbar; }, 1.0, 2.0);
  CHECK(j.to.A == Approx(A_jkr).epsilon(10.0 / (lambda * lambda)));
}

TEST_CASE("maugis: the pressure integrates to the load and gives the approach", "[maugis]") {
  const double lambda = GENERATE(0.3, 1.3, 5.0);
  const double A = GENERATE(0.05, 0.6, 2.0);
  CAPTURE(lambda, A);
  const mg::Model model = make_model(lambda);
  const mg::ContactState s = model.dimensional(mg::solve(lambda, A));
  const auto p = [&](double r) { return model.pressure(s, r); };
  // P = int 2 pi r p dr. Pieces [0, a] (sqrt edge) and [a, c] (constant): QAGP to 1e-12.
  const Quad load = integrate([&](double r) { return 2 * pi * r * p(r); }, {0.0, s.a, s.c}, 1e-12);
  CHECK(std::abs(load.value - s.P) <= 10 * load.error + 1e-12 * model.force_scale());
  // Boussinesq at the axis, both bodies: delta = (2/E*) int_0^c p(s) ds (checks M3).
  const Quad centre = integrate(p, {0.0, s.a, s.c}, 1e-12);
  const double delta = 2 / model.E_star() * centre.value;
  CHECK(std::abs(delta - s.delta) <= 2 / model.E_star() * 10 * centre.error + 1e-12 * model.approach_scale());
}

TEST_CASE("maugis: the gap closes inside a and opens to h0 at c", "[maugis]") {
  // Gap h(r) = r^2/(2R) - delta + w(r), w(r) = 4/(pi E*) int p(s) s/(r+s) K(k) ds with
  // k = 2 sqrt(rs)/(r+s) (Boussinesq, both bodies): zero for r <= a (the Hertz zone), h0 = w/sigma0 at r = c (checks M1).
  const double lambda = GENERATE(0.5, 1.3, 5.0);
  const double A = GENERATE(0.2, 1.0);
  CAPTURE(lambda, A);
  const mg::Model model = make_model(lambda);
  const mg::ContactState s = model.dimensional(mg::solve(lambda, A));
  const auto gap = [&](double r) {
    const auto f = [&](double t) {
      return model.pressure(s, t) * t / (r + t) * ellint_K(std::abs(r - t) / (r + t));
    };
    std::vector<double> pts{0.0, s.a, s.c};
    if (r > 0 && r < s.a) pts.insert(pts.begin() + 1, r);  // log singularity at t = r
    const Quad w = integrate(f, pts, 1e-11);
    return Quad{r * r / (2 * model.R()) - s.delta + 4 / (pi * model.E_star()) * w.value,
                4 / (pi * model.E_star()) * w.error};
  };
  // Each term is of size delta; the quadrature (1e-11 relative, reported error) bounds the rest.
  const double tol = 1e-9 * (std::abs(s.delta) + s.c * s.c / model.R());
  for (double r : {0.3 * s.a, 0.8 * s.a}) {
    const Quad h = gap(r);
    CHECK(std::abs(h.value) <= tol + 10 * h.error);
  }
  const Quad hc = gap(s.c);
  CHECK(std::abs(hc.value - model.h0()) <= tol + 10 * hc.error);
}

TEST_CASE("maugis: pressure sign change r_s", "[maugis]") {
  const mg::Model model = make_model(1.3);
  const double A = GENERATE(0.3, 1.0, 2.0);
  CAPTURE(A);
  const mg::ContactState s = model.dimensional(mg::solve(1.3, A));
  const double p_axis = model.pressure(s, 0.0);
  if (p_axis <= 0) {
    CHECK(s.r_s == 0.0);
  } else {
    REQUIRE(s.r_s > 0);
    REQUIRE(s.r_s < s.a);
    // Brent to 1e-14 in u = sqrt(a^2 - r^2); |dp/dr| r_s-scaled: 1e-9 of sigma0 is ample.
    CHECK(std::abs(model.pressure(s, s.r_s)) <= 1e-9 * model.sigma0());
    CHECK(model.pressure(s, 0.99 * s.r_s) > 0);
    CHECK(model.pressure(s, 1.01 * s.r_s) < 0);
  }
  CHECK(model.pressure(s, 0.5 * (s.a + s.c)) == -model.sigma0());
  CHECK(model.pressure(s, 1.01 * s.c) == 0.0);
  // Continuity at r = a: the cohesive part tends to -sigma0 (atan -> pi/2), Hertz to 0.
  CHECK(model.pressure(s, s.a * (1 - 1e-12)) == Approx(-model.sigma0()).epsilon(1e-5));
}

TEST_CASE("maugis: at small A the whole Hertz zone is tensile", "[maugis]") {
  const mg::Model model = make_model(1.3);
  const mg::ContactState s = model.dimensional(mg::solve(1.3, 0.05));
  // Hertz part at the axis 3Ka/(2 pi R) is below the cohesive part there: p < 0 throughout.
  CHECK(model.pressure(s, 0.0) < 0);
  CHECK(s.r_s == 0.0);
}

TEST_CASE("maugis: Hertz recovered as dgamma -> 0", "[maugis]") {
  mg::Parameters p;
  p.R = 10.0;
  p.E1 = 2.0;
  p.nu1 = 0.3;
  p.E2 = std::numeric_limits<double>::infinity();  // rigid flat
  p.sigma0 = 1.0;
  const double E_star = 2.0 / (1 - 0.09), K = 4 * E_star / 3, a = 1.0;
  const double P_hertz = K * a * a * a / p.R, d_hertz = a * a / p.R;
  SECTION("dgamma = 0 is Hertz exactly") {
    p.dgamma = 0.0;
    const mg::Model model(p);
    const mg::ContactState s = model.at_contact_radius(a);
    CHECK(s.P == Approx(P_hertz).epsilon(1e-15));
    CHECK(s.delta == Approx(d_hertz).epsilon(1e-15));
    CHECK(s.c == a);
    CHECK(model.pressure(s, 0.0) == Approx(3 * K * a / (2 * pi * p.R)).epsilon(1e-15));
  }
  SECTION("dgamma -> 0 at fixed sigma0 is JKR, whose deviation from Hertz vanishes like sqrt(w)") {
    // At fixed sigma0, lambda ~ w^(-1/3) grows: the leading correction is JKR's,
    // P - P_H = -sqrt(6 pi w K a^3), delta - d_H = -sqrt(8 pi w a/(3K)); the Dugdale term
    // relative to it is the ratio of the two terms of (M1), A s/lambda with the JKR
    // s = sqrt(3/(2 lambda^2 A)), ~ w^(1/2) (2.7e-4 at w = 1e-6; measured deviation 0.5 of it).
    double previous = 0;
    for (double w : {1e-6, 1e-8}) {
      CAPTURE(w);
      p.dgamma = w;
      const mg::Model model(p);
      const mg::ContactState s = model.at_contact_radius(a);
      const double A = a / model.length_scale(), lambda = model.lambda();
      const double dugdale = A * std::sqrt(3 / (2 * lambda * lambda * A)) / lambda;
      const double dP = -std::sqrt(6 * pi * w * K * a * a * a), dd = -std::sqrt(8 * pi * w * a / (3 * K));
      CHECK((s.P - P_hertz) / dP == Approx(1.0).epsilon(dugdale));
      CHECK((s.delta - d_hertz) / dd == Approx(1.0).epsilon(dugdale));
      const double rel = std::abs(s.P - P_hertz) / P_hertz;
      if (previous > 0) CHECK(previous / rel == Approx(10.0).epsilon(1e-3));  // sqrt(100)
      previous = rel;
    }
  }
}

TEST_CASE("maugis: sampled curve is continuous across the branches", "[maugis]") {
  const double lambda = GENERATE(0.5, 1.3, 10.0);
  CAPTURE(lambda);
  // Largest step in the (Dbar, Pbar) plane: a continuous curve halves it when the sampling
  // doubles (steps ~ |curve'| dA, dA ~ 1/n); a jump would keep it. 5% allows the O(1/n) drift
  // of where the largest step sits.
  const auto max_step = [&](int n) {
    const std::vector<mg::State> c = mg::sample_curve(lambda, 3.0, n);
    REQUIRE(c.size() == std::size_t(n));
    double step = 0;
    for (std::size_t k = 1; k < c.size(); ++k) {
      step = std::max(step, std::hypot(c[k].Pbar - c[k - 1].Pbar, c[k].Dbar - c[k - 1].Dbar));
      CHECK(c[k].A > c[k - 1].A);
      CHECK(c[k].m < c[k - 1].m);  // c/a falls from infinity (edge) to 1 (JKR-like) along A
    }
    return step;
  };
  const double s400 = max_step(400), s800 = max_step(800);
  CHECK(s400 / s800 == Approx(2.0).epsilon(5e-2));
}

TEST_CASE("maugis: bad input is rejected with the parameter named", "[maugis]") {
  using Catch::Matchers::Contains;
  const auto base = [] {
    mg::Parameters p;
    p.R = 1;
    p.E1 = 1;
    p.E2 = 1;
    p.dgamma = 0.1;
    p.lambda = 1.3;
    return p;
  };
  REQUIRE_NOTHROW(base().validate());
  auto p = base();
  p.lambda = 0.0;
  REQUIRE_THROWS_WITH(p.validate(), Contains("lambda must be > 0"));
  p = base();
  p.R = -1;
  REQUIRE_THROWS_WITH(p.validate(), Contains("R must be > 0"));
  p = base();
  p.nu1 = 0.5;
  REQUIRE_THROWS_WITH(p.validate(), Contains("nu1 must be in (-1, 0.5)"));
  p = base();
  p.nu2 = -1.0;
  REQUIRE_THROWS_WITH(p.validate(), Contains("nu2 must be in (-1, 0.5)"));
  p = base();
  p.E2 = 0;
  REQUIRE_THROWS_WITH(p.validate(), Contains("E2 must be > 0"));
  p = base();
  p.E1 = p.E2 = std::numeric_limits<double>::infinity();
  REQUIRE_THROWS_WITH(p.validate(), Contains("both rigid"));
  p = base();
  p.E_star = -2.0;
  REQUIRE_THROWS_WITH(p.validate(), Contains("E_star must be > 0"));
  p = base();
  p.dgamma = -0.1;
  REQUIRE_THROWS_WITH(p.validate(), Contains("dgamma must be >= 0"));
  p = base();
  p.sigma0 = 1.0;
  REQUIRE_THROWS_WITH(p.validate(), Contains("exactly one of sigma0 and lambda"));
  p = base();
  p.lambda.reset();
  p.sigma0 = std::nan("");
  REQUIRE_THROWS_WITH(mg::Model(p), Contains("sigma0 must be > 0"));
  REQUIRE_THROWS_WITH(mg::solve(-1.0, 1.0), Contains("lambda must be > 0"));
  REQUIRE_THROWS_WITH(mg::solve(1.0, -0.1), Contains("A must be >= 0"));
  REQUIRE_THROWS_WITH(mg::sample_curve(1.0, 1.0, 0), Contains("n (samples) must be >= 1"));
  REQUIRE_THROWS_WITH(make_model(1.3).at_contact_radius(-1.0), Contains("contact radius a"));
}

TEST_CASE("maugis: mapping of the CGC law and the reference sphere scene", "[maugis]") {
  cgc::model::InteractionLaw law;
  law.r0 = 1.0;
  law.w0 = 1.0 / 11.55;  // gamma_W = E/w0 = 11.55 with E = 1
  // Independent constants of (E4): the maximum tension by GSL Brent minimisation of T(r), the
  // work of adhesion by QAGIU of -T from the zero-traction gap.
  gsl_set_error_handler_off();
  std::function<double(double)> T = [&](double r) { return cgc::model::surface_traction(law, r).value; };
  gsl_function fn{&call, &T};
  gsl_min_fminimizer* mn = gsl_min_fminimizer_alloc(gsl_min_fminimizer_brent);
  gsl_min_fminimizer_set(mn, &fn, 0.8, 0.6, 1.5);
  for (int i = 0; i < 200; ++i) {
    gsl_min_fminimizer_iterate(mn);
    if (gsl_min_test_interval(gsl_min_fminimizer_x_lower(mn), gsl_min_fminimizer_x_upper(mn), 0, 1e-10) ==
        GSL_SUCCESS)
      break;
  }
  const double sigma0 = -gsl_min_fminimizer_f_minimum(mn);
  gsl_min_fminimizer_free(mn);
  const double gap = bisect_root(T, 0.5, 0.8);
  std::function<double(double)> tension = [&](double r) { return -T(r); };
  gsl_function ft{&call, &tension};
  gsl_integration_workspace* ws = gsl_integration_workspace_alloc(1000);
  double dgamma = 0, err = 0;
  REQUIRE(gsl_integration_qagiu(&ft, gap, 0, 1e-12, 1000, ws, &dgamma, &err) == GSL_SUCCESS);
  gsl_integration_workspace_free(ws);

  const mg::LawMapping map = mg::map_law(law);
  // Minimum value: error quadratic in the 1e-10 bracket, far below 1e-12.
  CHECK(map.sigma0 == Approx(sigma0).epsilon(1e-12));
  CHECK(map.dgamma == Approx(dgamma).epsilon(10 * err / dgamma + 1e-13));  // quadrature error
  CHECK(map.h0 == Approx(dgamma / sigma0).epsilon(1e-11));

  // Reference scene: R = 52.5 r0, E1 = E2 = 1, nu = 0 -> E* = 1/2, K = 2/3.
  const double E_star = mg::effective_modulus(1.0, 0.0, 1.0, 0.0);
  CHECK(E_star == Approx(0.5).epsilon(1e-15));
  const double K = 2.0 / 3.0, R = 52.5;
  const double lambda = 2 * sigma0 * std::cbrt(R / (pi * dgamma * K * K));
  CHECK(mg::implied_lambda(law, R, E_star) == Approx(lambda).epsilon(1e-11));  // from the above
  CHECK(lambda == Approx(2.07).margin(5e-3));  // the brief's rounded value
  // lambda and sigma0 are inverse maps.
  CHECK(mg::dugdale_stress(lambda, dgamma, R, E_star) == Approx(sigma0).epsilon(1e-14));
  CHECK(mg::maugis_lambda(sigma0, dgamma, R, E_star) == Approx(lambda).epsilon(1e-14));
}
