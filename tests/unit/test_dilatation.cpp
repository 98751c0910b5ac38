// The cells' volume measure (dilatation.hpp): volumes of boxes, rings and affine images against
// their closed forms, theta against the Q1P0 element's own (through its pressure), gradients
// against central FD.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "cgc/element/dilatation.hpp"
#include "cgc/element/q1p0.hpp"

using namespace cgc;
using namespace cgc::element;

namespace {

HexCoords unit_cube() {
  HexCoords X;
  X << 0, 1, 1, 0, 0, 1, 1, 0,  //
      0, 0, 1, 1, 0, 0, 1, 1,   //
      0, 0, 0, 0, 1, 1, 1, 1;
  return X;
}

AxisymCoords ring(double r1, double r2, double z0, double z1) {
  AxisymCoords X;
  X << r1, r2, r2, r1, z0, z0, z1, z1;
  return X;
}

template <class Coords>
Coords jiggled(Coords X, unsigned seed, double amount) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amount, amount);
  for (int i = 0; i < X.size(); ++i) X(i) += u(rng);
  return X;
}

// Central FD of J in the node coordinates (node-major). Truncation h^2 J''' ~ 1e-12 for O(1)
// cells, roundoff eps / h ~ 1e-10: tolerance 1e-8 of the gradient.
template <class Coords>
Eigen::VectorXd fd_gradient(const Coords& X, const Coords& x) {
  const double h = 1e-6;
  Eigen::VectorXd g(x.size());
  for (int i = 0; i < x.size(); ++i) {
    Coords xp = x, xm = x;
    xp(i) += h;
    xm(i) -= h;
    g(i) = (mean_dilatation(X, xp).J - mean_dilatation(X, xm).J) / (2 * h);
  }
  return g;
}

}  // namespace

TEST_CASE("dilatation: volumes of a box and a ring, J of a uniform dilation", "[dilatation]") {
  HexCoords box = unit_cube();
  box.row(0) *= 1.7;
  box.row(1) *= 0.6;
  box.row(2) *= 2.3;
  // The integrand det(j) of a box is constant: exact to roundoff.
  CHECK(cell_volume(box).v == Approx(1.7 * 0.6 * 2.3).epsilon(1e-14));
  const AxisymCoords R = ring(0.4, 1.9, -0.3, 0.8);
  // 2 pi r det(j) is linear in r: the 2-point rule is exact.
  CHECK(cell_volume(R).v == Approx(pi * (1.9 * 1.9 - 0.4 * 0.4) * 1.1).epsilon(1e-14));
  const double lambda = GENERATE(0.8, 1.0, 1.13);
  CAPTURE(lambda);
  // x = lambda X: every length scales by lambda, the ring's radius too.
  CHECK(mean_dilatation(box, (lambda * box).eval()).J == Approx(std::pow(lambda, 3)).epsilon(1e-14));
  CHECK(mean_dilatation(R, (lambda * R).eval()).J == Approx(std::pow(lambda, 3)).epsilon(1e-14));
  CHECK(mean_dilatation(cell_volume(R).v, (lambda * R).eval()).J == Approx(std::pow(lambda, 3)).epsilon(1e-14));
}

TEST_CASE("dilatation: an affine image of a distorted hexahedron has J = det A", "[dilatation]") {
  // x = A X + c maps dx/dxi = A dX/dxi: det(j) = det(A) det(J0) pointwise, whatever the cell.
  const unsigned seed = GENERATE(1u, 2u, 3u);
  CAPTURE(seed);
  const HexCoords X = jiggled(unit_cube(), seed, 0.2);
  Mat3 A;
  A << 1.1, 0.2, -0.1, 0.05, 0.9, 0.15, -0.2, 0.1, 1.2;
  const HexCoords x = (A * X).colwise() + Vec3(0.3, -0.2, 0.5);
  CHECK(mean_dilatation(X, x).J == Approx(A.determinant()).epsilon(1e-13));
}

TEST_CASE("dilatation: J is the Q1P0 element's theta, read back from its pressure", "[dilatation]") {
  // The element's pressure is p = U'(theta) = K/2 (theta - 1/theta) (E8), so
  // theta = p/K + sqrt((p/K)^2 + 1); q1p0.cpp sums det(F) dV over its own Gauss points.
  const unsigned seed = GENERATE(1u, 2u, 3u);
  CAPTURE(seed);
  const model::NeoHookean m{1.0, 0.3};
  const HexCoords X = jiggled(unit_cube(), seed, 0.15), x = jiggled(X, seed + 10, 0.15);
  HexStress s;
  REQUIRE(hex_q1p0_stress(m, Kinematics::finite, X, x, s) == ElementStatus::ok);
  const double ph = s.pressure / m.K();
  // Roundoff of the pressure's two sums, amplified by nothing worse than 1/(1 - theta^-2) ~ 10.
  CHECK(mean_dilatation(X, x).J == Approx(ph + std::sqrt(ph * ph + 1)).epsilon(1e-12));
  const AxisymCoords R = jiggled(ring(0.5, 1.6, 0.0, 1.2), seed, 0.15), r = jiggled(R, seed + 10, 0.15);
  AxisymStress t;
  REQUIRE(axisym_q1p0_stress(m, Kinematics::finite, R, r, t) == ElementStatus::ok);
  const double pa = t.pressure / m.K();
  CHECK(mean_dilatation(R, r).J == Approx(pa + std::sqrt(pa * pa + 1)).epsilon(1e-12));
}

TEST_CASE("dilatation: gradients match central FD", "[dilatation]") {
  const unsigned seed = GENERATE(1u, 2u, 3u, 4u);
  CAPTURE(seed);
  const HexCoords X = jiggled(unit_cube(), seed, 0.2), x = jiggled(X, seed + 20, 0.2);
  const Dilatation<24> d = mean_dilatation(X, x);
  CHECK((d.gradient - fd_gradient(X, x)).norm() < 1e-8 * d.gradient.norm());
  const AxisymCoords R = jiggled(ring(0.3, 1.5, 0.0, 1.0), seed, 0.2), r = jiggled(R, seed + 20, 0.2);
  const Dilatation<8> e = mean_dilatation(R, r);
  CHECK((e.gradient - fd_gradient(R, r)).norm() < 1e-8 * e.gradient.norm());
}

TEST_CASE("dilatation: the density factor is 1/J, NaN for an inverted cell", "[dilatation]") {
  CHECK(density_factor(1.25) == 0.8);
  CHECK(std::isnan(density_factor(0.0)));
  CHECK(std::isnan(density_factor(-0.5)));
}
