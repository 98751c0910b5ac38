// Neo-Hookean material (E7–E9) and its small-strain limit: derivatives against central finite
// differences, stress-free rigid motions, objectivity, closed-form responses.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include "cgc/model/material.hpp"
#include "relative_error.hpp"

using namespace cgc;
using namespace cgc::model;
using cgc::fixtures::rel_error;

namespace {

Mat3 random_rotation(std::mt19937& gen) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(gen), n(gen), n(gen), n(gen)).normalized().toRotationMatrix();
}

// A rotated, strongly but not pathologically deformed F: stretches roughly in [0.5, 1.6].
Mat3 random_F(std::mt19937& gen) {
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  Mat3 F;
  do {
    F = Mat3::Identity() + Mat3::NullaryExpr([&] { return u(gen); });
  } while (F.determinant() < 0.4);
  return random_rotation(gen) * F;
}

// Step of the central differences: truncation ~h^2 W''' ~ 1e-12, roundoff ~eps |W| / h ~ 1e-10,
// both relative to the stress scale; 1e-6 below leaves two decades of margin.
constexpr double h = 1e-6;
constexpr double fd_tol = 1e-6;

Mat3 fd_gradient(double (*W)(const NeoHookean&, const Mat3&), const NeoHookean& m, const Mat3& F) {
  Mat3 G;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      Mat3 Fp = F, Fm = F;
      Fp(i, j) += h;
      Fm(i, j) -= h;
      G(i, j) = (W(m, Fp) - W(m, Fm)) / (2 * h);
    }
  return G;
}

// Column 3k+l is d vec(P) / dF_kl, the convention of material.hpp.
template <class Stress>
Mat9 fd_tangent(Stress P, const Mat3& F) {
  Mat9 A;
  for (int k = 0; k < 3; ++k)
    for (int l = 0; l < 3; ++l) {
      Mat3 Fp = F, Fm = F;
      Fp(k, l) += h;
      Fm(k, l) -= h;
      A.col(3 * k + l) = (flatten(P(Fp)) - flatten(P(Fm))) / (2 * h);
    }
  return A;
}

}  // namespace

TEST_CASE("E9 moduli and parameter validation", "[material]") {
  const NeoHookean m{2.0, 0.3};
  // Independent: K = E/(3(1-2nu)) = 2/1.2, mu = E/(2(1+nu)) = 2/2.6, Lame lambda = K - 2mu/3.
  CHECK(m.K() == Approx(5.0 / 3.0).epsilon(1e-15));
  CHECK(m.mu() == Approx(1.0 / 1.3).epsilon(1e-15));
  CHECK(m.K() - 2.0 * m.mu() / 3.0 == Approx(2.0 * 0.3 / (1.3 * 0.4)).epsilon(1e-14));
  CHECK_NOTHROW(m.validate());
  CHECK_NOTHROW(NeoHookean{1.0, -0.99}.validate());
  CHECK_NOTHROW(NeoHookean{1.0, 0.4999}.validate());
  CHECK_THROWS_WITH(NeoHookean({0.0, 0.3}).validate(), Catch::Contains("E must"));
  CHECK_THROWS_WITH(NeoHookean({-1.0, 0.3}).validate(), Catch::Contains("E must"));
  CHECK_THROWS_WITH(NeoHookean({NAN, 0.3}).validate(), Catch::Contains("E must"));
  CHECK_THROWS_WITH(NeoHookean({1.0, 0.5}).validate(), Catch::Contains("nu must be in (-1, 0.5)"));
  CHECK_THROWS_WITH(NeoHookean({1.0, -1.0}).validate(), Catch::Contains("nu must"));
  CHECK_THROWS_WITH(NeoHookean({1.0, NAN}).validate(), Catch::Contains("nu must"));
}

