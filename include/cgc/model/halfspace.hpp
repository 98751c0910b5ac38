#pragma once
// The half-space oracle (issue 20): the sphere scene (MODEL.md §3) in the linear theory that
// Maugis, JKR, DMT and the boundary-element solutions of the Lennard-Jones sphere (Greenwood
// 1997, Feng 2000) assume, with cgc's own law (E4) instead of a Dugdale zone. Two linear-elastic
// half-spaces of combined modulus E* (1/E* = (1-nu1^2)/E1 + (1-nu2^2)/E2) carry the traction
// T(h) along their fixed common normal; the gap at radius rho is
//   h(rho) = g(rho) - u + w(rho),  w(rho) = (1/(pi E*)) int_0^inf T(h(t)) 4 t K(k)/(rho + t) dt,
// k = 2 sqrt(rho t)/(rho + t): g the undeformed gap (Profile), u the approach (the overlap of the
// undeformed shapes, the sphere scene's u), w the combined normal displacement of the two
// surfaces (T > 0 repulsive pushes them apart).
//
// Discretisation: rings (Rings) with T uniform on each, taken at its mid radius (collocation),
// and the ring's influence in closed form (Johnson, Contact Mechanics §3.4: a ring is a disc
// minus a smaller one). The equations are
//   F_i(h, u) = h_i - g(rho_i) + u - sum_j C_ij T(h_j) = 0,   P = sum_j T(h_j) area_j.
// Why this form: the unknowns are the gaps, on which T depends alone, so the Jacobian
// I - C diag(T') is dense but small (a few hundred rings) and exact; the law needs no
// regularisation and both sides of the contact edge are treated alike. The path through the
// limit points is followed in halfspace_path.hpp.
#include <Eigen/Dense>

#include <limits>
#include <vector>

#include "cgc/model/law.hpp"

namespace cgc::model::halfspace {

// The undeformed gap between the facing surfaces of two spheres (R2 = infinity: a sphere on a
// flat), exact or in the paraboloid approximation rho^2/(2R).
struct Profile {
  enum class Shape { sphere, paraboloid };
  Shape shape = Shape::sphere;
  double R1 = 1.0;
  double R2 = std::numeric_limits<double>::infinity();

  double R() const;       // effective radius R1 R2 / (R1 + R2)
  // Largest radius at which the facing surfaces exist: the smaller sphere's radius (its
  // hemisphere, as the sphere scene meshes it); infinity for the paraboloid.
  double extent() const;
  double gap(double rho) const;  // rho <= extent()
  void validate() const;         // throws std::invalid_argument naming the parameter
};

const char* to_string(Profile::Shape shape);  // "sphere", "paraboloid"

// The annuli [edge_j, edge_{j+1}], their collocation radii and areas.
struct Rings {
  std::vector<double> edge;    // n + 1 radii, edge[0] = 0
  std::vector<double> centre;  // (edge_j + edge_{j+1}) / 2
  std::vector<double> area;    // pi (edge_{j+1}^2 - edge_j^2)
  int size() const { return static_cast<int>(centre.size()); }
};

// n rings whose edges are rho(j/n) of one C1 map: equal widths over [0, fine_radius] (where the
// contact edge and the tensile zone sweep) for the first fine_fraction of them, then widths
// changing geometrically from there to outer_radius. Doubling n halves every width, so the
// discretisation error falls at a fixed order. Throws std::invalid_argument on bad arguments.
Rings graded_rings(int n, double fine_radius, double outer_radius, double fine_fraction = 0.8);

// The combined normal displacement at radius rho of a uniform unit pressure on the disc of
// radius a, times E* (Johnson §3.4; K, E complete elliptic integrals of modulus k):
//   rho <= a: (4 a / pi) E(rho/a);   rho > a: (4 rho / pi) [E(a/rho) - (1 - a^2/rho^2) K(a/rho)].
double disc_displacement(double rho, double a);

// C_ij: the displacement at rings.centre[i] of a unit pressure on ring j (a disc minus the disc
// inside it), divided by E*.
Eigen::MatrixXd influence_matrix(const Rings& rings, double E_star);

// The discrete problem: the profile and law at the rings, the influence matrix, and what a state
// h (the gaps at the collocation radii) carries.
class HalfSpace {
 public:
  // Throws std::invalid_argument if the law, E* or the profile is invalid, or the rings reach
  // beyond the profile's extent.
  HalfSpace(const Profile& profile, const InteractionLaw& law, double E_star, Rings rings);

  int size() const { return rings_.size(); }
  const Rings& rings() const { return rings_; }
  const Profile& profile() const { return profile_; }
  const InteractionLaw& law() const { return law_; }
  double E_star() const { return E_star_; }
  const Eigen::MatrixXd& influence() const { return C_; }

  Eigen::VectorXd undeformed_gap(double u) const;  // g(rho_i) - u: the rigid bodies' gaps
  Eigen::VectorXd residual(const Eigen::VectorXd& h, double u) const;  // F(h, u); dF/du = 1
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& h) const;            // dF/dh = I - C diag(T')
  Eigen::VectorXd traction(const Eigen::VectorXd& h) const;            // T(h_j), > 0 repulsive
  Eigen::VectorXd traction_slope(const Eigen::VectorXd& h) const;      // T'(h_j)
  double load(const Eigen::VectorXd& h) const;                         // P = sum_j T(h_j) area_j
  Eigen::VectorXd load_gradient(const Eigen::VectorXd& h) const;       // dP/dh_j = T'(h_j) area_j
  // The outermost radius where the traction changes sign from compressive (inside) to tensile,
  // linear in rho between collocation radii; 0 where nothing is compressive.
  double contact_radius(const Eigen::VectorXd& h) const;
  // The part of the load carried by the rings whose collocation radius exceeds rho.
  double load_beyond(const Eigen::VectorXd& h, double rho) const;

 private:
  Profile profile_;
  InteractionLaw law_;
  double E_star_;
  Rings rings_;
  Eigen::VectorXd g_;  // g(rho_i)
  Eigen::MatrixXd C_;
};

// The attraction that the rings leave out: the load of the rigid profile at approach u beyond
// the outer radius, out to the profile's extent (the deformation there, of the order
// P/(pi E* rho), is far below the gap and is neglected). Zero for spheres that end there.
double truncated_load(const HalfSpace& system, double u);

// Tabor's parameter mu = (R dgamma^2 / (E*^2 z0^3))^(1/3) of the law (dgamma its work of
// adhesion, z0 its equilibrium gap): mu -> infinity is JKR, mu -> 0 DMT.
double tabor_parameter(const InteractionLaw& law, double R, double E_star);

}  // namespace cgc::model::halfspace
