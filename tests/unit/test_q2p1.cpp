// Q2P1 axisymmetric ring (biquadratic displacement, condensed linear dilatation, both
// kinematics): shape functions, derivatives against finite differences on a curved element,
// homogeneous stretch against W(F) times the ring volume, a patch test on distorted curved
// elements, locking against Lame's thick cylinder (with the pure-displacement Q2 and Q1P0 beside
// it), and inversion.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

#include "cgc/element/q1p0.hpp"
#include "cgc/element/q2p1.hpp"
#include "cgc/element/shape_q2.hpp"
#include "relative_error.hpp"

using namespace cgc;
using namespace cgc::model;
using cgc::fixtures::rel_error;
using namespace cgc::element;

namespace {

using Q2 = BiquadraticQuad;

const char* name(Kinematics k) { return k == Kinematics::finite ? "finite" : "small"; }

// A distorted ring element off the axis (R in ~[0.8, 1.8]) with curved edges: corners jittered,
// each mid-side node moved off its chord (and along it), the centre jittered; and a
// non-homogeneous deformation of it (a random F plus nodal jitter).
void random_element(std::mt19937& gen, AxisymQ2Coords& X, AxisymQ2Coords& x) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto jitter = [&](double s) { return Eigen::Vector2d(s * u(gen), s * u(gen)); };
  for (int a = 0; a < 4; ++a)
    X.col(a) = Eigen::Vector2d(1.3, 0.4) + 0.4 * Q2::node(a) + jitter(0.08);
  for (int a = 4; a < 8; ++a) {
    const Eigen::Vector2d p = X.col(a - 4), q = X.col((a - 3) % 4), t = q - p;
    const Eigen::Vector2d normal(-t(1), t(0));  // inward: the corners run counterclockwise
    X.col(a) = 0.5 * (p + q) + (0.1 + 0.05 * u(gen)) * normal + 0.05 * u(gen) * t;
  }
  X.col(8) = 0.25 * X.leftCols<4>().rowwise().sum() + jitter(0.05);
  Eigen::Matrix2d F = Eigen::Matrix2d::Identity();
  F += 0.2 * Eigen::Matrix2d::NullaryExpr([&] { return u(gen); });
  for (int a = 0; a < 9; ++a) x.col(a) = F * X.col(a) + jitter(0.04);
}

// Central differences in the nodal coordinates (size ~1), as in test_element.cpp: truncation
// ~h^2 ~ 1e-12 and roundoff ~eps |Pi| / h ~ 1e-10 (relative to the force scale; K/mu ~ 5e3 at
// nu = 0.4999 adds less than a decade); 1e-6 leaves a wide margin.
constexpr double h = 1e-6;
constexpr double fd_tol = 1e-6;

// Errors of force against FD of energy and of tangent against FD of force, and the tangent's
// asymmetry, relative to the force / tangent norm.
std::array<double, 3> derivative_errors(const NeoHookean& m, Kinematics kin,
                                        const AxisymQ2Coords& X, const AxisymQ2Coords& x) {
  double e;
  AxisymQ2Vector f, fp, fm, f_fd;
  AxisymQ2Matrix K, K_fd;
  REQUIRE(axisym_q2p1(m, kin, X, x, e, f, &K) == ElementStatus::ok);
  for (int d = 0; d < f.size(); ++d) {
    AxisymQ2Coords xp = x, xm = x;
    xp(d) += h;  // column-major storage: coordinate d % 2 of node d / 2, the dof order
    xm(d) -= h;
    double ep, em;
    REQUIRE(axisym_q2p1(m, kin, X, xp, ep, fp, nullptr) == ElementStatus::ok);
    REQUIRE(axisym_q2p1(m, kin, X, xm, em, fm, nullptr) == ElementStatus::ok);
    f_fd(d) = (ep - em) / (2 * h);
    K_fd.col(d) = (fp - fm) / (2 * h);
  }
  return {rel_error(f, f_fd, m.mu()), rel_error(K, K_fd, m.mu()),
          rel_error(K, AxisymQ2Matrix(K.transpose()), m.mu())};
}

// The homogeneous axisymmetric states r = l R, z = s R + b Z + c: F = [[l, 0, 0], [s, b, 0],
// [0, 0, l]] in (r, z, theta).
struct Homogeneous {
  double l, s, b, c;
  Eigen::Vector2d operator()(const Eigen::Vector2d& X) const {
    return Eigen::Vector2d(l * X(0), s * X(0) + b * X(1) + c);
  }
  Mat3 F() const {
    Mat3 F = Mat3::Zero();
    F(0, 0) = F(2, 2) = l;
    F(1, 0) = s;
    F(1, 1) = b;
    return F;
  }
};

AxisymQ2Coords mapped(const AxisymQ2Coords& X, const Homogeneous& map) {
  AxisymQ2Coords x;
  for (int a = 0; a < 9; ++a) x.col(a) = map(X.col(a));
  return x;
}

