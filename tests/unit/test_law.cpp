// Tests of the interaction law (MODEL.md §1, E1, E3, E4): closed forms re-derived here by
// bisection and GSL quadrature, the chain E1 -> E3 -> E4 -> energy by integration, every
// derivative against central differences, and the C1 cut-off.
//
// Truncation error of the cut-off, cutoff_work_error() / work_of_adhesion() (measured with this
// build, r0 = w0 = 1; the untapered tail is 4/(3 15^(1/3)) (r0/cutoff)^2 = 0.5406 (r0/cutoff)^2
// to leading order):
//   cutoff/r0   taper = 0    taper = 1 r0   taper = 0.25 cutoff
//       5       2.163e-2     2.690e-2       2.860e-2
//      10       5.406e-3     6.000e-3       7.149e-3
//      20       1.352e-3     1.422e-3       1.787e-3
//      40       3.379e-4     3.465e-4       4.468e-4
// The taper removes more than a hard cut at the same cutoff (it weakens the tail inside it).
#include "cgc/core/math.hpp"
#include "cgc/model/law.hpp"

#include <catch2/catch.hpp>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>

#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <vector>

namespace {

using cgc::pi;
using cgc::model::InteractionLaw;
using cgc::model::LawValue;
using Scalar = std::function<double(double)>;

// GSL quadrature of f on [a, b] (b = infinity: semi-infinite rule) to epsrel or epsabs. Each call
// owns its workspace so that nested integrals are safe.
double integrate(const Scalar& f, double a, double b, double epsrel = 1e-12, double epsabs = 0) {
  gsl_set_error_handler_off();
  std::unique_ptr<gsl_integration_workspace, decltype(&gsl_integration_workspace_free)> ws(
      gsl_integration_workspace_alloc(2000), &gsl_integration_workspace_free);
  gsl_function g;
  g.function = [](double x, void* p) { return (*static_cast<const Scalar*>(p))(x); };
  g.params = const_cast<Scalar*>(&f);
  double result = 0, abserr = 0;
  const int status =
      std::isinf(b)
          ? gsl_integration_qagiu(&g, a, epsabs, epsrel, 2000, ws.get(), &result, &abserr)
          : gsl_integration_qags(&g, a, b, epsabs, epsrel, 2000, ws.get(), &result, &abserr);
  REQUIRE(status == GSL_SUCCESS);
  return result;
}

// Root of f in [a, b] by bisection (f(a), f(b) of opposite sign), to the last bit of r.
double bisect(const Scalar& f, double a, double b) {
  double fa = f(a);
  REQUIRE(fa * f(b) < 0);
  for (int i = 0; i < 200 && b - a > 4e-16 * std::abs(b); ++i) {
    const double m = 0.5 * (a + b), fm = f(m);
    if ((fm < 0) == (fa < 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

// Central difference of f at r with step h.
double central_difference(const Scalar& f, double r, double h) {
  return (f(r + h) - f(r - h)) / (2 * h);
}

// One tolerance helper: |a - b| <= tol * scale.
void check_close(double a, double b, double tol, double scale) {
  CAPTURE(a, b, scale, std::abs(a - b) / scale);
  CHECK(std::abs(a - b) <= tol * scale);
}

InteractionLaw make_law(double r0, double w0, double cutoff = INFINITY, double taper = 0) {
  InteractionLaw law;
  law.r0 = r0;
  law.w0 = w0;
  law.cutoff = cutoff;
  law.taper = taper;
  law.validate();
  return law;
}

}  // namespace

TEST_CASE("law: closed forms of (E4) re-derived numerically", "[law]") {
  const double r0 = GENERATE(1.0, 0.4, 2.5);
  const double w0 = GENERATE(1.0, 0.37);
  CAPTURE(r0, w0);
  const InteractionLaw law = make_law(r0, w0);
  const Scalar T = [&](double r) { return cgc::model::surface_traction(law, r).value; };
  const Scalar dT = [&](double r) { return cgc::model::surface_traction(law, r).derivative; };

  // Bisection converges to the last bits of r: the tolerances are a few ulps of r0.
  const double gap = bisect(T, 0.5 * r0, 0.7 * r0);
  check_close(gap, std::pow(15.0, -1.0 / 6.0) * r0, 1e-14, r0);
  check_close(cgc::model::equilibrium_gap(law), gap, 1e-14, r0);
  check_close(gap, 0.6368 * r0, 1e-4, r0);  // MODEL.md quotes 4 digits

  // The maximum tension sits where T' = 0 (T' is checked against differences below).
  const double peak = bisect(dT, 0.7 * r0, 0.9 * r0);
  check_close(peak, std::pow(5.0, -1.0 / 6.0) * r0, 1e-14, r0);
  check_close(cgc::model::max_tension_gap(law), peak, 1e-14, r0);
  // T is stationary at the peak, so its value is accurate to ~eps even with peak's error.
  check_close(-T(peak), cgc::model::max_tension(law), 1e-14, w0);
  check_close(-T(peak), pi * w0 * (std::sqrt(5.0) / 3 - std::pow(5.0, 1.5) / 45), 1e-14, w0);
  check_close(-T(peak), 1.5611 * w0, 1e-4, w0);  // MODEL.md quotes 5 digits

  // Work of adhesion: the tension integrated from the zero-traction gap to infinity. The
  // quadrature is asked for 1e-12 relative accuracy.
  const double work = -integrate(T, gap, INFINITY);
  check_close(work, cgc::model::work_of_adhesion(law), 1e-11, w0 * r0);
  check_close(work, pi * w0 * r0 * std::cbrt(15.0) / 8, 1e-11, w0 * r0);
  check_close(work, 0.9685 * w0 * r0, 1e-4, w0 * r0);  // MODEL.md quotes 4 digits
  check_close(-cgc::model::surface_energy(law, gap), work, 1e-11, w0 * r0);
}

TEST_CASE("law: (E1) over a half-space gives the body force (E3)", "[law]") {
  // Force on one molecule at height h above the half-space z' < 0 of density beta:
  // F_z = -beta int phi'(s) (h - z')/s dV', in cylinder coordinates about the molecule's foot.
  const double eps = 1.7, r0 = 0.4, beta = 2.3;
  const double h = r0 * GENERATE(0.7, 1.0, 1.6, 3.0);
  CAPTURE(h);
  const Scalar slab = [&](double d) {  // d = h - z' >= h: the disc of radius rho at depth d
    const Scalar ring = [&](double rho) {
      const double s = std::hypot(d, rho);
      return 2 * pi * rho * cgc::model::pair_potential(eps, r0, s).derivative * d / s;
    };
    return -beta * integrate(ring, 0.0, INFINITY, 1e-11);
  };
  const double force = integrate(slab, h, INFINITY, 1e-10);
  // (E3): force per molecule pi beta eps r0^2 [(1/5)(r0/h)^10 - (r0/h)^4]; body_force() is per
  // volume of body k (one more factor beta) with w0 = beta^2 eps r0^3.
  const double s = r0 / h;
  const double expected = pi * beta * eps * r0 * r0 * (std::pow(s, 10) / 5 - std::pow(s, 4));
  const InteractionLaw law = make_law(r0, beta * beta * eps * std::pow(r0, 3));
  // Nested quadrature at 1e-10 / 1e-11 relative accuracy; scale: the repulsive term alone.
  const double scale = pi * beta * eps * r0 * r0 * (std::pow(s, 10) / 5 + std::pow(s, 4));
  check_close(force, expected, 1e-9, scale);
  check_close(cgc::model::body_force(law, h).value / beta, force, 1e-9, scale);
}

TEST_CASE("law: E3 through the depth gives E4, E4 integrates to the energy", "[law]") {
  const double r0 = GENERATE(1.0, 0.4), w0 = 0.8;
  const InteractionLaw law = make_law(r0, w0);
  const double r = r0 * GENERATE(0.55, 0.6368, 0.8, 1.0, 2.0, 7.0, 30.0);
  CAPTURE(r0, r);
  const Scalar b = [&](double z) { return cgc::model::body_force(law, z).value; };
  const Scalar T = [&](double z) { return cgc::model::surface_traction(law, z).value; };
  // Quadrature at 1e-12 of the scale (the magnitudes of the repulsive and attractive parts:
  // near the equilibrium gap the integrals cancel to ~0, so a relative target cannot be met).
  const double s = r0 / r;
  const double t_scale = pi * w0 * (std::pow(s, 9) / 45 + std::pow(s, 3) / 3);
  const double e_scale = pi * w0 * r0 * (std::pow(s, 8) / 360 + s * s / 6);
  check_close(integrate(b, r, INFINITY, 1e-12, 1e-12 * t_scale),
              cgc::model::surface_traction(law, r).value, 1e-11, t_scale);
  check_close(integrate(T, r, INFINITY, 1e-12, 1e-12 * e_scale), cgc::model::surface_energy(law, r),
              1e-11, e_scale);
  // (E1) value against its formula, written out here.
  const double eps = 1.3, s6 = std::pow(s, 6);
  check_close(cgc::model::pair_potential(eps, r0, r).value, eps * (s6 * s6 - 2 * s6), 1e-15,
              eps * (s6 * s6 + 2 * s6));
}

TEST_CASE("law: derivatives against central differences", "[law]") {
  // cutoff 10 r0, taper over [8, 10] r0: the sweep runs through the exact part and the taper.
  const double r0 = GENERATE(1.0, 0.4);
  const InteractionLaw law = make_law(r0, 1.3, 10 * r0, 2 * r0);
  const InteractionLaw exact = make_law(r0, 1.3);
  const double r = r0 * GENERATE(0.5, 0.6, 0.6368, 0.7647, 0.9, 1.3, 2.0, 4.0, 7.9, 8.001, 8.5,
                                 9.0, 9.5, 9.9, 9.999);
  const double h = 1e-6 * r;  // the stencil never reaches the kinks at 8 and 10 r0
  CAPTURE(r0, r);
  using Law = LawValue (*)(const InteractionLaw&, double);
  const Law laws[] = {&cgc::model::body_force, &cgc::model::surface_traction};
  // Truncation h^2 |f'''| / 6 <= 1e-12 * 2184/6 |f|/r (s^12 has the largest third derivative,
  // 12 13 14 s^12 / r^3) and roundoff ~ eps |f| / h = 2e-10 |f| / r: 1e-8 of the scale
  // |f'| + |f|/r (the latter keeps the scale finite where f' = 0) bounds both with margin.
  // The scale is the untapered law's: near the cutoff the taper sends T' to 0 while the
  // stencil's truncation keeps the taper's third derivative 12/taper^3.
  for (Law f : laws) {
    const Scalar value = [&](double z) { return f(law, z).value; };
    const LawValue v = f(exact, r);
    check_close(central_difference(value, r, h), f(law, r).derivative, 1e-8,
                std::abs(v.derivative) + std::abs(v.value) / r);
  }
  const Scalar energy = [&](double z) { return cgc::model::surface_energy(exact, z); };
  const LawValue t = cgc::model::surface_traction(exact, r);
  check_close(-central_difference(energy, r, h), t.value, 1e-8,
              std::abs(t.value) + std::abs(cgc::model::surface_energy(exact, r)) / r);
  const double eps = 0.9;
  const Scalar phi = [&](double z) { return cgc::model::pair_potential(eps, r0, z).value; };
  const LawValue p = cgc::model::pair_potential(eps, r0, r);
  check_close(central_difference(phi, r, h), p.derivative, 1e-8,
              std::abs(p.derivative) + std::abs(p.value) / r);
}

TEST_CASE("law: adhesion switched off keeps only the repulsive wall", "[law]") {
  // attraction = false drops the r^-3 (E4) and r^-4 (E3) terms: what remains is the repulsive
  // term alone, written out here, with its derivative and energy consistent (FD as above).
  InteractionLaw law = make_law(1.0, 1.3);
  law.attraction = false;
  const double r = GENERATE(0.5, 0.8, 1.0, 1.5, 3.0);
  const double s = 1.0 / r, c = pi * 1.3;
  CAPTURE(r);
  check_close(cgc::model::surface_traction(law, r).value, c * std::pow(s, 9) / 45.0, 1e-15, c * std::pow(s, 9));
  check_close(cgc::model::body_force(law, r).value, c * std::pow(s, 10) / 5.0, 1e-15, c * std::pow(s, 10));
  check_close(cgc::model::surface_energy(law, r), c * std::pow(s, 8) / 360.0, 1e-15, c * std::pow(s, 8));
  CHECK(cgc::model::surface_traction(law, r).value > 0);  // repulsive at every gap
  const double h = 1e-6 * r;
  using Law = LawValue (*)(const InteractionLaw&, double);
  for (Law f : {static_cast<Law>(&cgc::model::body_force), static_cast<Law>(&cgc::model::surface_traction)}) {
    const Scalar value = [&](double z) { return f(law, z).value; };
    const LawValue v = f(law, r);
    check_close(central_difference(value, r, h), v.derivative, 1e-8, std::abs(v.derivative) + std::abs(v.value) / r);
  }
  const Scalar energy = [&](double z) { return cgc::model::surface_energy(law, z); };
  check_close(-central_difference(energy, r, h), cgc::model::surface_traction(law, r).value, 1e-8,
              std::abs(cgc::model::surface_traction(law, r).value) + std::abs(cgc::model::surface_energy(law, r)) / r);
}

TEST_CASE("law: the cut-off is exactly zero beyond and C1 at both ends of the taper", "[law]") {
  const double r0 = 0.4;
  const double cutoff = r0 * GENERATE(3.0, 10.0, 25.0);
  const double taper = cutoff * GENERATE(0.1, 0.5);
  CAPTURE(cutoff, taper);
  const InteractionLaw law = make_law(r0, 0.7, cutoff, taper);
  const InteractionLaw exact = make_law(r0, 0.7);
  for (double r : {cutoff, std::nextafter(cutoff, INFINITY), 1.5 * cutoff, 1e6 * cutoff}) {
    CHECK(cgc::model::surface_traction(law, r).value == 0.0);
    CHECK(cgc::model::surface_traction(law, r).derivative == 0.0);
    CHECK(cgc::model::body_force(law, r).value == 0.0);
    CHECK(cgc::model::body_force(law, r).derivative == 0.0);
  }
  // At the cutoff the taper s = 3u^2 - 2u^3 (u = (cutoff - r)/taper) vanishes with s' = 0, so
  // |T| <= 3 u^2 |f| and |T'| <= (6u |f| / taper + 3u^2 |f'|). The 1 % covers the change of f over
  // the tiny u used here (u <= 1e-4).
  for (double u : {1e-4, 1e-5, 1e-6}) {
    const double r = cutoff - u * taper;
    const LawValue f = cgc::model::surface_traction(exact, r), t = cgc::model::surface_traction(law, r);
    CAPTURE(u);
    CHECK(std::abs(t.value) <= 1.01 * 3 * u * u * std::abs(f.value));
    CHECK(std::abs(t.derivative) <=
          1.01 * (6 * u * std::abs(f.value) / taper + 3 * u * u * std::abs(f.derivative)));
  }
  // At cutoff - taper the exact law meets the tapered one: across [r1 - d, r1 + d] the value
  // changes by 2 d f' (up to O(d^2)), the derivative by at most d (2|f''| + 6|f|/taper^2)
  // (second derivatives of the two sides; s'' = -6/taper^2 at u = 1). A jump fails both.
  const double r1 = cutoff - taper;
  const Scalar df = [&](double z) { return cgc::model::surface_traction(exact, z).derivative; };
  const double f2 = central_difference(df, r1, 1e-5 * r1);
  const LawValue f1 = cgc::model::surface_traction(exact, r1);
  for (double d : {1e-4 * taper, 1e-6 * taper}) {
    const LawValue lo = cgc::model::surface_traction(law, r1 - d), hi = cgc::model::surface_traction(law, r1 + d);
    CAPTURE(d);
    CHECK(std::abs(hi.value - lo.value) <= 1.01 * 2 * d * std::abs(f1.derivative));
    CHECK(std::abs(hi.derivative - lo.derivative) <=
          1.01 * d * (2 * std::abs(f2) + 6 * std::abs(f1.value) / (taper * taper)));
  }
}

TEST_CASE("law: cutoff_work_error is the integral of what the cut removes", "[law]") {
  const double r0 = GENERATE(1.0, 0.4);
  const double cutoff = r0 * GENERATE(2.0, 5.0, 10.0, 40.0);
  const double taper = cutoff * GENERATE(0.0, 0.1, 0.5);
  CAPTURE(r0, cutoff, taper);
  const InteractionLaw law = make_law(r0, 1.1, cutoff, taper);
  const InteractionLaw exact = make_law(r0, 1.1);
  const Scalar removed = [&](double r) {
    return cgc::model::surface_traction(exact, r).value - cgc::model::surface_traction(law, r).value;
  };
  const double r1 = cutoff - taper;
  const double numeric = (taper > 0 ? integrate(removed, r1, cutoff) : 0.0) +
                         integrate(removed, cutoff, INFINITY);
  // Quadrature at 1e-12 relative; the library's 16-point Gauss rule on a degree-3 times
  // r^-3, r^-9 integrand over the taper is accurate to well below 1e-10.
  check_close(cgc::model::cutoff_work_error(law), std::abs(numeric), 1e-10, std::abs(numeric));
  CHECK(cgc::model::cutoff_work_error(exact) == 0.0);
}

TEST_CASE("law: truncation error of the cut-off relative to the work of adhesion", "[law]") {
  struct Row {
    double cutoff, taper, relative;
  };
  // The table at the top of this file, to its 4 digits.
  const std::vector<Row> rows = {
      {5, 0, 2.163e-2},    {10, 0, 5.406e-3},   {20, 0, 1.352e-3},  {40, 0, 3.379e-4},
      {5, 1, 2.690e-2},    {10, 1, 6.000e-3},   {20, 1, 1.422e-3},  {40, 1, 3.465e-4},
      {5, 1.25, 2.860e-2}, {10, 2.5, 7.149e-3}, {20, 5, 1.787e-3}, {40, 10, 4.468e-4}};
  for (const Row& row : rows) {
    const InteractionLaw law = make_law(1.0, 1.0, row.cutoff, row.taper);
    CAPTURE(row.cutoff, row.taper);
    // Rounding to 4 digits: at most half a unit of the last digit, < 5e-4 relative.
    check_close(cgc::model::cutoff_work_error(law) / cgc::model::work_of_adhesion(law), row.relative, 5e-4,
                row.relative);
  }
  // Without a taper the removed tail is -surface_energy(cutoff) = pi r0 w0 [(1/6) s^2 - s^8/360].
  const double s = 1.0 / 40;
  const InteractionLaw law = make_law(1.0, 1.0, 40.0, 0.0);
  check_close(cgc::model::cutoff_work_error(law), pi * (s * s / 6 - std::pow(s, 8) / 360), 1e-14,
              cgc::model::cutoff_work_error(law));
}

TEST_CASE("law: validate rejects bad parameters with a message naming them", "[law]") {
  using Catch::Matchers::Contains;
  InteractionLaw law;
  REQUIRE_NOTHROW(law.validate());
  law.w0 = 0;  // no adhesion is allowed
  REQUIRE_NOTHROW(law.validate());
  law.w0 = -0.1;
  REQUIRE_THROWS_WITH(law.validate(), Contains("w0"));
  law = InteractionLaw{};
  for (double r0 : {0.0, -1.0, std::nan(""), HUGE_VAL}) {
    law.r0 = r0;
    REQUIRE_THROWS_WITH(law.validate(), Contains("r0"));
  }
  law = InteractionLaw{};
  law.w0 = HUGE_VAL;
  REQUIRE_THROWS_WITH(law.validate(), Contains("w0"));
  law = InteractionLaw{};
  // Below the maximum-tension gap 0.7647 and up to r0 = 1, where half the work of adhesion lies beyond.
  for (double cutoff : {0.5, 0.6, 0.7, 0.8, 0.9, 1.0, -1.0, std::nan("")}) {
    law.cutoff = cutoff;
    REQUIRE_THROWS_AS(law.validate(), std::invalid_argument);
    REQUIRE_THROWS_WITH(law.validate(), Contains("cutoff"));
  }
  law = InteractionLaw{};
  law.cutoff = 5;
  law.taper = -1;
  REQUIRE_THROWS_WITH(law.validate(), Contains("taper"));
  law.taper = 4.5;  // would start the taper before the maximum tension at 0.7647
  REQUIRE_THROWS_WITH(law.validate(), Contains("taper"));
  law.taper = 4.2;  // ... after it, but before r0
  REQUIRE_THROWS_WITH(law.validate(), Contains("taper"));
  law.taper = 4.0;
  REQUIRE_NOTHROW(law.validate());
}
