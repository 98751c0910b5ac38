#pragma once
// Maugis-Dugdale oracle (Maugis 1992; MODEL.md §3): elastic spheres (or sphere on flat) with a
// Dugdale cohesive zone of stress sigma0 over a <= r <= c, which opens to h0 = w/sigma0 at r = c.
// Maugis' scaling, K = 4E*/3, w = dgamma:
//   A = a (K/(pi w R^2))^(1/3), Pbar = P/(pi w R), Dbar = delta/(pi^2 w^2 R/K^2)^(1/3),
//   lambda = 2 sigma0 (R/(pi w K^2))^(1/3), m = c/a, C = c (K/(pi w R^2))^(1/3) = m A.
// Internally the curve is parametrised by (A, q), q = sqrt(C^2 - A^2) (= A sqrt(m^2-1)), which
// stays finite and well conditioned both as A -> 0 (m -> inf) and as m -> 1 (JKR):
//   (M1) (lambda/2) [A q + (q^2 - A^2) theta] + (4 lambda^2/3) [q theta - C + A] = 1,
//   (M2) Pbar = A^3 - lambda [A q + C^2 theta],   (M3) Dbar = A^2 - (4/3) lambda q,
// theta = atan(q/A) = arccos(1/m). Signs: P > 0 compressive, delta > 0 approach from first touch.
#include <optional>
#include <utility>
#include <vector>

#include "cgc/model/law.hpp"

namespace cgc::model::maugis {

// ---------------------------------------------------------------- nondimensional (A, lambda)

// One equilibrium state on the contact branch.
struct State {
  double A;     // Hertz-zone radius a in Maugis' scale
  double C;     // cohesive-zone outer radius c in the same scale
  double m;     // c/a; +infinity at the A -> 0 end
  double Pbar;  // load P/(pi w R)
  double Dbar;  // approach delta/(pi^2 w^2 R/K^2)^(1/3)
};

// Derivatives along the curve (M1 differentiated implicitly).
struct Slope {
  double dC_dA;
  double dPbar_dA;
  double dDbar_dA;
};

// Solves (M1) for the cohesive zone and evaluates (M2), (M3). A = 0 gives the contact edge.
// Throws std::invalid_argument unless lambda > 0 and A >= 0 (both finite).
State solve(double lambda, double A);
Slope slope(double lambda, double A);

// The A -> 0 end of the contact branch in closed form: q0 solves
// (pi lambda/4) q^2 + (4 lambda^2/3)(pi/2 - 1) q = 1, then Pbar = -(pi lambda/2) q0^2 and
// Dbar = -(4/3) lambda q0. The surfaces just touch at the axis, the cohesive zone has radius q0.
// Maugis' equations describe contact only; the states before touching (centre gap between 0 and
// h0, a cohesive disc without contact) are outside the model.
State contact_edge(double lambda);

// n states for A in (0, A_max], ordered along the curve, denser near A = 0 (A_k = A_max (k/n)^2).
std::vector<State> sample_curve(double lambda, double A_max, int n);

// Where an instability sits on the contact branch.
enum class Where {
  stationary,    // an interior stationary point of Pbar(A) or Dbar(A)
  contact_edge,  // the A -> 0 end (the curve is monotonic there)
  none           // no instability: the curve is followed without a jump
};

struct Transition {
  Where where;
  State state;
};

// Retraction from large A under load control: the stationary point of Pbar(A) with the largest
// A (the first one met coming down), else the contact edge. Found by Brent on dPbar/dA.
Transition load_control_pulloff(double lambda);
// The same for Dbar(A) under displacement control; the state carries the load there.
Transition displacement_control_pulloff(double lambda);

// Approach under displacement control. If Dbar(A) rises from the contact edge to a local maximum,
// the small-A branch is stable up to it and the bodies jump there (where = stationary). If Dbar
// falls from the edge, the edge itself is unstable: the jump starts there (contact_edge). If Dbar
// rises monotonically, there is no jump (none; from = to = the edge). `to` is the stable state
// on the large-A branch at the same Dbar.
struct JumpIn {
  Where where;
  State from;
  State to;
};
JumpIn displacement_control_jump_in(double lambda);

const char* to_string(Where where);

// ------------------------------------------------------------------------------- dimensional

// 1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2; E = +infinity is a rigid body.
double effective_modulus(double E1, double nu1, double E2, double nu2);
// lambda = 2 sigma0 (R/(pi dgamma K^2))^(1/3), K = 4 E*/3, and its inverse.
double maugis_lambda(double sigma0, double dgamma, double R, double E_star);
double dugdale_stress(double lambda, double dgamma, double R, double E_star);

struct Parameters {
  double R = 0.0;  // effective radius, 1/R = 1/R1 + 1/R2
  double E1 = 0.0, nu1 = 0.0, E2 = 0.0, nu2 = 0.0;  // E = +infinity: rigid
  std::optional<double> E_star;                   // given directly: E1 .. nu2 are not read
  double dgamma = 0.0;                            // work of adhesion w; 0 gives Hertz
  std::optional<double> sigma0;                   // Dugdale stress, or ...
  std::optional<double> lambda;                   // ... Maugis' lambda: exactly one of the two

  void validate() const;  // throws std::invalid_argument naming the parameter and its range
};

// A dimensional state; r_s is where the pressure changes sign (0 if it is tensile throughout).
struct ContactState {
  double a, c, r_s, P, delta;
};

class Model {
 public:
  explicit Model(const Parameters& parameters);  // validates

  double R() const { return R_; }
  double E_star() const { return E_star_; }
  double K() const { return 4.0 * E_star_ / 3.0; }
  double dgamma() const { return w_; }
  double sigma0() const { return sigma0_; }
  double lambda() const { return lambda_; }  // +infinity when dgamma = 0 and sigma0 is given
  double h0() const { return w_ / sigma0_; }
  double length_scale() const;    // (pi w R^2/K)^(1/3): a = A * this
  double force_scale() const;     // pi w R
  double approach_scale() const;  // (pi^2 w^2 R/K^2)^(1/3)

  ContactState at_contact_radius(double a) const;  // a >= 0
  ContactState dimensional(const State& state) const;
  // Normal pressure (positive compressive): Hertz minus the cohesive part for r < a, -sigma0 in
  // the cohesive zone, 0 beyond c.
  double pressure(const ContactState& state, double r) const;

  ContactState load_control_pulloff() const;
  ContactState displacement_control_pulloff() const;
  std::pair<ContactState, ContactState> jump_in() const;  // {from, to}

 private:
  double R_, E_star_, w_, sigma0_, lambda_;
  double sign_change_radius(double a, double c) const;
};

// ------------------------------------------------------------------- mapping from the CGC law

// The Dugdale zone that matches the law (E4) without cut-off: dgamma = work_of_adhesion(),
// sigma0 = max_tension(), h0 = dgamma/sigma0.
struct LawMapping {
  double dgamma, sigma0, h0;
};
LawMapping map_law(const InteractionLaw& law);
// The lambda that the law's maximum tension implies for radius R and modulus E_star.
double implied_lambda(const InteractionLaw& law, double R, double E_star);

}  // namespace cgc::model::maugis
