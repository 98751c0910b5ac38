#include "cgc/model/law.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cgc/core/math.hpp"

namespace cgc::model {

namespace {

// Cubic taper s(r): 1 up to cutoff - taper, 0 from cutoff on, C1 in between.
LawValue taper_factor(const InteractionLaw& law, double r) {
  if (!std::isfinite(law.cutoff)) return {1.0, 0.0};
  if (r >= law.cutoff) return {0.0, 0.0};
  const double r1 = law.cutoff - law.taper;
  if (r <= r1) return {1.0, 0.0};
  // s = 1 - 3 xi^2 + 2 xi^3 in factored form: near the cutoff the expanded form loses all
  // relative accuracy to cancellation against 1.
  const double xi = (r - r1) / law.taper, u = 1.0 - xi;
  return {u * u * (1.0 + 2.0 * xi), -6.0 * xi * u / law.taper};
}

LawValue tapered(const InteractionLaw& law, double r, LawValue f) {
  const LawValue s = taper_factor(law, r);
  return {f.value * s.value, f.derivative * s.value + f.value * s.derivative};
}
}  // namespace

InteractionLaw scene_law(double w0, double cutoff) {
  InteractionLaw law;
  law.w0 = w0;
  if (cutoff < 1e299) {
    law.cutoff = cutoff;
    law.taper = 0.1 * cutoff;
  }
  return law;
}

void InteractionLaw::validate() const {
  auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
  if (!(r0 > 0 && std::isfinite(r0))) fail("interaction law: r0 must be > 0 and finite, got " + std::to_string(r0));
  if (!(w0 >= 0 && std::isfinite(w0))) fail("interaction law: w0 must be >= 0 and finite, got " + std::to_string(w0));
  // The law must be exact up to r0 at least: through its repulsive core and its peak tension
  // (at 5^(-1/6) r0), with the attraction beyond r0, half the work of adhesion, cut or tapered
  // only. A cut-off nearer than that removes the attraction itself.
  if (!(cutoff > r0)) fail("interaction law: cutoff must exceed r0, got " + std::to_string(cutoff));
  if (!(taper >= 0) || (std::isfinite(cutoff) && !(cutoff - taper >= r0)))
    fail("interaction law: taper must be in [0, cutoff - r0] (the law exact up to r0), got " + std::to_string(taper));
}

LawValue pair_potential(double eps, double r0, double r) {
  const double s6 = std::pow(r0 / r, 6);
  return {eps * (s6 * s6 - 2.0 * s6), eps * (-12.0 * s6 * s6 + 12.0 * s6) / r};
}

LawValue body_force(const InteractionLaw& law, double r) {
  const double s = law.r0 / r, s2 = s * s, s4 = s2 * s2, s10 = s4 * s4 * s2;
  const double c = pi * law.w0 / law.r0;
  const double a = law.attraction ? 1.0 : 0.0;
  return tapered(law, r, {c * (s10 / 5.0 - a * s4), c * (-2.0 * s10 + 4.0 * a * s4) / r});
}

LawValue surface_traction(const InteractionLaw& law, double r) {
  const double s = law.r0 / r, s3 = s * s * s, s9 = s3 * s3 * s3;
  const double c = pi * law.w0;
  const double a = law.attraction ? 1.0 : 0.0;
  return tapered(law, r, {c * (s9 / 45.0 - a * s3 / 3.0), c * (-s9 / 5.0 + a * s3) / r});
}

double surface_energy(const InteractionLaw& law, double r) {
  const double s2 = std::pow(law.r0 / r, 2), s8 = s2 * s2 * s2 * s2;
  return pi * law.w0 * law.r0 * (s8 / 360.0 - (law.attraction ? s2 / 6.0 : 0.0));
}

double equilibrium_gap(const InteractionLaw& law) { return std::pow(15.0, -1.0 / 6.0) * law.r0; }
double max_tension_gap(const InteractionLaw& law) { return std::pow(5.0, -1.0 / 6.0) * law.r0; }
double max_tension(const InteractionLaw& law) {
  return pi * law.w0 * (std::sqrt(5.0) / 3.0 - std::pow(5.0, 1.5) / 45.0);
}
double work_of_adhesion(const InteractionLaw& law) {
  return pi * law.w0 * law.r0 * std::cbrt(15.0) / 8.0;
}

double cutoff_work_error(const InteractionLaw& law) {
  if (!std::isfinite(law.cutoff)) return 0.0;
  // Beyond r1 the exact law integrates to surface_energy(r1); the tapered one to the integral of
  // T s over the taper, taken with a 16-point Gauss rule (exact to far below the error itself).
  const double r1 = law.cutoff - law.taper;
  static const double xg[8] = {0.0950125098376374, 0.2816035507792589, 0.4580167776572274,
                               0.6178762444026438, 0.7554044083550030, 0.8656312023878318,
                               0.9445750230732326, 0.9894009349916499};
  static const double wg[8] = {0.1894506104550685, 0.1826034150449236, 0.1691565193950025,
                               0.1495959888165767, 0.1246289712555339, 0.0951585116824928,
                               0.0622535239386479, 0.0271524594117541};
  double kept = 0.0;
  for (int i = 0; i < 8; ++i)
    for (int sign : {-1, 1}) {
      const double r = r1 + 0.5 * law.taper * (1.0 + sign * xg[i]);
      kept += 0.5 * law.taper * wg[i] * surface_traction(law, r).value;
    }
  return std::abs(surface_energy(law, r1) - kept);
}

}  // namespace cgc::model