// The ring volume 2 pi int R dA of the element as the boundary integral pi oint R^2 dZ
// (counterclockwise), edge by edge on the quadratic edges: an independent route to the volume.
// R^2 dZ/dt is a polynomial of degree 5 in the edge parameter, exact with 3 Gauss points.
double ring_volume(const AxisymQ2Coords& X) {
  static const int edges[4][3] = {{0, 4, 1}, {1, 5, 2}, {2, 6, 3}, {3, 7, 0}};
  const double g = std::sqrt(0.6), t[3] = {-g, 0.0, g}, w[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  double sum = 0;
  for (const auto& e : edges)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector2d p = Q2::lagrange(-1, t[k]) * X.col(e[0]) +
                                Q2::lagrange(0, t[k]) * X.col(e[1]) +
                                Q2::lagrange(1, t[k]) * X.col(e[2]);
      const double dZ = Q2::lagrange_derivative(-1, t[k]) * X(1, e[0]) +
                        Q2::lagrange_derivative(0, t[k]) * X(1, e[1]) +
                        Q2::lagrange_derivative(1, t[k]) * X(1, e[2]);
      sum += w[k] * p(0) * p(0) * dZ;
    }
  return pi * sum;
}

}  // namespace

TEST_CASE("Q2 shape functions: Kronecker, partition of unity, biquadratic span, gradients",
          "[q2p1]") {
  for (int a = 0; a < 9; ++a) {
    const Q2::Values N = Q2::values(Q2::node(a));
    for (int b = 0; b < 9; ++b) CHECK(N(b) == (a == b ? 1.0 : 0.0));  // exact at the nodes
  }
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int k = 0; k < 20; ++k) {
    const Q2::Point xi(u(gen), u(gen));
    const Q2::Values N = Q2::values(xi);
    const Q2::Gradients dN = Q2::gradients(xi);
    // Sums of nine O(1) terms: roundoff ~1e-15.
    CHECK(std::abs(N.sum() - 1.0) < 1e-14);
    CHECK(dN.rowwise().sum().norm() < 1e-14);
    // The nine monomials xi^i eta^j, i, j <= 2, are interpolated exactly (the Q2 span).
    for (int i = 0; i <= 2; ++i)
      for (int j = 0; j <= 2; ++j) {
        double interpolated = 0;
        for (int a = 0; a < 9; ++a)
          interpolated += N(a) * std::pow(Q2::node(a)(0), i) * std::pow(Q2::node(a)(1), j);
        CHECK(std::abs(interpolated - std::pow(xi(0), i) * std::pow(xi(1), j)) < 1e-14);
      }
    // Central differences of a function quadratic in each variable are exact but for roundoff
    // ~eps / h ~ 1e-10.
    for (int d = 0; d < 2; ++d) {
      const Q2::Point step = 1e-6 * Q2::Point::Unit(d);
      const Q2::Values fd = (Q2::values(xi + step) - Q2::values(xi - step)) / 2e-6;
      CHECK((fd.transpose() - dN.row(d)).norm() < 1e-9);
    }
  }
}

TEST_CASE("Q2P1 force and tangent against finite differences on a curved element", "[q2p1]") {
  const int seed = GENERATE(range(1, 5));
  const double nu = GENERATE(0.3, 0.4999);
  const Kinematics kin = GENERATE(Kinematics::finite, Kinematics::small);
  std::mt19937 gen(seed);
  AxisymQ2Coords X, x;
  random_element(gen, X, x);
  const NeoHookean m{1.0, nu};
  const auto err = derivative_errors(m, kin, X, x);
  CAPTURE(seed, nu, name(kin), err[0], err[1], err[2]);
  CHECK(err[0] < fd_tol);
  CHECK(err[1] < fd_tol);
  CHECK(err[2] < 1e-13);  // sums of B^T A B with symmetric A and G^T S G: roundoff
}

TEST_CASE("Q2P1 small kinematics is the linearisation of the finite element at rest",
          "[q2p1]") {
  const int seed = GENERATE(1, 2, 3);
  std::mt19937 gen(20 + seed);
  AxisymQ2Coords X, x;
  random_element(gen, X, x);
  const NeoHookean m{1.0, 0.45};
  double e, e0, e_fin;
  AxisymQ2Vector f, f0, f_fin;
  AxisymQ2Matrix K, K0, K_fin;
  REQUIRE(axisym_q2p1(m, Kinematics::small, X, X, e0, f0, &K0) == ElementStatus::ok);
  REQUIRE(axisym_q2p1(m, Kinematics::small, X, x, e, f, &K) == ElementStatus::ok);
  REQUIRE(axisym_q2p1(m, Kinematics::finite, X, X, e_fin, f_fin, &K_fin) == ElementStatus::ok);
  const AxisymQ2Coords du = x - X;
  const Eigen::Map<const AxisymQ2Vector> ud(du.data());
  // Roundoff of sums of O(10^2) terms: 1e-13 relative; at x = X the strain is roundoff ~1e-16.
  CHECK(std::abs(e0) < 1e-26 * m.K());
  CHECK(f0.norm() < 1e-13 * m.mu());
  CHECK(rel_error(K, K0, m.mu()) < 1e-13);  // the small element is quadratic in x
  CHECK(rel_error(f, AxisymQ2Vector(K0 * ud), m.mu()) < 1e-13);
  CHECK(rel_error(e, 0.5 * ud.dot(K0 * ud), m.mu()) < 1e-13);
  // E7 linearised at F = I is Hooke's law, and Pr(det F) linearises to Pr(1 + tr eps).
  CHECK(f_fin.norm() < 1e-13 * m.mu());
  CHECK(rel_error(K_fin, K0, m.mu()) < 1e-13);
}

