#include "cgc/model/material.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cgc::model {

namespace {
constexpr int flat(int i, int j) { return 3 * i + j; }
constexpr double delta(int i, int j) { return i == j ? 1.0 : 0.0; }

Mat3 deviator(const Mat3& S) { return S - S.trace() / 3.0 * Mat3::Identity(); }

// J^(-2/3) of the isochoric split (E7), by the cube root: a third of pow's cost, and the bulk
// kernel calls it at every Gauss point (4 % of a cone run's instructions went to pow).
double isochoric_factor(double J) {
  const double c = std::cbrt(J);
  return 1.0 / (c * c);
}

// T(3i + J, 3k + L) = G_iL G_kJ: the derivative -dG_iJ/dF_kL of G = F^-T.
Mat9 crossed_product(const Mat3& G) {
  Mat9 T;
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l)
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) T(flat(i, j), flat(k, l)) = G(i, l) * G(k, j);
  return T;
}
}  // namespace

Vec9 flatten(const Mat3& S) {
  Vec9 v;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) v(flat(i, j)) = S(i, j);
  return v;
}

double NeoHookean::K() const { return E / (3.0 * (1.0 - 2.0 * nu)); }
double NeoHookean::mu() const { return E / (2.0 * (1.0 + nu)); }

void NeoHookean::validate() const {
  if (!(E > 0) || !std::isfinite(E))
    throw std::invalid_argument("Neo-Hookean material: E must be finite and > 0, got " +
                                std::to_string(E));
  if (!(nu > -1.0 && nu < 0.5))
    throw std::invalid_argument("Neo-Hookean material: nu must be in (-1, 0.5), got " +
                                std::to_string(nu));
}

// (E8)
double volumetric_energy(const NeoHookean& m, double J) {
  return m.K() * (0.25 * (J * J - 1.0) - 0.5 * std::log(J));
}
double volumetric_pressure(const NeoHookean& m, double J) { return 0.5 * m.K() * (J - 1.0 / J); }
double volumetric_modulus(const NeoHookean& m, double J) {
  return 0.5 * m.K() * (1.0 + 1.0 / (J * J));
}

// (E7) W_iso = mu/2 (a I1 - 3), a = J^(-2/3), I1 = F:F.
double isochoric_energy(const NeoHookean& m, const Mat3& F) {
  return 0.5 * m.mu() * (isochoric_factor(F.determinant()) * F.squaredNorm() - 3.0);
}

// P_iso = mu a (F - I1/3 G), from da/dF = -2/3 a G.
Mat3 isochoric_piola(const NeoHookean& m, const Mat3& F) {
  const Mat3 G = F.inverse().transpose();
  return m.mu() * isochoric_factor(F.determinant()) * (F - F.squaredNorm() / 3.0 * G);
}

// dP_iso/dF = mu a [I - 2/3 (f g^T + g f^T) + 2/9 I1 g g^T + I1/3 T], f = vec F, g = vec G,
// T = crossed_product(G).
Mat9 isochoric_tangent(const NeoHookean& m, const Mat3& F) {
  const Mat3 G = F.inverse().transpose();
  const double I1 = F.squaredNorm();
  const Vec9 f = flatten(F), g = flatten(G);
  Mat9 A = I1 / 3.0 * crossed_product(G);
  A.noalias() += (2.0 / 9.0 * I1) * g * g.transpose();
  A.noalias() -= (2.0 / 3.0) * (f * g.transpose() + g * f.transpose());
  A.diagonal().array() += 1.0;
  return m.mu() * isochoric_factor(F.determinant()) * A;
}

Mat3 determinant_gradient(const Mat3& F) { return F.determinant() * F.inverse().transpose(); }

Mat9 determinant_hessian(const Mat3& F) {
  const Mat3 G = F.inverse().transpose();
  const Vec9 g = flatten(G);
  return F.determinant() * (g * g.transpose() - crossed_product(G));
}

