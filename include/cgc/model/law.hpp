#pragma once
// The coarse-grained Lennard-Jones interaction law (MODEL.md §1): the pair potential (E1), the
// body force of a half-space (E3) and the surface traction of two half-spaces (E4), each with
// its first derivative in the distance r. Sign convention: positive = repulsive, acting along the
// neighbour's outward normal n_p, so the traction on body k is t_k = T(r) n_p.
#include <limits>

namespace cgc::model {

struct InteractionLaw {
  double r0 = 1.0;  // equilibrium spacing of the pair potential
  double w0 = 1.0;  // adhesion energy density beta_01 beta_02 eps r0^3 = A_H / (2 pi^2 r0^3)
  // Beyond `cutoff` the law is exactly zero. A cubic taper over [cutoff - taper, cutoff] keeps the
  // traction C1, so Newton sees no jump; inside cutoff - taper the law is exact. Infinity: no cut.
  double cutoff = std::numeric_limits<double>::infinity();
  double taper = 0.0;
  // false: the attractive terms are dropped and only the repulsive wall remains ("adhesion
  // switched off", the reference that shows what adhesion adds). The closed forms below
  // (gaps, tension, work of adhesion) describe the full law.
  bool attraction = true;

  void validate() const;  // throws std::invalid_argument naming the bad parameter
};

// The law of adhesion energy density w0 cut at `cutoff` (>= 1e299: no cut) with a taper over
// its last tenth, the scenes' choice.
InteractionLaw scene_law(double w0, double cutoff);

// A scalar law value and its derivative d/dr.
struct LawValue {
  double value;
  double derivative;
};

// (E1) phi(r) = eps [(r0/r)^12 - 2 (r0/r)^6], per pair; no cut-off (it is never integrated here).
LawValue pair_potential(double eps, double r0, double r);

// (E3) force per current volume of body k, beta_k b_k . n_p = pi w0/r0 [(1/5)(r0/r)^10 - (r0/r)^4].
LawValue body_force(const InteractionLaw& law, double r);

// (E4) force per current area of body k, T(r) = pi w0 [(1/45)(r0/r)^9 - (1/3)(r0/r)^3].
LawValue surface_traction(const InteractionLaw& law, double r);

// Interaction energy per area of two half-spaces at gap r, the integral of T from r to infinity
// (no cut-off): pi w0 r0 [(1/360)(r0/r)^8 - (1/6)(r0/r)^2].
double surface_energy(const InteractionLaw& law, double r);

// Closed forms of (E4) without cut-off (MODEL.md §1), used to map the law onto Maugis-Dugdale.
double equilibrium_gap(const InteractionLaw& law);    // T = 0: 15^(-1/6) r0
double max_tension_gap(const InteractionLaw& law);    // T' = 0: 5^(-1/6) r0
double max_tension(const InteractionLaw& law);        // -T there: pi w0 (sqrt5/3 - 5^1.5/45)
double work_of_adhesion(const InteractionLaw& law);   // dgamma = -surface_energy(gap): pi w0 r0 15^(1/3)/8

// The work of adhesion that the cut-off removes (the tail beyond `cutoff - taper` is not
// integrated exactly); relative to work_of_adhesion() it is the truncation error of the cut.
double cutoff_work_error(const InteractionLaw& law);

}  // namespace cgc::model
