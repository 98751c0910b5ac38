#pragma once
// Q1P0 bulk elements for the Neo-Hookean solid (MODEL.md §2, E7–E9): the trilinear hexahedron and
// the bilinear axisymmetric quadrilateral, with element-constant pressure and dilatation condensed
// on the element. For this law that is the mean-dilatation form of the element energy
//   finite: Pi_e(x) = int_{Omega_e} mu/2 (I1^(F) - 3) dV + V_e U(theta),      theta = v_e / V_e,
//   small:  Pi_e(x) = int_{Omega_e} mu dev(eps):dev(eps) dV + V_e K/2 (theta - 1)^2 (B-bar),
// with v_e the current (finite) or linearised (small: int (1 + tr eps) dV) element volume. The
// force is dPi_e/dx and the tangent d2Pi_e/dx2, so the tangent is symmetric and consistent. The
// element pressure is p = U'(theta) (small: K (theta - 1)).
//
// Hex8: nodes in VTK/Abaqus order, natural coordinates (-1,-1,-1), (1,-1,-1), (1,1,-1), (-1,1,-1),
// then 4..7 the same on zeta = +1; dofs interleaved per node [x0, y0, z0, x1, ...]; 2x2x2 Gauss.
// Axisymmetric quad: coordinates (r, z), nodes counterclockwise (-1,-1), (1,-1), (1,1), (-1,1);
// dofs [r0, z0, r1, ...]; F = [[dr/dR, dr/dZ, 0], [dz/dR, dz/dZ, 0], [0, 0, r/R]] and
// dV = 2 pi R dA, so energy and forces are those of the full 360-degree ring; 2x2 Gauss.
// Gauss point q sits at the natural coordinates of node q divided by sqrt(3).
//
// X are reference, x current nodal coordinates, one node per column. No heap allocation.
#include <array>

#include <Eigen/Dense>

#include "cgc/model/material.hpp"

namespace cgc::element {

enum class Kinematics { finite, small };

// inverted: det F <= 0 at a Gauss point (axisym: also r <= 0 there) or theta <= 0, finite
// kinematics only; energy is then +infinity, force and tangent are zero (never NaN), and the
// assembly should report a domain error. degenerate_reference: the reference element has
// det(dX/dxi) <= 0 at a Gauss point (axisym: or R <= 0 there), a mesh error.
enum class ElementStatus { ok, inverted, degenerate_reference };

using HexCoords = Eigen::Matrix<double, 3, 8>;
using HexVector = Eigen::Matrix<double, 24, 1>;
using HexMatrix = Eigen::Matrix<double, 24, 24>;
using AxisymCoords = Eigen::Matrix<double, 2, 4>;
using AxisymVector = Eigen::Matrix<double, 8, 1>;
using AxisymMatrix = Eigen::Matrix<double, 8, 8>;

// Energy, internal force and (if tangent != nullptr) tangent of one element.
ElementStatus hex_q1p0(const model::NeoHookean& mat, Kinematics kin, const HexCoords& X,
                       const HexCoords& x, double& energy, HexVector& force,
                       HexMatrix* tangent = nullptr);
ElementStatus axisym_q1p0(const model::NeoHookean& mat, Kinematics kin, const AxisymCoords& X,
                          const AxisymCoords& x, double& energy, AxisymVector& force,
                          AxisymMatrix* tangent = nullptr);

// Cauchy stress for output: sigma = p I + (mu/J) dev(J^(-2/3) F F^T) (finite) or
// p I + 2 mu dev(eps) (small), at the element centre and at the Gauss points. Axisymmetric
// components are ordered (r, z, theta).
template <int NG>
struct ElementStress {
  double pressure = 0;  // the element pressure p = U'(theta)
  Mat3 centre;
  std::array<Mat3, NG> gauss;
};
using HexStress = ElementStress<8>;
using AxisymStress = ElementStress<4>;

ElementStatus hex_q1p0_stress(const model::NeoHookean& mat, Kinematics kin, const HexCoords& X,
                              const HexCoords& x, HexStress& stress);
ElementStatus axisym_q1p0_stress(const model::NeoHookean& mat, Kinematics kin, const AxisymCoords& X,
                                 const AxisymCoords& x, AxisymStress& stress);

// Reference positions of the Gauss points (column q), to place the output stresses.
HexCoords hex_gauss_points(const HexCoords& X);
AxisymCoords axisym_gauss_points(const AxisymCoords& X);

}  // namespace cgc::element