IsochoricPoint::IsochoricPoint(const NeoHookean& m, const Mat3& F)
    : F_(F), G_(F.inverse().transpose()), J_(F.determinant()), I1_(F.squaredNorm()),
      mu_a_(m.mu() * isochoric_factor(J_)) {
  energy = 0.5 * (mu_a_ * I1_ - 3.0 * m.mu());
  piola = mu_a_ * (F - I1_ / 3.0 * G_);
  dJ = J_ * G_;
}

// mu a [I - 2/3 (f g^T + g f^T) + 2/9 I1 g g^T + I1/3 T] + p J (g g^T - T): the two tangents of
// isochoric_tangent and determinant_hessian, sharing g g^T and T.
Mat9 IsochoricPoint::tangent(double p) const {
  const Vec9 f = flatten(F_), g = flatten(G_);
  Mat9 A = (mu_a_ * I1_ / 3.0 - p * J_) * crossed_product(G_);
  A.noalias() += (2.0 / 9.0 * mu_a_ * I1_ + p * J_) * g * g.transpose();
  A.noalias() -= (2.0 / 3.0 * mu_a_) * (f * g.transpose() + g * f.transpose());
  A.diagonal().array() += mu_a_;
  return A;
}

double strain_energy(const NeoHookean& m, const Mat3& F) {
  return volumetric_energy(m, F.determinant()) + isochoric_energy(m, F);
}

Mat3 first_piola(const NeoHookean& m, const Mat3& F) {
  return volumetric_pressure(m, F.determinant()) * determinant_gradient(F) +
         isochoric_piola(m, F);
}

// d2U(J(F)) = U'' dJ (x) dJ + U' d2J.
Mat9 material_tangent(const NeoHookean& m, const Mat3& F) {
  const double J = F.determinant();
  const Vec9 g = flatten(determinant_gradient(F));
  return volumetric_modulus(m, J) * g * g.transpose() +
         volumetric_pressure(m, J) * determinant_hessian(F) + isochoric_tangent(m, F);
}

Mat3 isochoric_cauchy_stress(const NeoHookean& m, const Mat3& F) {
  const double J = F.determinant();
  return m.mu() / J * deviator(isochoric_factor(J) * F * F.transpose());
}

Mat3 cauchy_stress(const NeoHookean& m, const Mat3& F) {
  return volumetric_pressure(m, F.determinant()) * Mat3::Identity() +
         isochoric_cauchy_stress(m, F);
}

double small_strain_deviatoric_energy(const NeoHookean& m, const Mat3& H) {
  const Mat3 e = deviator(0.5 * (H + H.transpose()));
  return m.mu() * e.squaredNorm();
}

Mat3 small_strain_deviatoric_stress(const NeoHookean& m, const Mat3& H) {
  return 2.0 * m.mu() * deviator(0.5 * (H + H.transpose()));
}

// mu (d_ik d_JL + d_iL d_Jk - 2/3 d_iJ d_kL)
Mat9 small_strain_deviatoric_tangent(const NeoHookean& m) {
  Mat9 C;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        for (int l = 0; l < 3; ++l)
          C(flat(i, j), flat(k, l)) = delta(i, k) * delta(j, l) + delta(i, l) * delta(j, k) -
                                      2.0 / 3.0 * delta(i, j) * delta(k, l);
  return m.mu() * C;
}

double small_strain_energy(const NeoHookean& m, const Mat3& H) {
  const double tr = H.trace();
  return 0.5 * m.K() * tr * tr + small_strain_deviatoric_energy(m, H);
}

Mat3 small_strain_stress(const NeoHookean& m, const Mat3& H) {
  return m.K() * H.trace() * Mat3::Identity() + small_strain_deviatoric_stress(m, H);
}

Mat9 small_strain_tangent(const NeoHookean& m) {
  Mat9 C = small_strain_deviatoric_tangent(m);
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) C(flat(i, i), flat(k, k)) += m.K();
  return C;
}

}  // namespace cgc::model