TEST_CASE("E8 volumetric energy: U', U'' against finite differences and closed forms",
          "[material]") {
  const double nu = GENERATE(0.0, 0.3, 0.4999);
  const NeoHookean m{1.0, nu};
  const double K = m.K();
  // Rest state: U(1) = U'(1) = 0, U''(1) = K, exact in floating point up to one rounding.
  CHECK(volumetric_energy(m, 1.0) == Approx(0.0).margin(1e-15 * K));
  CHECK(volumetric_pressure(m, 1.0) == Approx(0.0).margin(1e-15 * K));
  CHECK(volumetric_modulus(m, 1.0) == Approx(K).epsilon(1e-15));
  for (double J : {0.3, 0.8, 1.0, 1.7, 3.0}) {
    CAPTURE(nu, J);
    const double dU = (volumetric_energy(m, J + h) - volumetric_energy(m, J - h)) / (2 * h);
    const double d2U = (volumetric_pressure(m, J + h) - volumetric_pressure(m, J - h)) / (2 * h);
    CHECK(rel_error(volumetric_pressure(m, J), dU, K) < fd_tol);
    CHECK(rel_error(volumetric_modulus(m, J), d2U, K) < fd_tol);
  }
}

TEST_CASE("first Piola stress is the derivative of the energy", "[material]") {
  const int seed = GENERATE(range(1, 7));
  const double nu = GENERATE(0.0, 0.3, 0.4999);
  std::mt19937 gen(seed);
  const NeoHookean m{1.7, nu};
  const Mat3 F = random_F(gen);
  CAPTURE(seed, nu, F.determinant());
  const double e_iso =
      rel_error(isochoric_piola(m, F), fd_gradient(isochoric_energy, m, F), m.mu());
  const double e_full = rel_error(first_piola(m, F), fd_gradient(strain_energy, m, F), m.mu());
  const double e_det = rel_error(determinant_gradient(F),
                                 fd_gradient([](const NeoHookean&, const Mat3& G) {
                                   return G.determinant();
                                 }, m, F), 1.0);
  CAPTURE(e_iso, e_full, e_det);
  CHECK(e_iso < fd_tol);
  CHECK(e_full < fd_tol);
  CHECK(e_det < fd_tol);
}

TEST_CASE("material tangent is the derivative of the stress, and symmetric", "[material]") {
  const int seed = GENERATE(range(1, 7));
  const double nu = GENERATE(0.0, 0.3, 0.4999);
  std::mt19937 gen(100 + seed);
  const NeoHookean m{0.8, nu};
  const Mat3 F = random_F(gen);
  CAPTURE(seed, nu, F.determinant());
  const Mat9 A = material_tangent(m, F), A_iso = isochoric_tangent(m, F);
  const double e_full =
      rel_error(A, fd_tangent([&](const Mat3& G) { return first_piola(m, G); }, F), m.mu());
  const double e_iso =
      rel_error(A_iso, fd_tangent([&](const Mat3& G) { return isochoric_piola(m, G); }, F), m.mu());
  const double e_det =
      rel_error(determinant_hessian(F), fd_tangent(determinant_gradient, F), 1.0);
  CAPTURE(e_full, e_iso, e_det);
  CHECK(e_full < fd_tol);
  CHECK(e_iso < fd_tol);
  CHECK(e_det < fd_tol);
  // A hyperelastic tangent is symmetric; the formulas are, up to roundoff ~1e-16 |A|.
  CHECK(rel_error(A, A.transpose().eval(), 1.0) < 1e-14);
}

