#pragma once
// Q2P1 axisymmetric bulk element for the Neo-Hookean solid (MODEL.md §2, E7–E9): the 9-node
// biquadratic ring (shape_q2.hpp) with a linear, element-discontinuous dilatation and pressure
// condensed on the element; the second-order sibling of axisym_q1p0 (q1p0.hpp), same conventions.
//
// Formulation. With P1 = span{1, R - Rc, Z - Zc} on the element (physical reference coordinates,
// not natural ones: with the mapped P1 the pressure converges one order lower on distorted
// quadrilaterals, Boffi & Gastaldi, Int. J. Numer. Meth. Fluids 39 (2002)) and Pr the L2 projection
// onto P1 in the reference measure dV = 2 pi R dA, the element energy is
//   finite: Pi_e(x) = int mu/2 (I1^(F) - 3) dV + int U(theta) dV,         theta = Pr(det F),
//   small:  Pi_e(x) = int mu dev(eps):dev(eps) dV + int K/2 (theta - 1)^2 dV,
//           theta = Pr(1 + tr eps) (the B-bar analogue).
// This is the Hu-Washizu functional int W_iso(F) + U(theta) + p (J - theta) dV with theta and p
// in P1, theta and p eliminated: stationarity in p gives theta = Pr(J), and then the p term
// vanishes. With P1 reduced to the constants it is Q1P0's mean dilatation. The force is
// dPi_e/dx = int W_iso' + p dJ/dx with p = Pr(U'(theta)) (the eliminated multiplier, in P1), the
// tangent d2Pi_e/dx2 (symmetric, consistent) adds the isochoric tangent, p d2J/dx2 and
// G^T M^-1 (int U''(theta) phi phi^T dV) M^-1 G, where phi is the P1 basis, M = int phi phi^T dV
// and G = int phi dJ/dx^T dV. Every integral, the projection's included, uses the 3x3 Gauss
// rule, so the condensation is exact for the discrete energy.
//
// Coordinates (r, z), nodes in shape_q2.hpp's order (corners counterclockwise, mid-sides, centre),
// dofs [r0, z0, r1, z1, ...] (18); F = [[dr/dR, dr/dZ, 0], [dz/dR, dz/dZ, 0], [0, 0, r/R]] and
// dV = 2 pi R dA, so energy and forces are those of the full 360-degree ring. Gauss point q sits at
// the natural coordinates of node q times sqrt(3/5) (point 8 is the element centre).
// X are reference, x current nodal coordinates, one node per column. No heap allocation.
#include <array>

#include <Eigen/Dense>

#include "cgc/element/q1p0.hpp"
#include "cgc/model/material.hpp"

namespace cgc::element {

using AxisymQ2Coords = Eigen::Matrix<double, 2, 9>;
using AxisymQ2Vector = Eigen::Matrix<double, 18, 1>;
using AxisymQ2Matrix = Eigen::Matrix<double, 18, 18>;

// Energy, internal force and (if tangent != nullptr) tangent of one element. Status as Q1P0's:
// inverted if det F <= 0 or r <= 0 at a Gauss point or theta <= 0 there (finite kinematics only),
// degenerate_reference if det(dX/dxi) <= 0 or R <= 0 at a Gauss point; energy is then +infinity,
// force and tangent zero.
ElementStatus axisym_q2p1(const model::NeoHookean& mat, Kinematics kin, const AxisymQ2Coords& X,
                          const AxisymQ2Coords& x, double& energy, AxisymQ2Vector& force,
                          AxisymQ2Matrix* tangent = nullptr);

// Output at the Gauss points: the pressure p = Pr(U'(theta)) of the force (small: K (theta - 1))
// and the Cauchy stress p I + (mu/J) dev(J^(-2/3) F F^T) (finite) or p I + 2 mu dev(eps)
// (small), components ordered (r, z, theta).
struct AxisymQ2P1Stress {
  std::array<double, 9> pressure{};
  std::array<Mat3, 9> gauss;
};

ElementStatus axisym_q2p1_stress(const model::NeoHookean& mat, Kinematics kin,
                                 const AxisymQ2Coords& X, const AxisymQ2Coords& x,
                                 AxisymQ2P1Stress& stress);

// Reference positions of the Gauss points (column q), to place the output stresses.
AxisymQ2Coords axisym_q2_gauss_points(const AxisymQ2Coords& X);

// The cell's projected dilatation theta = Pr(det F) (finite kinematics), the P1 field the bulk
// energy's U(theta) sees, for the current density beta_0 / theta of the ring's contact face
// (contact.hpp's pointwise overload for AxisymEdge3): unlike the cell's mean dilatation it varies
// linearly over the cell, as det F does to first order. theta(R, Z) = modes . phi(R, Z) with the
// basis phi = (1, (R - centre_R)/size, (Z - centre_Z)/size) of the formulation above, (R, Z) a
// reference position; gradient = d modes / d x over the cell's 18 dofs (node-major). The default is
// a body at its reference density: theta = 1 without a gradient.
struct ProjectedDilatation {
  Eigen::Vector3d modes = Eigen::Vector3d(1, 0, 0);
  Eigen::Matrix<double, 3, 18> gradient = Eigen::Matrix<double, 3, 18>::Zero();
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double size = 1;

  Eigen::Vector3d basis(const Eigen::Vector2d& X) const;
  double at(const Eigen::Vector2d& X) const { return modes.dot(basis(X)); }
  AxisymQ2Vector gradient_at(const Eigen::Vector2d& X) const { return gradient.transpose() * basis(X); }
};

// theta of cell x (reference X) into *theta; status as axisym_q2p1's with finite kinematics
// (inverted also if theta <= 0 at a Gauss point), theta then the default. Only finite kinematics
// has current densities (with small kinematics J_k = 1): kin == small throws std::invalid_argument.
ElementStatus axisym_q2p1_dilatation(Kinematics kin, const AxisymQ2Coords& X, const AxisymQ2Coords& x,
                                     ProjectedDilatation* theta);

}  // namespace cgc::element