namespace {

// The element energy and pressures computed from their definition (q2p1.hpp), independently of
// the kernel: 3x3 Gauss, F at each point from the Q2 map, theta the weighted least-squares fit
// (QR on rows scaled by sqrt(dV)) of J by a + b R + c Z, the pressure the same fit of U'(theta).
struct Definition {
  double energy = 0;
  std::array<double, 9> pressure;  // in the kernel's Gauss point order
};

Definition from_definition(const NeoHookean& m, Kinematics kin, const AxisymQ2Coords& X,
                           const AxisymQ2Coords& x) {
  Eigen::Matrix<double, 9, 3> A;
  Eigen::Matrix<double, 9, 1> J, dV;
  std::array<Mat3, 9> F;
  for (int q = 0; q < 9; ++q) {
    const Q2::Point xi = std::sqrt(0.6) * Q2::node(q);
    const Q2::Values N = Q2::values(xi);
    const Q2::Gradients dN = Q2::gradients(xi);
    const Eigen::Matrix2d dX = X * dN.transpose(), dx = x * dN.transpose();
    const double R = X.row(0).dot(N), Z = X.row(1).dot(N);
    F[q] = Mat3::Zero();
    F[q].topLeftCorner<2, 2>() = dx * dX.inverse();
    F[q](2, 2) = x.row(0).dot(N) / R;
    const double w = (xi(0) == 0 ? 8.0 : 5.0) / 9 * (xi(1) == 0 ? 8.0 : 5.0) / 9;
    dV(q) = 2 * pi * R * dX.determinant() * w;
    J(q) = kin == Kinematics::finite ? F[q].determinant() : 1 + (F[q] - Mat3::Identity()).trace();
    A.row(q) = std::sqrt(dV(q)) * Eigen::RowVector3d(1.0, R, Z);
  }
  const auto fit = A.colPivHouseholderQr();
  using Values = Eigen::Matrix<double, 9, 1>;
  const Eigen::Vector3d theta_c = fit.solve(Values(dV.cwiseSqrt().cwiseProduct(J)));
  Values dU;
  Definition d;
  for (int q = 0; q < 9; ++q) {
    const double theta = A.row(q).dot(theta_c) / std::sqrt(dV(q)), e = theta - 1;
    const Mat3 H = F[q] - Mat3::Identity();
    const bool finite = kin == Kinematics::finite;
    d.energy += dV(q) * (finite ? isochoric_energy(m, F[q]) + volumetric_energy(m, theta)
                                : small_strain_deviatoric_energy(m, H) + 0.5 * m.K() * e * e);
    dU(q) = finite ? volumetric_pressure(m, theta) : m.K() * e;
  }
  const Eigen::Vector3d p_c = fit.solve(Values(dV.cwiseSqrt().cwiseProduct(dU)));
  for (int q = 0; q < 9; ++q) d.pressure[q] = A.row(q).dot(p_c) / std::sqrt(dV(q));
  return d;
}

}  // namespace

TEST_CASE("Q2P1 energy and pressure match their definition on a curved element", "[q2p1]") {
  const int seed = GENERATE(range(1, 4));
  const double nu = GENERATE(0.3, 0.4999);
  const Kinematics kin = GENERATE(Kinematics::finite, Kinematics::small);
  std::mt19937 gen(60 + seed);
  AxisymQ2Coords X, x;
  random_element(gen, X, x);
  const NeoHookean m{1.0, nu};
  double e;
  AxisymQ2Vector f;
  AxisymQ2P1Stress s;
  REQUIRE(axisym_q2p1(m, kin, X, x, e, f) == ElementStatus::ok);
  REQUIRE(axisym_q2p1_stress(m, kin, X, x, s) == ElementStatus::ok);
  const Definition d = from_definition(m, kin, X, x);
  CAPTURE(seed, nu, name(kin), e, d.energy);
  // Two algorithms (normal equations in a scaled basis; QR in the raw one) for the same
  // well-conditioned 9 x 3 fit: roundoff, relative to the energy and to the pressure scale K
  // times the dilatation's spread (~0.3 here).
  CHECK(rel_error(e, d.energy, 0.0) < 1e-12);
  for (int q = 0; q < 9; ++q) CHECK(std::abs(s.pressure[q] - d.pressure[q]) < 1e-12 * m.K());
}

