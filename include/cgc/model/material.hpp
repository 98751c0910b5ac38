#pragma once
// The bulk material (MODEL.md §2): the nearly incompressible Neo-Hookean solid (E7–E9) and its
// small-strain limit (isotropic linear elasticity with the same K and mu). Pointwise only: functions
// of the deformation gradient F (or of the displacement gradient H = grad u), no element logic.
//
// Index convention of every 9x9 tangent: row-major flattening of the 3x3 tensors,
//   A(3*i + J, 3*k + L) = d P_iJ / d F_kL ,
// so the dof order of a node (x, y, z) matches the row index i. All finite-strain functions
// require det F > 0 (the element checks it before calling them).
#include <array>

#include <Eigen/Dense>

#include "cgc/core/math.hpp"

namespace cgc::model {

using Mat9 = Eigen::Matrix<double, 9, 9>;
using Vec9 = Eigen::Matrix<double, 9, 1>;

// A 3x3 tensor as a 9-vector in the row-major convention above: v(3*i + J) = S(i, J).
Vec9 flatten(const Mat3& S);

struct NeoHookean {
  double E = 1.0;   // Young's modulus
  double nu = 0.0;  // Poisson's ratio

  double K() const;   // (E9) bulk modulus E / (3 (1 - 2 nu))
  double mu() const;  // (E9) shear modulus E / (2 (1 + nu))
  void validate() const;  // throws std::invalid_argument: E > 0, -1 < nu < 0.5
};

// (E8) the volumetric energy U(J) = K/4 (J^2 - 1) - K/2 ln J and its derivatives, J > 0.
// U'(J) is the pressure (positive in tension), U''(J) the tangent bulk modulus.
double volumetric_energy(const NeoHookean& m, double J);
double volumetric_pressure(const NeoHookean& m, double J);
double volumetric_modulus(const NeoHookean& m, double J);

// (E7) the isochoric part mu/2 (I1^ - 3) with I1^ = J^(-2/3) tr(F^T F): energy, first Piola
// stress and tangent. The Q1P0 element combines these with U of the element dilatation.
double isochoric_energy(const NeoHookean& m, const Mat3& F);
Mat3 isochoric_piola(const NeoHookean& m, const Mat3& F);
Mat9 isochoric_tangent(const NeoHookean& m, const Mat3& F);
Mat3 isochoric_cauchy_stress(const NeoHookean& m, const Mat3& F);  // (mu/J) dev(J^(-2/3) F F^T)

// Derivatives of J = det F: dJ/dF = J F^-T and d2J/dFdF = J (G_iJ G_kL - G_iL G_kJ), G = F^-T.
Mat3 determinant_gradient(const Mat3& F);
Mat9 determinant_hessian(const Mat3& F);

// One Gauss point of a mean-dilatation kernel (Q1P0) at finite strain, from one F^-1 and one
// J^(-2/3), which the functions above each recompute: the isochoric energy and Piola stress,
// dJ/dF, and (tangent) isochoric_tangent + p determinant_hessian for the cell's pressure p.
struct IsochoricPoint {
  IsochoricPoint(const NeoHookean& m, const Mat3& F);
  double energy;  // isochoric_energy
  Mat3 piola;     // isochoric_piola
  Mat3 dJ;        // determinant_gradient
  Mat9 tangent(double p) const;
  // The same between the components `active` of vec F only (an axisymmetric element's 5
  // nonzero ones), without forming the rest.
  template <int N>
  Eigen::Matrix<double, N, N> tangent(double p, const std::array<int, N>& active) const;

private:
  Mat3 F_, G_;
  double J_, I1_, mu_a_;
};

// Entry (iJ, kL): mu a [d_ik d_JL - 2/3 (F_iJ G_kL + G_iJ F_kL) + 2/9 I1 G_iJ G_kL]
//                + (mu a I1/3 - p J) G_iL G_kJ + p J G_iJ G_kL.
template <int N>
Eigen::Matrix<double, N, N> IsochoricPoint::tangent(double p, const std::array<int, N>& active) const {
  const double c_gg = 2.0 / 9.0 * mu_a_ * I1_ + p * J_, c_T = mu_a_ * I1_ / 3.0 - p * J_, c_fg = 2.0 / 3.0 * mu_a_;
  Eigen::Matrix<double, N, N> A;
  for (int a = 0; a < N; ++a) {
    const int i = active[a] / 3, J = active[a] % 3;
    for (int b = 0; b < N; ++b) {
      const int k = active[b] / 3, L = active[b] % 3;
      A(a, b) = c_gg * G_(i, J) * G_(k, L) + c_T * G_(i, L) * G_(k, J) -
                c_fg * (F_(i, J) * G_(k, L) + G_(i, J) * F_(k, L)) + (a == b ? mu_a_ : 0.0);
    }
  }
  return A;
}

// (E7) the full W(F) = U(J) + mu/2 (I1^ - 3): energy, P = dW/dF, A = d2W/dFdF, and the Cauchy
// stress sigma = U'(J) I + (mu/J) dev(J^(-2/3) F F^T).
double strain_energy(const NeoHookean& m, const Mat3& F);
Mat3 first_piola(const NeoHookean& m, const Mat3& F);
Mat9 material_tangent(const NeoHookean& m, const Mat3& F);
Mat3 cauchy_stress(const NeoHookean& m, const Mat3& F);

// Small strain, eps = sym(H): W = K/2 (tr eps)^2 + mu dev(eps):dev(eps), sigma = dW/dH, and
// C = d sigma / dH (constant, in the 9x9 convention above). The deviatoric part alone is what the
// B-bar (small-strain Q1P0) element integrates pointwise.
double small_strain_energy(const NeoHookean& m, const Mat3& H);
Mat3 small_strain_stress(const NeoHookean& m, const Mat3& H);
Mat9 small_strain_tangent(const NeoHookean& m);
double small_strain_deviatoric_energy(const NeoHookean& m, const Mat3& H);
Mat3 small_strain_deviatoric_stress(const NeoHookean& m, const Mat3& H);
Mat9 small_strain_deviatoric_tangent(const NeoHookean& m);

}  // namespace cgc::model
