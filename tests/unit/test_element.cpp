// Q1P0 hexahedron and axisymmetric quad (mean dilatation, both kinematics): derivatives against
// finite differences, rigid motions, dilatation, inversion, patch tests, locking, and agreement of
// the axisymmetric element with a thin wedge of hexahedra.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include "cgc/element/q1p0.hpp"
#include "relative_error.hpp"

using namespace cgc;
using namespace cgc::model;
using cgc::fixtures::rel_error;
using namespace cgc::element;

namespace {

// Central differences in the nodal coordinates (size ~1): truncation ~h^2 ~ 1e-12 and roundoff
// ~eps |Pi| / h ~ 1e-10 relative to the force scale; 1e-6 leaves a wide margin.
constexpr double h = 1e-6;
constexpr double fd_tol = 1e-6;

const char* name(Kinematics k) { return k == Kinematics::finite ? "finite" : "small"; }

Mat3 rotation(double ax, double ay, double az) {
  return (Eigen::AngleAxisd(az, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(ay, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(ax, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Natural coordinates of the hex nodes (VTK order) and of the axisymmetric quad nodes.
Eigen::Vector3d hex_node(int a) {
  static const int s[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                              {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  return Eigen::Vector3d(s[a][0], s[a][1], s[a][2]);
}
Eigen::Vector2d quad_node(int a) {
  static const int s[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  return Eigen::Vector2d(s[a][0], s[a][1]);
}

// A distorted hex of size ~1 and a non-homogeneous finite deformation of it.
void random_hex(std::mt19937& gen, HexCoords& X, HexCoords& x) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double ax = u(gen), ay = u(gen), az = u(gen);
  const Mat3 Q = rotation(ax, ay, az);
  Mat3 F = Mat3::Identity();
  F += 0.25 * Mat3::NullaryExpr([&] { return u(gen); });
  for (int a = 0; a < 8; ++a) {
    const Eigen::Vector3d jitter = 0.12 * Eigen::Vector3d::NullaryExpr([&] { return u(gen); });
    X.col(a) = 0.5 * hex_node(a) + jitter + Eigen::Vector3d(0.3, -0.2, 0.1);
    x.col(a) = Q * F * X.col(a) + 0.06 * Eigen::Vector3d::NullaryExpr([&] { return u(gen); });
  }
}

// A distorted quad off the axis (R in ~[0.8, 1.8]) and a non-homogeneous deformation of it.
void random_axisym(std::mt19937& gen, AxisymCoords& X, AxisymCoords& x) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix2d F = Eigen::Matrix2d::Identity();
  F += 0.2 * Eigen::Matrix2d::NullaryExpr([&] { return u(gen); });
  for (int a = 0; a < 4; ++a) {
    const Eigen::Vector2d jitter = 0.1 * Eigen::Vector2d::NullaryExpr([&] { return u(gen); });
    X.col(a) = Eigen::Vector2d(1.3, 0.4) + 0.4 * quad_node(a) + jitter;
    x.col(a) = F * X.col(a) + 0.05 * Eigen::Vector2d::NullaryExpr([&] { return u(gen); });
  }
}

// Uniform interface for both element families in the generic checks below.
struct HexFamily {
  using Coords = HexCoords;
  using Vector = HexVector;
  using Matrix = HexMatrix;
  static ElementStatus eval(const NeoHookean& m, Kinematics k, const Coords& X, const Coords& x,
                            double& e, Vector& f, Matrix* K) {
    return hex_q1p0(m, k, X, x, e, f, K);
  }
  static void random(std::mt19937& gen, Coords& X, Coords& x) { random_hex(gen, X, x); }
};
struct AxisymFamily {
  using Coords = AxisymCoords;
  using Vector = AxisymVector;
  using Matrix = AxisymMatrix;
  static ElementStatus eval(const NeoHookean& m, Kinematics k, const Coords& X, const Coords& x,
                            double& e, Vector& f, Matrix* K) {
    return axisym_q1p0(m, k, X, x, e, f, K);
  }
  static void random(std::mt19937& gen, Coords& X, Coords& x) { random_axisym(gen, X, x); }
};

// Errors of force against FD of energy and of tangent against FD of force, and the tangent's
// asymmetry, all relative to the force / tangent norm.
template <class El>
std::array<double, 3> derivative_errors(const NeoHookean& m, Kinematics kin,
                                        const typename El::Coords& X,
                                        const typename El::Coords& x) {
  double e;
  typename El::Vector f, fp, fm, f_fd;
  typename El::Matrix K, K_fd;
  REQUIRE(El::eval(m, kin, X, x, e, f, &K) == ElementStatus::ok);
  for (int d = 0; d < f.size(); ++d) {
    typename El::Coords xp = x, xm = x;
    xp(d) += h;  // column-major storage: coordinate d % dim of node d / dim, the dof order
    xm(d) -= h;
    double ep, em;
    REQUIRE(El::eval(m, kin, X, xp, ep, fp, nullptr) == ElementStatus::ok);
    REQUIRE(El::eval(m, kin, X, xm, em, fm, nullptr) == ElementStatus::ok);
    f_fd(d) = (ep - em) / (2 * h);
    K_fd.col(d) = (fp - fm) / (2 * h);
  }
  return {rel_error(f, f_fd, m.mu()), rel_error(K, K_fd, m.mu()),
          rel_error(K, typename El::Matrix(K.transpose()), m.mu())};
}

}  // namespace

TEMPLATE_TEST_CASE("Q1P0 force and tangent against finite differences", "[element]", HexFamily,
                   AxisymFamily) {
  const int seed = GENERATE(range(1, 5));
  const double nu = GENERATE(0.3, 0.4999);
  const Kinematics kin = GENERATE(Kinematics::finite, Kinematics::small);
  std::mt19937 gen(seed);
  typename TestType::Coords X, x;
  TestType::random(gen, X, x);
  const NeoHookean m{1.0, nu};
  const auto err = derivative_errors<TestType>(m, kin, X, x);
  CAPTURE(seed, nu, name(kin), err[0], err[1], err[2]);
  CHECK(err[0] < fd_tol);
  CHECK(err[1] < fd_tol);
  CHECK(err[2] < 1e-13);  // B^T A B with symmetric A: roundoff (hex: mirrored, exact)
}

TEMPLATE_TEST_CASE("small kinematics: linear force, quadratic energy, finite tangent at rest",
                   "[element]", HexFamily, AxisymFamily) {
  const int seed = GENERATE(range(1, 4));
  std::mt19937 gen(10 + seed);
  typename TestType::Coords X, x;
  TestType::random(gen, X, x);
  const NeoHookean m{1.0, 0.45};
  double e0, e, e_fin;
  typename TestType::Vector f0, f, f_fin;
  typename TestType::Matrix K0, K, K_fin;
  REQUIRE(TestType::eval(m, Kinematics::small, X, X, e0, f0, &K0) == ElementStatus::ok);
  REQUIRE(TestType::eval(m, Kinematics::small, X, x, e, f, &K) == ElementStatus::ok);
  REQUIRE(TestType::eval(m, Kinematics::finite, X, X, e_fin, f_fin, &K_fin) ==
          ElementStatus::ok);
  const typename TestType::Coords du = x - X;
  const Eigen::Map<const typename TestType::Vector> u(du.data());
  // Roundoff of sums of O(10^2) terms: 1e-13 relative. At x = X, H = x g^T - I is roundoff
  // (~1e-16) and the quadratic energy ~K (1e-16)^2.
  CHECK(std::abs(e0) < 1e-26 * m.K());
  CHECK(f0.norm() < 1e-13 * m.mu());
  CHECK(rel_error(K, K0, m.mu()) < 1e-13);
  CHECK(rel_error(f, typename TestType::Vector(K0 * u), m.mu()) < 1e-13);
  CHECK(rel_error(e, 0.5 * u.dot(K0 * u), m.mu()) < 1e-13);
  // The Neo-Hookean element linearised at x = X is the B-bar element (E7 -> Hooke at F = I).
  CHECK(std::abs(e_fin) < 1e-14 * m.K());
  CHECK(rel_error(K_fin, K0, m.mu()) < 1e-13);
}

TEST_CASE("rigid motions give zero energy and force", "[element]") {
  const NeoHookean m{1.0, 0.4999};
  const double zero = 1e-12 * m.K();  // det Q = 1 to roundoff; U' ~ K (J - 1)
  std::mt19937 gen(3);
  HexCoords X, x;
  random_hex(gen, X, x);
  double e;
  HexVector f;
  for (const Mat3& Q : {rotation(0.3, -1.1, 2.0), rotation(3.0, 0.2, -0.7)}) {
    const HexCoords xr = (Q * X).colwise() + Eigen::Vector3d(0.5, -2.0, 1.0);
    REQUIRE(hex_q1p0(m, Kinematics::finite, X, xr, e, f) == ElementStatus::ok);
    CHECK(std::abs(e) < zero);
    CHECK(f.norm() < zero);
  }
  for (Kinematics kin : {Kinematics::finite, Kinematics::small}) {
    const HexCoords xt = X.colwise() + Eigen::Vector3d(0.5, -2.0, 1.0);
    REQUIRE(hex_q1p0(m, kin, X, xt, e, f) == ElementStatus::ok);
    CHECK(f.norm() < zero);
    AxisymCoords Xa, xa;
    AxisymVector fa;
    random_axisym(gen, Xa, xa);
    const AxisymCoords xz = Xa.colwise() + Eigen::Vector2d(0.0, 0.7);  // the only rigid motion
    REQUIRE(axisym_q1p0(m, kin, Xa, xz, e, fa) == ElementStatus::ok);
    CHECK(std::abs(e) < zero);
    CHECK(fa.norm() < zero);
  }
}

TEST_CASE("pure dilatation: element pressure and Cauchy stress are U'(J)", "[element]") {
  const NeoHookean m{1.0, 0.3};
  std::mt19937 gen(5);
  HexCoords X, x;
  AxisymCoords Xa, xa;
  random_hex(gen, X, x);
  random_axisym(gen, Xa, xa);
  for (double l : {0.8, 1.0, 1.3}) {
    // Independent: U(J) = K/4 (J^2 - 1) - K/2 ln J, U'(J) = K/2 (J - 1/J), J = l^3; small
    // strain: p = K tr(eps) = 3 K (l - 1).
    const double J = l * l * l, p_finite = 0.5 * m.K() * (J - 1.0 / J),
                 p_small = 3.0 * m.K() * (l - 1.0);
    HexStress s;
    AxisymStress sa;
    for (Kinematics kin : {Kinematics::finite, Kinematics::small}) {
      const double p = kin == Kinematics::finite ? p_finite : p_small;
      CAPTURE(l, name(kin));
      REQUIRE(hex_q1p0_stress(m, kin, X, l * X, s) == ElementStatus::ok);
      REQUIRE(axisym_q1p0_stress(m, kin, Xa, l * Xa, sa) == ElementStatus::ok);
      const double tol = 1e-13 * m.K();  // roundoff of a homogeneous state
      CHECK(s.pressure == Approx(p).margin(tol));
      CHECK(sa.pressure == Approx(p).margin(tol));
      CHECK((s.centre - p * Mat3::Identity()).norm() < tol);
      CHECK((sa.centre - p * Mat3::Identity()).norm() < tol);
      for (const Mat3& S : s.gauss) CHECK((S - p * Mat3::Identity()).norm() < tol);
      for (const Mat3& S : sa.gauss) CHECK((S - p * Mat3::Identity()).norm() < tol);
    }
  }
}

TEST_CASE("inverted and degenerate elements are reported, never NaN", "[element]") {
  const NeoHookean m{1.0, 0.3};
  HexCoords X;
  for (int a = 0; a < 8; ++a) X.col(a) = 0.5 * (hex_node(a) + Eigen::Vector3d::Ones());
  double e;
  HexVector f;
  HexMatrix K;
  HexStress s;
  auto all_finite = [&] { return f.allFinite() && K.allFinite(); };

  HexCoords x = X;
  x.col(6) = Eigen::Vector3d(-0.5, -0.5, -0.5);  // corner pushed through the opposite corner
  CHECK(hex_q1p0(m, Kinematics::finite, X, x, e, f, &K) == ElementStatus::inverted);
  CHECK(e == std::numeric_limits<double>::infinity());
  CHECK(all_finite());
  CHECK(f.norm() == 0.0);
  CHECK(hex_q1p0_stress(m, Kinematics::finite, X, x, s) == ElementStatus::inverted);
  // Small strain has no inversion: the same nodes are a valid (if large) displacement.
  CHECK(hex_q1p0(m, Kinematics::small, X, x, e, f, &K) == ElementStatus::ok);

  x = X;
  x(2, 4) = NAN;
  CHECK(hex_q1p0(m, Kinematics::finite, X, x, e, f, &K) == ElementStatus::inverted);
  CHECK(all_finite());

  const HexCoords mirrored = -X;  // reflected: negative reference Jacobian
  CHECK(hex_q1p0(m, Kinematics::finite, mirrored, mirrored, e, f, &K) ==
        ElementStatus::degenerate_reference);
  CHECK(all_finite());

  AxisymCoords Xa, xa;
  AxisymVector fa;
  AxisymMatrix Ka;
  for (int a = 0; a < 4; ++a) Xa.col(a) = Eigen::Vector2d(1.0, 0.0) + 0.5 * quad_node(a);
  xa = Xa;
  xa.row(0).array() -= 2.0;  // moved across the axis: r < 0 with det of the r-z map > 0
  CHECK(axisym_q1p0(m, Kinematics::finite, Xa, xa, e, fa, &Ka) == ElementStatus::inverted);
  CHECK((fa.allFinite() && Ka.allFinite() && e == std::numeric_limits<double>::infinity()));
  AxisymCoords across = Xa;
  across.row(0).array() -= 1.0;  // the reference element straddles the axis
  CHECK(axisym_q1p0(m, Kinematics::small, across, across, e, fa, &Ka) ==
        ElementStatus::degenerate_reference);
}

TEST_CASE("Gauss points are ordered like the nodes; axis nodes give finite results",
          "[element]") {
  HexCoords X;
  for (int a = 0; a < 8; ++a) X.col(a) = hex_node(a);
  CHECK((hex_gauss_points(X) - X / std::sqrt(3.0)).norm() < 1e-15);
  AxisymCoords Xa;
  for (int a = 0; a < 4; ++a) Xa.col(a) = Eigen::Vector2d(0.5, 0.0) + 0.5 * quad_node(a);
  // Nodes 0 and 3 lie on the axis R = 0: the Gauss points do not, so everything stays finite.
  const AxisymCoords expected =
      (Xa + (Xa.colwise() - Eigen::Vector2d(0.5, 0.0)) * (1.0 / std::sqrt(3.0) - 1.0));
  CHECK((axisym_gauss_points(Xa) - expected).norm() < 1e-15);
  AxisymCoords xa = 1.1 * Xa;
  double e;
  AxisymVector f;
  AxisymMatrix K;
  AxisymStress s;
  const NeoHookean m{1.0, 0.3};
  REQUIRE(axisym_q1p0(m, Kinematics::finite, Xa, xa, e, f, &K) == ElementStatus::ok);
  REQUIRE(axisym_q1p0_stress(m, Kinematics::finite, Xa, xa, s) == ElementStatus::ok);
  CHECK((std::isfinite(e) && f.allFinite() && K.allFinite() && s.centre.allFinite()));
}

namespace {

// A dense assembly of a small mesh, for the patch and locking tests: nodes are columns of X, x.
template <class El, int NN>
struct Mesh {
  static constexpr int dim = El::Coords::RowsAtCompileTime;
  Eigen::MatrixXd X, x;
  std::vector<std::array<int, NN>> elements;

  typename El::Coords gather(const Eigen::MatrixXd& Y, const std::array<int, NN>& e) const {
    typename El::Coords c;
    for (int a = 0; a < NN; ++a) c.col(a) = Y.col(e[a]);
    return c;
  }

  bool assemble(const NeoHookean& m, Kinematics kin, Eigen::VectorXd& f,
                Eigen::MatrixXd& K) const {
    f = Eigen::VectorXd::Zero(X.size());
    K = Eigen::MatrixXd::Zero(X.size(), X.size());
    for (const auto& e : elements) {
      double energy;
      typename El::Vector fe;
      typename El::Matrix Ke;
      if (El::eval(m, kin, gather(X, e), gather(x, e), energy, fe, &Ke) != ElementStatus::ok)
        return false;
      for (int a = 0; a < NN * dim; ++a) {
        const int A = dim * e[a / dim] + a % dim;
        f(A) += fe(a);
        for (int b = 0; b < NN * dim; ++b) K(A, dim * e[b / dim] + b % dim) += Ke(a, b);
      }
    }
    return true;
  }

  // Newton on the dofs of the free nodes (all others prescribed), residual f_int = 0. Returns
  // the number of iterations to |f_free| < tol, or -1.
  int solve_free(const NeoHookean& m, Kinematics kin, const std::vector<int>& free, double tol) {
    std::vector<int> dofs;
    for (int n : free)
      for (int i = 0; i < dim; ++i) dofs.push_back(dim * n + i);
    const int nf = static_cast<int>(dofs.size());
    for (int it = 0; it < 20; ++it) {
      Eigen::VectorXd f;
      Eigen::MatrixXd K;
      if (!assemble(m, kin, f, K)) return -1;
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

// 3x3x3 nodes on [0,2]^3, jittered, interior node 13 moved further; 8 hexes in VTK order.
Mesh<HexFamily, 8> hex_patch() {
  Mesh<HexFamily, 8> mesh;
  mesh.X.resize(3, 27);
  std::mt19937 gen(42);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  auto id = [](int i, int j, int k) { return i + 3 * j + 9 * k; };
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        const int n = id(i, j, k);
        mesh.X(0, n) = i + u(gen);
        mesh.X(1, n) = j + u(gen);
        mesh.X(2, n) = k + u(gen);
      }
  mesh.X.col(13) += Eigen::Vector3d(0.25, -0.2, 0.15);
  for (int k = 0; k < 2; ++k)
    for (int j = 0; j < 2; ++j)
      for (int i = 0; i < 2; ++i)
        mesh.elements.push_back({id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k),
                                 id(i, j + 1, k), id(i, j, k + 1), id(i + 1, j, k + 1),
                                 id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1)});
  return mesh;
}

// 3x3 nodes on [1,3] x [0,2] (off the axis), jittered, interior node 4 moved further.
Mesh<AxisymFamily, 4> axisym_patch() {
  Mesh<AxisymFamily, 4> mesh;
  mesh.X.resize(2, 9);
  std::mt19937 gen(43);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  auto id = [](int i, int j) { return i + 3 * j; };
  for (int j = 0; j < 3; ++j)
    for (int i = 0; i < 3; ++i) {
      mesh.X(0, id(i, j)) = 1 + i + u(gen);
      mesh.X(1, id(i, j)) = j + u(gen);
    }
  mesh.X(0, 4) += 0.2;
  mesh.X(1, 4) -= 0.25;
  for (int j = 0; j < 2; ++j)
    for (int i = 0; i < 2; ++i)
      mesh.elements.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
  return mesh;
}

// x = F X + c on all nodes, except the free node, which starts off that position.
template <class M, class Map>
void prescribe(M& mesh, const Map& map, int free, const Eigen::VectorXd& offset) {
  mesh.x = mesh.X;
  for (int n = 0; n < mesh.X.cols(); ++n) mesh.x.col(n) = map(mesh.X.col(n));
  mesh.x.col(free) += offset;
}

}  // namespace

TEST_CASE("patch test: distorted hexes reproduce a homogeneous deformation", "[element]") {
  const Kinematics kin = GENERATE(Kinematics::finite, Kinematics::small);
  const double nu = GENERATE(0.3, 0.4999);
  const NeoHookean m{1.0, nu};
  Mat3 F;
  F << 1.25, 0.3, -0.1, 0.1, 0.85, 0.2, -0.2, 0.15, 1.1;  // finite: det ~1.22; small: H = F - I
  const Eigen::Vector3d c(0.3, -0.2, 0.5);
  auto map = [&](const Eigen::Vector3d& X) -> Eigen::Vector3d { return F * X + c; };
  auto mesh = hex_patch();
  prescribe(mesh, map, 13, Eigen::Vector3d(0.2, -0.15, 0.1));
  // Residual tolerance: roundoff of the interior force, ~1e-15 times the stress scale K.
  const int its = mesh.solve_free(m, kin, {13}, 1e-12 * m.K());
  CAPTURE(name(kin), nu, its);
  REQUIRE(its > 0);
  // Consistent tangent: quadratic convergence, 6 steps at most measured from this offset.
  CHECK(its <= 8);
  const double err = (mesh.x.col(13) - map(mesh.X.col(13))).norm();
  CAPTURE(err);
  CHECK(err < 1e-10);
  // Every Gauss point carries the homogeneous stress (roundoff relative to the stress scale K).
  const Mat3 sigma = kin == Kinematics::finite ? cauchy_stress(m, F)
                                               : small_strain_stress(m, F - Mat3::Identity());
  for (const auto& e : mesh.elements) {
    HexStress s;
    REQUIRE(hex_q1p0_stress(m, kin, mesh.gather(mesh.X, e), mesh.gather(mesh.x, e), s) ==
            ElementStatus::ok);
    for (const Mat3& S : s.gauss) CHECK(rel_error(S, sigma, m.K()) < 1e-10);
  }
}

TEST_CASE("patch test: distorted axisymmetric quads reproduce a homogeneous deformation",
          "[element]") {
  const Kinematics kin = GENERATE(Kinematics::finite, Kinematics::small);
  const double nu = GENERATE(0.3, 0.4999);
  const NeoHookean m{1.0, nu};
  // The homogeneous axisymmetric states r = l R, z = b Z + c (F = diag(l, b, l) in (r, z, theta)).
  const bool finite = kin == Kinematics::finite;
  const double l = finite ? 1.3 : 1.02, b = finite ? 0.8 : 0.99;
  auto map = [&](const Eigen::Vector2d& X) -> Eigen::Vector2d {
    return Eigen::Vector2d(l * X(0), b * X(1) + 0.4);
  };
  auto mesh = axisym_patch();
  prescribe(mesh, map, 4, Eigen::Vector2d(0.15, -0.1));
  const int its = mesh.solve_free(m, kin, {4}, 1e-12 * m.K());  // roundoff, as for the hex
  CAPTURE(name(kin), nu, its);
  REQUIRE(its > 0);
  CHECK(its <= 8);  // quadratic convergence, as for the hex
  const double err = (mesh.x.col(4) - map(mesh.X.col(4))).norm();
  CAPTURE(err);
  CHECK(err < 1e-10);
  const Mat3 F = Eigen::Vector3d(l, b, l).asDiagonal();
  const Mat3 sigma = kin == Kinematics::finite ? cauchy_stress(m, F)
                                               : small_strain_stress(m, F - Mat3::Identity());
  for (const auto& e : mesh.elements) {
    AxisymStress s;
    REQUIRE(axisym_q1p0_stress(m, kin, mesh.gather(mesh.X, e), mesh.gather(mesh.x, e), s) ==
            ElementStatus::ok);
    for (const Mat3& S : s.gauss) CHECK(rel_error(S, sigma, m.K()) < 1e-10);
  }
}

namespace {

// Thick-walled cylinder a <= R <= b in plane strain (u_z = 0), internal pressure p, small
// strain: Lame's solution u(R) = A R + B / R with A = p a^2 / (2 (lambda + mu)(b^2 - a^2)),
// B = p a^2 b^2 / (2 mu (b^2 - a^2)) (from sigma_rr(a) = -p, sigma_rr(b) = 0).
struct Cylinder {
  double a = 1.0, b = 2.0, height = 0.125, p = 1e-3;
  int n = 8;  // elements through the wall, one through the height

  double lame(const NeoHookean& m, double R) const {
    const double mu = m.mu(), lambda = m.K() - 2.0 * mu / 3.0, d = b * b - a * a;
    return p * a * a / (2 * (lambda + mu) * d) * R + p * a * a * b * b / (2 * mu * d) / R;
  }
  double node_R(int i) const { return a + (b - a) * i / n; }
};

// The radial stiffness (u_r dofs of nodes i at Z = 0 and Z = height, index 2 i and 2 i + 1) of
// the Q1P0 element, from the library.
Eigen::MatrixXd q1p0_stiffness(const NeoHookean& m, const Cylinder& c) {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(2 * (c.n + 1), 2 * (c.n + 1));
  for (int e = 0; e < c.n; ++e) {
    AxisymCoords X;
    X << c.node_R(e), c.node_R(e + 1), c.node_R(e + 1), c.node_R(e), 0, 0, c.height, c.height;
    double energy;
    AxisymVector f;
    AxisymMatrix Ke;
    REQUIRE(axisym_q1p0(m, Kinematics::small, X, X, energy, f, &Ke) == ElementStatus::ok);
    const int dof[4] = {2 * e, 2 * e + 2, 2 * e + 3, 2 * e + 1};  // element node -> u_r dof
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) K(dof[i], dof[j]) += Ke(2 * i, 2 * j);
  }
  return K;
}

// The same rectangles as fully integrated Q1 (2x2 Gauss, dilatation per Gauss point), written
// here independently of the library: the element that locks.
Eigen::MatrixXd q1_stiffness(const NeoHookean& m, const Cylinder& c) {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(2 * (c.n + 1), 2 * (c.n + 1));
  const Mat9 C = small_strain_tangent(m);
  const double g = 1.0 / std::sqrt(3.0);
  for (int e = 0; e < c.n; ++e) {
    const double R0 = c.node_R(e), dR = c.node_R(e + 1) - R0;
    for (double xi : {-g, g})
      for (double eta : {-g, g}) {
        const double R = R0 + 0.5 * (1 + xi) * dR;
        // Nodes (R0,0), (R1,0), (R0,h), (R1,h) with u_r only: H_rr, H_rz, H_tt.
        Eigen::Matrix<double, 9, 4> B = Eigen::Matrix<double, 9, 4>::Zero();
        const double sr[4] = {-1, 1, -1, 1}, sz[4] = {-1, -1, 1, 1};
        for (int a = 0; a < 4; ++a) {
          B(0, a) = sr[a] * (1 + sz[a] * eta) / (2 * dR);
          B(1, a) = sz[a] * (1 + sr[a] * xi) / (2 * c.height);
          B(8, a) = (1 + sr[a] * xi) * (1 + sz[a] * eta) / (4 * R);
        }
        const Eigen::Matrix4d Ke = B.transpose() * C * B * 2 * pi * R * dR * c.height / 4;
        const int dof[4] = {2 * e, 2 * e + 2, 2 * e + 1, 2 * e + 3};
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 4; ++j) K(dof[i], dof[j]) += Ke(i, j);
      }
  }
  return K;
}

// Max nodal error of u_r against Lame, relative to u(a).
double cylinder_error(const NeoHookean& m, const Cylinder& c, const Eigen::MatrixXd& K) {
  Eigen::VectorXd f = Eigen::VectorXd::Zero(K.rows());
  f(0) = f(1) = c.p * pi * c.a * c.height;  // p 2 pi a h, shared by the two inner nodes
  const Eigen::VectorXd u = K.ldlt().solve(f);
  double err = 0;
  for (int i = 0; i <= c.n; ++i)
    for (int k = 0; k < 2; ++k)
      err = std::max(err, std::abs(u(2 * i + k) - c.lame(m, c.node_R(i))));
  return err / c.lame(m, c.a);
}

}  // namespace

TEST_CASE("no volumetric locking: thick-walled cylinder against Lame at nu = 0.4999",
          "[element]") {
  const Cylinder c;
  const NeoHookean compressible{1.0, 0.3}, incompressible{1.0, 0.4999};
  const double q1p0_03 = cylinder_error(compressible, c, q1p0_stiffness(compressible, c));
  const double q1p0_05 = cylinder_error(incompressible, c, q1p0_stiffness(incompressible, c));
  const double q1_03 = cylinder_error(compressible, c, q1_stiffness(compressible, c));
  const double q1_05 = cylinder_error(incompressible, c, q1_stiffness(incompressible, c));
  CAPTURE(q1p0_03, q1p0_05, q1_03, q1_05);
  // Discretisation error of 8 linear elements through the wall: O(dR^2) ~ 1e-2 or below, for
  // both elements when compressible.
  CHECK(q1p0_03 < 1e-2);
  CHECK(q1_03 < 1e-2);
  // Q1P0 stays as accurate near incompressibility; Q1 locks (its displacement collapses).
  CHECK(q1p0_05 < 1e-2);
  CHECK(q1_05 > 0.5);
}

namespace {

// A thin wedge of angle dtheta around the z axis as one hex: hex node (xi, eta, zeta) is the
// axisymmetric node (xi, zeta) at angle eta dtheta / 2.
HexCoords wedge(const AxisymCoords& rz, double dtheta) {
  static const int quad_of_hex[8] = {0, 1, 1, 0, 3, 2, 2, 3};
  HexCoords X;
  for (int a = 0; a < 8; ++a) {
    const double t = hex_node(a)(1) * dtheta / 2, r = rz(0, quad_of_hex[a]);
    X.col(a) = Eigen::Vector3d(r * std::cos(t), r * std::sin(t), rz(1, quad_of_hex[a]));
  }
  return X;
}

// d x_hex / d q_axisym: the hex nodes move radially along their fixed angle and in z.
Eigen::Matrix<double, 24, 8> wedge_map(double dtheta) {
  static const int quad_of_hex[8] = {0, 1, 1, 0, 3, 2, 2, 3};
  Eigen::Matrix<double, 24, 8> T = Eigen::Matrix<double, 24, 8>::Zero();
  for (int a = 0; a < 8; ++a) {
    const double t = hex_node(a)(1) * dtheta / 2;
    const int A = quad_of_hex[a];
    T(3 * a, 2 * A) = std::cos(t);
    T(3 * a + 1, 2 * A) = std::sin(t);
    T(3 * a + 2, 2 * A + 1) = 1.0;
  }
  return T;
}

// Relative differences (energy, force, tangent) of a wedge hex against the axisymmetric element
// scaled by dtheta / (2 pi).
std::array<double, 3> wedge_difference(const NeoHookean& m, const AxisymCoords& X,
                                       const AxisymCoords& x, double dtheta) {
  double e_ax, e_hex;
  AxisymVector f_ax;
  AxisymMatrix K_ax;
  HexVector f_hex;
  HexMatrix K_hex;
  REQUIRE(axisym_q1p0(m, Kinematics::finite, X, x, e_ax, f_ax, &K_ax) == ElementStatus::ok);
  REQUIRE(hex_q1p0(m, Kinematics::finite, wedge(X, dtheta), wedge(x, dtheta), e_hex, f_hex,
                   &K_hex) == ElementStatus::ok);
  const double s = dtheta / (2 * pi);
  const auto T = wedge_map(dtheta);
  return {rel_error(e_hex, s * e_ax, 0.0),
          rel_error(AxisymVector(T.transpose() * f_hex), AxisymVector(s * f_ax), 0.0),
          rel_error(AxisymMatrix(T.transpose() * K_hex * T), AxisymMatrix(s * K_ax), 0.0)};
}

}  // namespace

TEST_CASE("axisymmetric element agrees with a thin wedge of hexahedra", "[element]") {
  const int seed = GENERATE(1, 2, 3);
  std::mt19937 gen(500 + seed);
  AxisymCoords X, x;
  random_axisym(gen, X, x);
  const NeoHookean m{1.0, 0.45};
  const auto coarse = wedge_difference(m, X, x, 0.02);
  const auto fine = wedge_difference(m, X, x, 0.01);
  CAPTURE(seed, coarse[0], coarse[1], coarse[2], fine[0], fine[1], fine[2]);
  for (int k = 0; k < 3; ++k) {
    // The wedge's flat faces (chords) differ from the ring sector by O(dtheta^2): halving
    // dtheta divides the difference by ~4 (> 3 allows the O(dtheta^4) remainder), and the
    // coefficient is of order one (dtheta^2 = 1e-4 at the finer wedge).
    CHECK(fine[k] < coarse[k] / 3.0);
    CHECK(fine[k] < 1e-4);
  }
}