TEST_CASE("Q2P1 homogeneous stretch: energy is W(F) times the ring volume", "[q2p1]") {
  const double nu = GENERATE(0.3, 0.4999);
  const Kinematics kin = GENERATE(Kinematics::finite, Kinematics::small);
  const bool finite = kin == Kinematics::finite;
  const NeoHookean m{1.0, nu};
  std::mt19937 gen(31);
  AxisymQ2Coords X, x_unused;
  random_element(gen, X, x_unused);
  const double V = ring_volume(X);
  for (const Homogeneous& map : {Homogeneous{1.3, 0.2, 0.8, 0.4},
                                 Homogeneous{0.9, -0.1, 1.15, -0.2},
                                 Homogeneous{1.0, 0.0, 1.0, 0.7}}) {
    const Mat3 F = finite ? map.F() : Mat3(Mat3::Identity() + 0.05 * (map.F() - Mat3::Identity()));
    const Homogeneous used = finite ? map : Homogeneous{F(0, 0), F(1, 0), F(1, 1), map.c};
    const double W = finite ? strain_energy(m, F) : small_strain_energy(m, F - Mat3::Identity());
    double e;
    AxisymQ2Vector f;
    REQUIRE(axisym_q2p1(m, kin, X, mapped(X, used), e, f) == ElementStatus::ok);
    CAPTURE(name(kin), nu, used.l, used.s, used.b, e, W * V);
    // The element's quadrature is exact for the ring volume of a Q2 map (R det(dX/dxi) is of
    // degree 5 in each variable) and theta = det F exactly: roundoff relative to K V, the energy
    // scale of a dilatation of order one (the rigid case has W = 0).
    CHECK(std::abs(e - W * V) < 1e-13 * m.K() * V);
  }
}

namespace {

// A patch of 2 x 2 Q2 elements on the ring [1, 3] x [0, 2]: 5 x 5 nodes, node (i, j) at column
// i + 5 j. The outer boundary stays the rectangle (its nodes slide along it), the interior nodes
// are jittered off their grid, so interior edges are curved and the elements distorted.
struct Patch {
  static constexpr int n = 5;
  Eigen::Matrix<double, 2, n * n> X, x;
  std::vector<std::array<int, 9>> elements;

  static int id(int i, int j) { return i + n * j; }
  static bool interior(int i, int j) { return i > 0 && i < n - 1 && j > 0 && j < n - 1; }

  Patch() {
    std::mt19937 gen(44);
    std::uniform_real_distribution<double> u(-0.12, 0.12);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        Eigen::Vector2d p(1.0 + 0.5 * i, 0.5 * j);
        const bool on_r = i == 0 || i == n - 1, on_z = j == 0 || j == n - 1;
        // Nodes on R = 1, 3 slide in Z, those on Z = 0, 2 in R, the interior ones move both ways.
        if (!on_r) p(0) += u(gen);
        if (!on_z) p(1) += u(gen);
        X.col(id(i, j)) = p;
      }
    X.col(id(2, 2)) += Eigen::Vector2d(0.1, -0.08);
    for (int ej = 0; ej < 2; ++ej)
      for (int ei = 0; ei < 2; ++ei) {
        std::array<int, 9> e;
        for (int a = 0; a < 9; ++a)
          e[a] = id(2 * ei + 1 + Q2::coordinate(a, 0), 2 * ej + 1 + Q2::coordinate(a, 1));
        elements.push_back(e);
      }
  }

  template <class M>
  AxisymQ2Coords gather(const M& Y, const std::array<int, 9>& e) const {
    AxisymQ2Coords c;
    for (int a = 0; a < 9; ++a) c.col(a) = Y.col(e[a]);
    return c;
  }

  bool assemble(const NeoHookean& m, Kinematics kin, double& energy, Eigen::VectorXd& f,
                Eigen::MatrixXd& K) const {
    energy = 0;
    f = Eigen::VectorXd::Zero(2 * n * n);
    K = Eigen::MatrixXd::Zero(2 * n * n, 2 * n * n);
    for (const auto& e : elements) {
      double ee;
      AxisymQ2Vector fe;
      AxisymQ2Matrix Ke;
      if (axisym_q2p1(m, kin, gather(X, e), gather(x, e), ee, fe, &Ke) != ElementStatus::ok)
        return false;
      energy += ee;
      for (int a = 0; a < 18; ++a) {
        f(2 * e[a / 2] + a % 2) += fe(a);
        for (int b = 0; b < 18; ++b) K(2 * e[a / 2] + a % 2, 2 * e[b / 2] + b % 2) += Ke(a, b);
      }
    }
    return true;
  }