TEST_CASE("no stress at F = I and under rigid rotations; objectivity", "[material]") {
  const int seed = GENERATE(range(1, 5));
  const double nu = GENERATE(0.3, 0.4999);
  std::mt19937 gen(200 + seed);
  const NeoHookean m{1.0, nu};
  const Mat3 Q = random_rotation(gen);
  // det Q = 1 to ~1e-16, so U'(det Q) ~ K 1e-16: the zero is judged against K.
  const double zero = 1e-13 * m.K();
  for (const Mat3& R : {Mat3(Mat3::Identity()), Q}) {
    CHECK(first_piola(m, R).norm() < zero);
    CHECK(cauchy_stress(m, R).norm() < zero);
    CHECK(std::abs(strain_energy(m, R)) < zero);
  }
  // W(QF) = W(F), P(QF) = Q P(F), sigma(QF) = Q sigma(F) Q^T; roundoff only.
  const Mat3 F = random_F(gen);
  CHECK(rel_error(strain_energy(m, Q * F), strain_energy(m, F), m.mu()) < 1e-12);
  CHECK(rel_error(first_piola(m, Q * F), (Q * first_piola(m, F)).eval(), m.mu()) < 1e-12);
  CHECK(rel_error(cauchy_stress(m, Q * F), (Q * cauchy_stress(m, F) * Q.transpose()).eval(),
                  m.mu()) < 1e-12);
}

TEST_CASE("Cauchy stress: P F^T / J, pure dilatation and simple shear closed forms",
          "[material]") {
  const NeoHookean m{1.3, 0.45};
  std::mt19937 gen(7);
  const Mat3 F = random_F(gen);
  const Mat3 sigma = cauchy_stress(m, F);
  // Roundoff of a handful of 3x3 products: 1e-13 relative.
  CHECK(rel_error(sigma, (first_piola(m, F) * F.transpose() / F.determinant()).eval(), m.mu()) <
        1e-13);
  CHECK(rel_error(sigma, sigma.transpose().eval(), m.mu()) < 1e-13);
  const Mat3 sigma_iso = isochoric_piola(m, F) * F.transpose() / F.determinant();
  CHECK(rel_error(isochoric_cauchy_stress(m, F), sigma_iso, m.mu()) < 1e-13);

  // Pure dilatation F = l I: sigma = U'(J) I, with U'(J) = dU/dJ of (E8) = K/2 (J - 1/J).
  for (double l : {0.7, 1.0, 1.25}) {
    const double J = l * l * l;
    const Mat3 expected = 0.5 * m.K() * (J - 1.0 / J) * Mat3::Identity();
    CHECK(rel_error(cauchy_stress(m, l * Mat3::Identity()), expected, m.mu()) < 1e-13);
  }
  // Simple shear F = I + g e1 e2 (J = 1): sigma_12 = mu g, sigma_11 - sigma_22 = mu g^2,
  // sigma_22 = sigma_33 (b = I + g (e1e2 + e2e1) + g^2 e1e1).
  const double g = 0.6;
  Mat3 S = Mat3::Identity();
  S(0, 1) = g;
  const Mat3 s = cauchy_stress(m, S);
  CHECK(s(0, 1) == Approx(m.mu() * g).epsilon(1e-14));
  CHECK(s(0, 0) - s(1, 1) == Approx(m.mu() * g * g).epsilon(1e-14));
  CHECK(s(1, 1) - s(2, 2) == Approx(0.0).margin(1e-15));
}

