#pragma once
// The volume measure of a Q1 cell and the molecular density it gives (MODEL.md §1): a body's
// current density is beta = beta_0 / J. With Q1P0 cells (q1p0.hpp) J is the cell's mean
// dilatation theta_e = v_e / V_e, the measure the element's pressure is conjugate to: one value
// per cell, its gradient the dv_e/dx the bulk element uses (docs/theory.md, "Current densities",
// says why this measure and not det F at a point).
//
// Cells as in q1p0.hpp: the hexahedron with 3 dofs per node, the axisymmetric ring (r, z) with
// 2 (its volume is that of the full 360-degree ring); and the 9-node ring of Q2P1 (q2p1.hpp),
// whose mean dilatation J_k the second-order contact face (AxisymEdge3) carries. Gradients
// node-major, [x0, y0, z0, x1, ...].
#include <Eigen/Core>

#include "cgc/element/q1p0.hpp"
#include "cgc/element/q2p1.hpp"

namespace cgc::element {

// J and dJ/dx over the N node dofs of one cell. The default, J = 1 without a gradient, is a body
// at its reference density.
template <int N>
struct Dilatation {
  double J = 1;
  Eigen::Matrix<double, N, 1> gradient = Eigen::Matrix<double, N, 1>::Zero();
};

// The current volume per unit volume of the cell's parameter domain at the point xi,
// dv/dxi = det(dx/dxi) (ring: 2 pi r det(d(r, z)/dxi)), with its derivative in the node
// coordinates (column a: node a) if `gradient`.
template <int Dim, int Nodes = (1 << Dim)>
struct VolumeDensity {
  double dv = 0;
  Eigen::Matrix<double, Dim, Nodes> gradient;
};
VolumeDensity<3> volume_density(const HexCoords& x, const Eigen::Vector3d& xi, bool gradient);
VolumeDensity<2> volume_density(const AxisymCoords& x, const Eigen::Vector2d& xi, bool gradient);
VolumeDensity<2, 9> volume_density(const AxisymQ2Coords& x, const Eigen::Vector2d& xi, bool gradient);

// The cell's volume and its gradient: 2 Gauss points per direction integrate dv/dxi of a Q1
// cell exactly (degree 2 per direction), the rule q1p0.hpp integrates theta with. The 9-node
// ring's dv/dxi = 2 pi r det(j) has degree 5 per direction (r biquadratic: 2; det j =
// r_xi z_eta - r_eta z_xi: 1 + 2 = 3), which 3 Gauss points per direction (exact to degree 5)
// integrate exactly: the 3x3 rule of q2p1.hpp.
template <int N>
struct CellVolume {
  double v = 0;
  Eigen::Matrix<double, N, 1> gradient = Eigen::Matrix<double, N, 1>::Zero();
};
CellVolume<24> cell_volume(const HexCoords& x);
CellVolume<8> cell_volume(const AxisymCoords& x);
CellVolume<18> cell_volume(const AxisymQ2Coords& x);

// theta_e = v(x) / V with its gradient, V the reference volume (that of X, or given).
Dilatation<24> mean_dilatation(const HexCoords& X, const HexCoords& x);
Dilatation<8> mean_dilatation(const AxisymCoords& X, const AxisymCoords& x);
Dilatation<18> mean_dilatation(const AxisymQ2Coords& X, const AxisymQ2Coords& x);
Dilatation<24> mean_dilatation(double V, const HexCoords& x);
Dilatation<8> mean_dilatation(double V, const AxisymCoords& x);
Dilatation<18> mean_dilatation(double V, const AxisymQ2Coords& x);

// The density factor beta / beta_0 = 1/J; NaN where J <= 0 (an inverted cell), so that the
// interaction terms that carry it report a domain error instead of a force.
double density_factor(double J);

}  // namespace cgc::element