  std::vector<int> interior_dofs() const {
    std::vector<int> dofs;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        if (interior(i, j)) dofs.insert(dofs.end(), {2 * id(i, j), 2 * id(i, j) + 1});
    return dofs;
  }

  // Newton on the interior dofs, the boundary prescribed: iterations to |f_interior| < tol, or -1.
  int solve_interior(const NeoHookean& m, Kinematics kin, double tol) {
    const std::vector<int> dofs = interior_dofs();
    const int nf = static_cast<int>(dofs.size());
    for (int it = 0; it < 20; ++it) {
      double energy;
      Eigen::VectorXd f;
      Eigen::MatrixXd K;
      if (!assemble(m, kin, energy, f, K)) return -1;
      Eigen::VectorXd r(nf);
      Eigen::MatrixXd Kff(nf, nf);
      for (int i = 0; i < nf; ++i) {
        r(i) = f(dofs[i]);
        for (int j = 0; j < nf; ++j) Kff(i, j) = K(dofs[i], dofs[j]);
      }
      if (r.norm() < tol) return it;
      const Eigen::VectorXd dx = -Kff.ldlt().solve(r);
      for (int i = 0; i < nf; ++i) x(dofs[i]) += dx(i);
    }
    return -1;
  }
};

// The closed forms of a homogeneous state r = l R, z = b Z + c on the patch (x = map(X)): the
// energy W(F) V with V = pi (3^2 - 1^2) 2, the z-force on the top face Z = 2, P_zZ pi (3^2 - 1^2)
// (the traction of the homogeneous state; P_zR = 0 on the sides), the Cauchy stress and the
// pressure U'(det F) at every Gauss point.
void check_closed_forms(const NeoHookean& m, Kinematics kin, const Homogeneous& map,
                        const Patch& patch) {
  const bool finite = kin == Kinematics::finite;
  const Mat3 F = map.F(), H = F - Mat3::Identity();
  double energy;
  Eigen::VectorXd f;
  Eigen::MatrixXd K;
  REQUIRE(patch.assemble(m, kin, energy, f, K));
  // In equilibrium at the interior nodes: roundoff of the interior forces, ~1e-15 times the
  // stress scale K (sums of O(10^2) terms).
  double interior = 0;
  for (int dof : patch.interior_dofs()) interior = std::max(interior, std::abs(f(dof)));
  const double V = pi * 8.0 * 2.0, A_top = pi * 8.0;
  const double W = finite ? strain_energy(m, F) : small_strain_energy(m, H);
  const double P_zZ = finite ? first_piola(m, F)(1, 1) : small_strain_stress(m, H)(1, 1);
  double top = 0;
  for (int i = 0; i < Patch::n; ++i) top += f(2 * Patch::id(i, Patch::n - 1) + 1);
  CAPTURE(interior, energy, W * V, top, P_zZ * A_top);
  CHECK(interior < 1e-12 * m.K());
  // Roundoff relative to the scales K V and K A_top (sums of O(10^3) terms of size K).
  CHECK(std::abs(energy - W * V) < 1e-12 * m.K() * V);
  CHECK(std::abs(top - P_zZ * A_top) < 1e-12 * m.K() * A_top);
  const Mat3 sigma = finite ? cauchy_stress(m, F) : small_strain_stress(m, H);
  const double p = finite ? volumetric_pressure(m, F.determinant()) : m.K() * H.trace();
  for (const auto& e : patch.elements) {
    AxisymQ2P1Stress s;
    REQUIRE(axisym_q2p1_stress(m, kin, patch.gather(patch.X, e), patch.gather(patch.x, e), s) ==
            ElementStatus::ok);
    for (int q = 0; q < 9; ++q) {  // roundoff relative to the stress scale K
      CHECK(rel_error(s.gauss[q], sigma, m.K()) < 1e-13);
      CHECK(std::abs(s.pressure[q] - p) < 1e-13 * m.K());
    }
  }
}

}  // namespace

TEST_CASE("Q2P1 patch test: distorted curved elements reproduce a homogeneous deformation",
          "[q2p1]") {
  const Kinematics kin = GENERATE(Kinematics::finite, Kinematics::small);
  const double nu = GENERATE(0.3, 0.4999);
  const NeoHookean m{1.0, nu};
  // r = l R, z = b Z + c: the homogeneous states in equilibrium without body force (a shear
  // z = s R is homogeneous too, but its constant P_zR leaves the force P_zR / R per volume).
  const Homogeneous map = kin == Kinematics::finite ? Homogeneous{1.3, 0.0, 0.8, 0.4}
                                                    : Homogeneous{1.02, 0.0, 0.99, 0.4};
  CAPTURE(name(kin), nu);
  Patch patch;
  patch.x = patch.X;
  for (int k = 0; k < Patch::n * Patch::n; ++k) patch.x.col(k) = map(patch.X.col(k));
  check_closed_forms(m, kin, map, patch);
  // Newton returns to the homogeneous state from a perturbed interior. The offset is small
  // because near incompressibility the residual of a Newton step, ~K |grad du|^2, drives the
  // soft (shear, ~mu) modes by ~K/mu |grad du|^2: pure Newton's quadratic basin shrinks with mu/K.
  std::mt19937 gen(45);
  std::uniform_real_distribution<double> u(-0.002, 0.002);
  for (int dof : patch.interior_dofs()) patch.x(dof) += u(gen);
  const int its = patch.solve_interior(m, kin, 1e-12 * m.K());  // the roundoff above
  CAPTURE(its);
  REQUIRE(its > 0);
  CHECK(its <= 8);  // consistent tangent: 1 step (small), 3-5 (finite) measured from this offset
  double err = 0;
  for (int k = 0; k < Patch::n * Patch::n; ++k)
    err = std::max(err, (patch.x.col(k) - map(patch.X.col(k))).norm());
  CAPTURE(err);
  CHECK(err < 1e-10);  // the residual tolerance over the stiffness ~mu: roundoff
}