TEST_CASE("small strain: derivatives, Hooke's law closed form, finite-strain limit",
          "[material]") {
  const int seed = GENERATE(range(1, 4));
  const double nu = GENERATE(0.0, 0.3, 0.4999);
  std::mt19937 gen(300 + seed);
  const NeoHookean m{1.1, nu};
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  const Mat3 H = Mat3::NullaryExpr([&] { return u(gen); });
  CAPTURE(seed, nu);
  // W is quadratic: the central difference is exact up to roundoff ~eps |W| / h.
  CHECK(rel_error(small_strain_stress(m, H), fd_gradient(small_strain_energy, m, H), m.mu()) <
        fd_tol);
  CHECK(rel_error(small_strain_deviatoric_stress(m, H),
                  fd_gradient(small_strain_deviatoric_energy, m, H), m.mu()) < fd_tol);
  CHECK(rel_error(small_strain_tangent(m),
                  fd_tangent([&](const Mat3& G) { return small_strain_stress(m, G); }, H),
                  m.mu()) < fd_tol);
  // The tangent of E7 at F = I is the small-strain one (its exact limit); roundoff only.
  CHECK(rel_error(small_strain_tangent(m), material_tangent(m, Mat3::Identity()), m.mu()) < 1e-13);
  CHECK(rel_error(small_strain_deviatoric_tangent(m), isochoric_tangent(m, Mat3::Identity()),
                  m.mu()) < 1e-13);

  // Uniaxial strain eps11 = e: sigma11 = (lambda + 2 mu) e, sigma22 = sigma33 = lambda e, with
  // lambda = E nu / ((1 + nu)(1 - 2 nu)), mu = E / (2 (1 + nu)) (independent of E9's K).
  const double e = 1e-3, lambda = m.E * nu / ((1 + nu) * (1 - 2 * nu)),
               mu = m.E / (2 * (1 + nu));
  Mat3 U = Mat3::Zero();
  U(0, 0) = e;
  const Mat3 s = small_strain_stress(m, U);
  // Roundoff relative to the stress scale mu e (lambda = 0 at nu = 0).
  const double scale = 1e-12 * mu * e;
  CHECK(s(0, 0) == Approx((lambda + 2 * mu) * e).epsilon(1e-12).margin(scale));
  CHECK(s(1, 1) == Approx(lambda * e).epsilon(1e-12).margin(scale));
  CHECK(s(2, 2) == Approx(lambda * e).epsilon(1e-12).margin(scale));
  // An infinitesimal rotation (skew H) is stress free.
  const Mat3 W = H - H.transpose();
  CHECK(small_strain_stress(m, W).norm() < 1e-15 * m.K());
}

TEST_CASE("a Gauss point from one inverse: the isochoric energy, stress, dJ/dF and the combined tangent", "[material]") {
  // IsochoricPoint is what the Q1P0 kernel calls; the functions it fuses are held against finite
  // differences above. They agree to roundoff: 1e-12 of the largest entry (the same products in
  // another order, entries up to ~10 mu for these F).
  std::mt19937 gen(11);
  const NeoHookean m{1.0, 0.4999};
  for (int trial = 0; trial < 20; ++trial) {
    const Mat3 F = random_F(gen);
    const double p = 7.5 * (trial - 10);  // the cell's pressure U'(theta), either sign
    const cgc::model::IsochoricPoint point(m, F);
    CHECK(point.energy == Approx(cgc::model::isochoric_energy(m, F)).epsilon(1e-12));
    const Mat3 P = cgc::model::isochoric_piola(m, F), dJ = cgc::model::determinant_gradient(F);
    CHECK((point.piola - P).norm() <= 1e-12 * P.norm());
    CHECK((point.dJ - dJ).norm() <= 1e-12 * dJ.norm());
    const cgc::model::Mat9 A = cgc::model::isochoric_tangent(m, F) + p * cgc::model::determinant_hessian(F);
    CHECK((point.tangent(p) - A).cwiseAbs().maxCoeff() <= 1e-12 * A.cwiseAbs().maxCoeff());
    // The entries between some components only (an axisymmetric element's, and a scattered
    // set), each the full tangent's.
    const std::array<int, 5> axisym{0, 1, 3, 4, 8};
    const std::array<int, 4> scattered{7, 2, 5, 3};
    const auto A5 = point.tangent<5>(p, axisym);
    const auto A4 = point.tangent<4>(p, scattered);
    for (int a = 0; a < 5; ++a)
      for (int b = 0; b < 5; ++b) CHECK(std::abs(A5(a, b) - A(axisym[a], axisym[b])) <= 1e-12 * A.cwiseAbs().maxCoeff());
    for (int a = 0; a < 4; ++a)
      for (int b = 0; b < 4; ++b)
        CHECK(std::abs(A4(a, b) - A(scattered[a], scattered[b])) <= 1e-12 * A.cwiseAbs().maxCoeff());
  }
}