namespace {

// Thick-walled cylinder a <= R <= b in plane strain (u_z = 0), internal pressure p, small
// strain: Lame's solution u(R) = A R + B / R with A = p a^2 / (2 (lambda + mu)(b^2 - a^2)),
// B = p a^2 b^2 / (2 mu (b^2 - a^2)) (from sigma_rr(a) = -p, sigma_rr(b) = 0). Meshed with
// n Q2 elements through the wall and one through the height: 2n + 1 node columns R_i and 3 node
// rows Z = 0, height/2, height; the unknowns are u_r at those nodes (u_z = 0 is prescribed),
// index i + (2n + 1) j. The Q1P0 mesh at equal dofs is the same nodes as 2n x 2 quads.
struct Cylinder {
  double a = 1.0, b = 2.0, height = 0.125, p = 1e-3;
  int n = 1;

  int columns() const { return 2 * n + 1; }
  int dofs() const { return 3 * columns(); }
  double node_R(int i) const { return a + (b - a) * i / (2.0 * n); }
  double node_Z(int j) const { return 0.5 * height * j; }
  double lame(const NeoHookean& m, double R) const {
    const double mu = m.mu(), lambda = m.K() - 2.0 * mu / 3.0, d = b * b - a * a;
    return p * a * a / (2 * (lambda + mu) * d) * R + p * a * a * b * b / (2 * mu * d) / R;
  }
};

// Adds the u_r block of an element matrix Ke (2 dofs per node) with element node k -> unknown
// dof[k].
template <int NN, class M>
void add_radial(const M& Ke, const std::array<int, NN>& dof, Eigen::MatrixXd& K) {
  for (int i = 0; i < NN; ++i)
    for (int j = 0; j < NN; ++j) K(dof[i], dof[j]) += Ke(2 * i, 2 * j);
}

Eigen::MatrixXd q2p1_stiffness(const NeoHookean& m, const Cylinder& c) {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(c.dofs(), c.dofs());
  for (int e = 0; e < c.n; ++e) {
    AxisymQ2Coords X;
    std::array<int, 9> dof;
    for (int a = 0; a < 9; ++a) {
      const int i = 2 * e + 1 + Q2::coordinate(a, 0), j = 1 + Q2::coordinate(a, 1);
      X.col(a) = Eigen::Vector2d(c.node_R(i), c.node_Z(j));
      dof[a] = i + c.columns() * j;
    }
    double energy;
    AxisymQ2Vector f;
    AxisymQ2Matrix Ke;
    REQUIRE(axisym_q2p1(m, Kinematics::small, X, X, energy, f, &Ke) == ElementStatus::ok);
    add_radial<9>(Ke, dof, K);
  }
  return K;
}

Eigen::MatrixXd q1p0_stiffness(const NeoHookean& m, const Cylinder& c) {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(c.dofs(), c.dofs());
  static const int corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int e = 0; e < 2 * c.n; ++e)
    for (int k = 0; k < 2; ++k) {
      AxisymCoords X;
      std::array<int, 4> dof;
      for (int a = 0; a < 4; ++a) {
        const int i = e + corner[a][0], j = k + corner[a][1];
        X.col(a) = Eigen::Vector2d(c.node_R(i), c.node_Z(j));
        dof[a] = i + c.columns() * j;
      }
      double energy;
      AxisymVector f;
      AxisymMatrix Ke;
      REQUIRE(axisym_q1p0(m, Kinematics::small, X, X, energy, f, &Ke) == ElementStatus::ok);
      add_radial<4>(Ke, dof, K);
    }
  return K;
}

// The same rectangles as the pure-displacement Q2 (3x3 Gauss, the full small-strain law at each
// point, u_r only: H_rR, H_rZ, H_tt), written here independently of the library's kernel: the
// element without the projection.
Eigen::MatrixXd q2_stiffness(const NeoHookean& m, const Cylinder& c) {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(c.dofs(), c.dofs());
  const Mat9 C = small_strain_tangent(m);
  const double g = std::sqrt(0.6), t[3] = {-g, 0.0, g}, w[3] = {5.0 / 9, 8.0 / 9, 5.0 / 9};
  const double dR = 2 * (c.node_R(1) - c.node_R(0)), dZ = c.height;
  for (int e = 0; e < c.n; ++e) {
    std::array<int, 9> dof;
    for (int a = 0; a < 9; ++a)
      dof[a] = 2 * e + 1 + Q2::coordinate(a, 0) + c.columns() * (1 + Q2::coordinate(a, 1));
    for (int qi = 0; qi < 3; ++qi)
      for (int qj = 0; qj < 3; ++qj) {
        const Q2::Point xi(t[qi], t[qj]);
        const Q2::Values N = Q2::values(xi);
        const Q2::Gradients dN = Q2::gradients(xi);
        const double R = c.node_R(2 * e + 1) + 0.5 * dR * xi(0);
        Eigen::Matrix<double, 9, 9> B = Eigen::Matrix<double, 9, 9>::Zero();
        B.row(0) = dN.row(0) * (2 / dR);
        B.row(1) = dN.row(1) * (2 / dZ);
        B.row(8) = N.transpose() / R;
        const double dV = 2 * pi * R * (dR * dZ / 4) * w[qi] * w[qj];
        const Eigen::Matrix<double, 9, 9> Ke = dV * B.transpose() * C * B;
        for (int i = 0; i < 9; ++i)
          for (int j = 0; j < 9; ++j) K(dof[i], dof[j]) += Ke(i, j);
      }
  }
  return K;
}

// Max nodal error of u_r against Lame, relative to u(a). The load 2 pi a p int N dZ on the
// inner face: weights height (1, 4, 1) / 6 on its quadratic edge, height (1, 2, 1) / 4 on the
// two linear edges of the Q1P0 mesh (both exact for the constant pressure).
double cylinder_error(const NeoHookean& m, const Cylinder& c, const Eigen::MatrixXd& K,
                      bool quadratic) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(K.rows());
  const double load = 2 * pi * c.a * c.p * c.height;
  const std::array<double, 3> share = quadratic ? std::array<double, 3>{1.0 / 6, 4.0 / 6, 1.0 / 6}
                                                : std::array<double, 3>{0.25, 0.5, 0.25};
  for (int j = 0; j < 3; ++j) f(c.columns() * j) = load * share[j];
  const Eigen::VectorXd u = K.ldlt().solve(f);
  double err = 0;
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < c.columns(); ++i)
      err = std::max(err, std::abs(u(i + c.columns() * j) - c.lame(m, c.node_R(i))));
  return err / c.lame(m, c.a);
}

struct CylinderErrors {
  double q2p1, q2, q1p0;
};

CylinderErrors cylinder_errors(const NeoHookean& m, int n) {
  Cylinder c;
  c.n = n;
  return {cylinder_error(m, c, q2p1_stiffness(m, c), true),
          cylinder_error(m, c, q2_stiffness(m, c), true),
          cylinder_error(m, c, q1p0_stiffness(m, c), false)};
}

}  // namespace

TEST_CASE("Q2P1 no volumetric locking: thick-walled cylinder against Lame at nu = 0.4999",
          "[q2p1]") {
  const NeoHookean incompressible{1.0, 0.4999}, compressible{1.0, 0.3};
  constexpr int meshes = 4;  // 1, 2, 4, 8 Q2 elements: 9, 15, 27, 51 unknowns u_r
  std::array<CylinderErrors, meshes> near, comp;
  std::ostringstream table;
  for (int k = 0; k < meshes; ++k) {
    const int n = 1 << k;
    near[k] = cylinder_errors(incompressible, n);
    comp[k] = cylinder_errors(compressible, n);
    table << "n = " << n << " (" << 3 * (2 * n + 1) << " dofs), nu = 0.4999: Q2P1 " << near[k].q2p1
          << ", Q2 " << near[k].q2 << ", Q1P0 " << near[k].q1p0 << "; nu = 0.3: Q2P1 "
          << comp[k].q2p1 << ", Q2 " << comp[k].q2 << ", Q1P0 " << comp[k].q1p0 << "\n";
  }
  INFO(table.str());
  for (int k = 0; k < meshes; ++k) {
    CAPTURE(k);
    // Locking-free: as accurate at nu = 0.4999 as at nu = 0.3, where the error is the
    // discretisation's alone (the two Lame fields differ, so the constants do: 1.1 measured).
    CHECK(near[k].q2p1 < 1.5 * comp[k].q2p1);
    // The pure-displacement Q2 locks: its error is set by the 3 incompressibility constraints per
    // element on 2 new unknowns, not by the interpolation, and is orders of magnitude above the
    // mixed element's (270 to 3700 measured); a factor under 100 would not be locking.
    CHECK(near[k].q2 > 100 * near[k].q2p1);
    // At equal unknowns on the same nodes Q2P1 is more accurate than Q1P0 (4.6 to 155 times).
    CHECK(near[k].q2p1 < near[k].q1p0);
  }
  for (int k = 0; k + 1 < meshes; ++k) {
    CAPTURE(k);
    // Halving h: Q2P1 converges at third order at least (max-norm rate of quadratics for a
    // smooth field; the nodes superconverge towards h^4: 9.7, 13, 15 measured), so > 8; Q1P0 at
    // second order (> 3.5 leaves the pre-asymptotic first mesh room: 3.7, 3.9, 4.0 measured).
    CHECK(near[k].q2p1 > 8 * near[k + 1].q2p1);
    CHECK(near[k].q1p0 > 3.5 * near[k + 1].q1p0);
  }
}

TEST_CASE("Q2P1 inverted and degenerate elements are reported, never NaN", "[q2p1]") {
  const NeoHookean m{1.0, 0.4999};
  AxisymQ2Coords X;
  for (int a = 0; a < 9; ++a) X.col(a) = Eigen::Vector2d(1.0, 0.0) + 0.5 * Q2::node(a);
  double e;
  AxisymQ2Vector f;
  AxisymQ2Matrix K;
  AxisymQ2P1Stress s;
  auto zero_and_finite = [&] {
    return f.allFinite() && K.allFinite() && f.norm() == 0.0 && K.norm() == 0.0 &&
           e == std::numeric_limits<double>::infinity();
  };
  AxisymQ2Coords x = X;
  x.col(8) = Eigen::Vector2d(1.0, 1.5);  // centre pushed out through the top edge
  CHECK(axisym_q2p1(m, Kinematics::finite, X, x, e, f, &K) == ElementStatus::inverted);
  CHECK(zero_and_finite());
  CHECK(axisym_q2p1_stress(m, Kinematics::finite, X, x, s) == ElementStatus::inverted);
  x = X;
  x.col(2) = Eigen::Vector2d(0.2, -0.8);  // corner pushed through the opposite corner
  CHECK(axisym_q2p1(m, Kinematics::finite, X, x, e, f, &K) == ElementStatus::inverted);
  CHECK(zero_and_finite());
  // Small strain has no inversion: the same nodes are a valid (if large) displacement.
  CHECK(axisym_q2p1(m, Kinematics::small, X, x, e, f, &K) == ElementStatus::ok);
  CHECK((std::isfinite(e) && f.allFinite() && K.allFinite()));
  x = X;
  x.row(0).array() -= 2.0;  // moved across the axis: r < 0 with det of the r-z map > 0
  CHECK(axisym_q2p1(m, Kinematics::finite, X, x, e, f, &K) == ElementStatus::inverted);
  CHECK(zero_and_finite());
  x = X;
  x(1, 5) = NAN;
  CHECK(axisym_q2p1(m, Kinematics::finite, X, x, e, f, &K) == ElementStatus::inverted);
  CHECK(zero_and_finite());
  AxisymQ2Coords mirrored = X;
  mirrored.row(1) *= -1.0;
  CHECK(axisym_q2p1(m, Kinematics::finite, mirrored, mirrored, e, f, &K) ==
        ElementStatus::degenerate_reference);  // reflected: negative reference Jacobian
  CHECK(zero_and_finite());
  AxisymQ2Coords across = X;
  across.row(0).array() -= 1.0;  // the reference element straddles the axis
  CHECK(axisym_q2p1(m, Kinematics::small, across, across, e, f, &K) ==
        ElementStatus::degenerate_reference);
  CHECK(zero_and_finite());
}

TEST_CASE("Q2P1 Gauss points and rigid translation", "[q2p1]") {
  std::mt19937 gen(51);
  AxisymQ2Coords X, x_unused;
  random_element(gen, X, x_unused);
  const AxisymQ2Coords P = axisym_q2_gauss_points(X);
  // Point q at sqrt(3/5) times node q's natural coordinates: the interpolated position there.
  for (int q = 0; q < 9; ++q)
    CHECK((P.col(q) - X * Q2::values(std::sqrt(0.6) * Q2::node(q))).norm() < 1e-15);
  CHECK((P.col(8) - X.col(8)).norm() < 1e-15);  // the centre point is the centre node
  const NeoHookean m{1.0, 0.4999};
  for (Kinematics kin : {Kinematics::finite, Kinematics::small}) {
    double e;
    AxisymQ2Vector f;
    const AxisymQ2Coords xz = X.colwise() + Eigen::Vector2d(0.0, 0.7);  // the only rigid motion
    REQUIRE(axisym_q2p1(m, kin, X, xz, e, f) == ElementStatus::ok);
    const double zero = 1e-12 * m.K();  // F = I to roundoff; U' ~ K (J - 1)
    CHECK(std::abs(e) < zero);
    CHECK(f.norm() < zero);
  }
}
