// The second-order axisymmetric contact face (contact.hpp's AxisymEdge3, the 3-node edge of the
// Q2P1 ring) against rigid obstacles, and the mean dilatation of the 9-node ring (dilatation.hpp)
// that its current density carries: a straight edge is the 2-node edge's, a curved one carries
// the force of its parabola (an independent quadrature of the law along it), tangents against
// central FD (over the whole cell through J_k), ring volumes against closed forms; the ring's
// projected dilatation theta = Pr(det F) against det F where it is linear and an independent
// least-squares fit, and the kernel carrying it pointwise against the cell-mean kernel, a closed
// form on a flat face and FD over the cell.
#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <random>
#include <stdexcept>
#include <vector>

#include "cgc/element/contact.hpp"
#include "cgc/element/dilatation.hpp"
#include "cgc/element/linear_contact.hpp"
#include "cgc/element/quadrature.hpp"
#include "interaction_fixtures.hpp"

using namespace cgc;
using namespace cgc::model;
using namespace cgc::element;
using namespace cgc::fixtures;

namespace {

const Vec3 axis_z(0, 0, 1);

// (E4) from the law's statement: T = pi w0 [(1/45) s^9 - (1/3) s^3], s = r0/r (r0 = 1).
double traction(double w0, double r) {
  const double s = 1.0 / r;
  return pi * w0 * (std::pow(s, 9) / 45 - std::pow(s, 3) / 3);
}

// The 1D quadratic Lagrange polynomials on the nodes -1, 1, 0 (the edge's order), written here
// from their definition, and their derivatives.
double lagrange(int a, double t) { return a == 0 ? t * (t - 1) / 2 : a == 1 ? t * (t + 1) / 2 : 1 - t * t; }
double lagrange_derivative(int a, double t) { return a == 0 ? t - 0.5 : a == 1 ? t + 0.5 : -2 * t; }

// Romberg integration of f over [a, b]: trapezoid sums on 2^k panels extrapolated in h^2 until
// two diagonal entries agree to 1e-15 (f analytic on [a, b]: the table converges super-linearly).
template <class F>
double romberg(F f, double a, double b) {
  std::vector<std::vector<double>> R{{(b - a) / 2 * (f(a) + f(b))}};
  for (int k = 1; k <= 24; ++k) {
    const int panels = 1 << k;
    const double h = (b - a) / panels;
    double sum = 0;
    for (int i = 1; i < panels; i += 2) sum += f(a + i * h);
    R.push_back({R[k - 1][0] / 2 + h * sum});
    for (int j = 1; j <= k; ++j)
      R[k].push_back(R[k][j - 1] + (R[k][j - 1] - R[k - 1][j - 1]) / (std::pow(4.0, j) - 1));
    if (k >= 5 && std::abs(R[k][k] - R[k - 1][k - 1]) <= 1e-15 * std::abs(R[k][k])) return R[k][k];
  }
  FAIL("romberg: no convergence");
  return 0;
}

// The 9-node ring as an element of fixtures::fd_tangent (its nodes in shape_q2.hpp's order).
struct Q2Ring {
  static constexpr int nodes = 9, dim = 2, ndof = 18;
  using Nodes = AxisymQ2Coords;
};

// Edge 0-1 of the ring (its bottom, walked counterclockwise: body on the left) as the face:
// nodes {0, 1, 4}, the face's (end 0, end 1, middle).
constexpr int bottom_nodes[3] = {0, 1, 4};
AxisymEdge3::Nodes bottom_edge(const AxisymQ2Coords& x) {
  AxisymEdge3::Nodes f;
  for (int a = 0; a < 3; ++a) f.col(a) = x.col(bottom_nodes[a]);
  return f;
}

// d f_c / d x over the ring's dofs: the face's tangent in its nodes' columns, plus cell_tangent.
Eigen::MatrixXd in_cell_dofs(const FaceContact<AxisymEdge3>& c) {
  Eigen::MatrixXd K = c.cell_tangent;
  for (int b = 0; b < 3; ++b) K.middleCols(2 * bottom_nodes[b], 2) += c.tangent.middleCols(2 * b, 2);
  return K;
}

// A 9-node ring with straight sides: the corners c (counterclockwise), the mid-sides at the edges'
// midpoints and the centre at the corners' mean, so that the biquadratic map is the bilinear one.
AxisymQ2Coords straight_ring(const Eigen::Matrix<double, 2, 4>& c) {
  AxisymQ2Coords x;
  x.leftCols<4>() = c;
  for (int e = 0; e < 4; ++e) x.col(4 + e) = (c.col(e) + c.col((e + 1) % 4)) / 2;
  x.col(8) = c.rowwise().mean();
  return x;
}

// A distorted, curved 9-node ring (reference of the tangent and volume tests): a quadrilateral
// about [0.4, 1.8] x [1, 2.1] with every mid-side and the centre moved off the bilinear position.
AxisymQ2Coords curved_ring() {
  Eigen::Matrix<double, 2, 4> c;
  c << 0.4, 1.8, 1.7, 0.5, 1.0, 1.1, 2.2, 2.0;
  AxisymQ2Coords x = straight_ring(c);
  x.col(4) += Eigen::Vector2d(0.05, -0.15);  // the contact edge bulges towards the obstacle
  x.col(5) += Eigen::Vector2d(0.12, 0.03);
  x.col(6) += Eigen::Vector2d(-0.04, 0.1);
  x.col(7) += Eigen::Vector2d(-0.08, -0.05);
  x.col(8) += Eigen::Vector2d(0.06, 0.04);
  return x;
}

}  // namespace

TEST_CASE("q2 contact: a straight 3-node edge carries the 2-node edge's force and virtual work", "[q2contact]") {
  const bool cut = GENERATE(false, true);
  const int n = GENERATE(2, 6, 11);
  CAPTURE(cut, n);
  const InteractionLaw law = cut ? law_with(0.9, 2.0, 0.6) : law_with(0.9);
  const TestHalfSpace plane(Vec3(0.2, 0, 1.0));
  TestSphere sphere(3.0);
  sphere.position = Vec3(0, 0, -3.0);
  AxisymEdge::Nodes x2;  // body above, normal about -z
  x2 << 0.3, 1.9, 0.8, 1.3;
  AxisymEdge3::Nodes x3;
  x3 << x2, (x2.col(0) + x2.col(1)) / 2;  // the middle node at the midpoint
  // A linear field v(r, z) = v0 + B (r, z): both edges interpolate it exactly along a straight edge.
  Eigen::Matrix2d B;
  B << 0.7, -1.3, 0.4, 2.1;
  const Eigen::Vector2d v0(-0.6, 0.9);
  auto work = [&](const auto& f, const auto& x) {
    double W = 0;
    for (int a = 0; a < x.cols(); ++a) W += f.template segment<2>(2 * a).dot(v0 + B * x.col(a));
    return W;
  };
  for (const RigidObstacle* ob : both(plane, sphere)) {
    const auto c2 = face_contact<AxisymEdge>(x2, law, *ob, n, Linearise::no);
    const auto c3 = face_contact<AxisymEdge3>(x3, law, *ob, n, Linearise::no);
    REQUIRE(c2.active_points == n);
    CHECK(c3.active_points == n);
    // Both see the same points (position and area vector agree to a few ulps of |x| ~ 2); the
    // law amplifies a relative change of r by |r T'/T| <= 3 on these gaps (0.78 to 1.7), over
    // <= 11 terms of one sign: 1e-12 of the force bounds the roundoff with margin.
    const double scale = std::abs(c2.normal_force);
    CHECK(std::abs(c3.normal_force - c2.normal_force) < 1e-12 * scale);
    CHECK((c3.total_force - c2.total_force).norm() < 1e-12 * scale);
    const Eigen::Vector2d sum2 = c2.force.segment<2>(0) + c2.force.segment<2>(2);
    const Eigen::Vector2d sum3 = c3.force.segment<2>(0) + c3.force.segment<2>(2) + c3.force.segment<2>(4);
    CHECK((sum3 - sum2).norm() < 1e-12 * scale);
    // sum_a f_a . v(x_a) = sum_q w g_q . v(x(xi_q)) for either interpolation of a linear v; |v| ~ 5
    // over the edge, so the same bound times that.
    CHECK(std::abs(work(c3.force, x3) - work(c2.force, x2)) < 5e-12 * scale);
  }
}

TEST_CASE("q2 contact: a flat ring with an off-centre middle node carries T(h) pi (r2^2 - r1^2)", "[q2contact]") {
  const double h = GENERATE(0.65, 1.1, 2.0), r1 = GENERATE(0.0, 0.8), r2 = 2.3, w0 = 1.3;
  CAPTURE(h, r1);
  const InteractionLaw law = law_with(w0);
  AxisymEdge3::Nodes x;  // body above, walked towards larger r; the middle node 0.2 off the midpoint
  x << r1, r2, (r1 + r2) / 2 + 0.2, h, h, h;
  const double P = traction(w0, h) * pi * (r2 * r2 - r1 * r1);
  // The integrand T(h) 2 pi r(xi) r'(xi) is a cubic in xi: 2 Gauss points are exact, only
  // roundoff remains.
  for (const int n : {2, 5}) {
    const auto c = face_contact<AxisymEdge3>(x, law, TestHalfSpace(axis_z), n, Linearise::no);
    CHECK(c.normal_force == Approx(P).epsilon(1e-13));
    CHECK(c.total_force(2) == Approx(P).epsilon(1e-13));
    CHECK(c.force(1) + c.force(3) + c.force(5) == Approx(-P).epsilon(1e-13));
    // Linear theory: the reference face 0.4 higher, moved down onto the gap h and sideways; the
    // force is T of the normal gap on the projected reference area, the same closed form.
    AxisymEdge3::Nodes X = x, y = x;
    X.row(1).array() += 0.4;
    y.row(0) += Eigen::RowVector3d(0.0, 0.1, -0.05);
    const auto l = linear_face_contact<AxisymEdge3>(X, y, law, TestHalfSpace(axis_z), axis_z, n, Linearise::no);
    CHECK(l.normal_force == Approx(P).epsilon(1e-13));
  }
}

TEST_CASE("q2 contact: a curved edge over a flat carries the law integrated along its parabola", "[q2contact]") {
  const double w0 = 0.8;
  const InteractionLaw law = law_with(w0);
  AxisymEdge3::Nodes x;  // the middle node off the chord in r and z: a parabola, non-uniform in r
  x << 1.0, 2.0, 1.4, 0.8, 1.2, 0.7;
  // Reference: with n_p = e_z, cos(alpha) da = -n_p . A dxi = 2 pi r r' dxi, so the normal force is
  // int T(z(xi)) 2 pi r(xi) r'(xi) dxi over [-1, 1], by Romberg with this file's polynomials.
  auto along = [&](int row, double t) {
    double v = 0;
    for (int a = 0; a < 3; ++a) v += lagrange(a, t) * x(row, a);
    return v;
  };
  auto slope = [&](int row, double t) {
    double v = 0;
    for (int a = 0; a < 3; ++a) v += lagrange_derivative(a, t) * x(row, a);
    return v;
  };
  const double P = romberg([&](double t) { return traction(w0, along(1, t)) * 2 * pi * along(0, t) * slope(0, t); },
                           -1.0, 1.0);
  // Gauss-Legendre converges like n^8 rho^(-2n) (test_contact.cpp), rho the Bernstein ellipse
  // through the nearest pole of T(z(xi)), a root of the quadratic z(xi).
  const double qa = (x(1, 0) + x(1, 1)) / 2 - x(1, 2), qb = (x(1, 1) - x(1, 0)) / 2, qc = x(1, 2);
  const std::complex<double> root = (-qb + std::sqrt(std::complex<double>(qb * qb - 4 * qa * qc))) / (2 * qa);
  const std::complex<double> s = std::sqrt(root * root - 1.0);
  const double rho = std::max(std::abs(root + s), std::abs(root - s));
  REQUIRE(rho > 3.3);  // here 3.33: at n = 32, 32^8 rho^-64 ~ 1e-21, far below roundoff
  const auto c = face_contact<AxisymEdge3>(x, law, TestHalfSpace(axis_z), 32, Linearise::no);
  // Roundoff of 32 terms of one sign (T < 0 on z in [0.7, 1.2]) and Romberg's 1e-15 stop.
  CHECK(c.normal_force == Approx(P).epsilon(1e-13));
  CHECK(c.total_force(2) == Approx(P).epsilon(1e-13));
  CHECK(std::abs(c.total_force(0)) < 1e-13 * std::abs(P));  // a flat's normal has no r part
  // The chord (a 2-node edge on the end nodes) misses the bulge: the curvature is seen.
  const AxisymEdge::Nodes chord = x.leftCols<2>();
  const double Pc = face_contact<AxisymEdge>(chord, law, TestHalfSpace(axis_z), 32, Linearise::no).normal_force;
  CHECK(std::abs(Pc - P) > 0.05 * std::abs(P));
}

TEST_CASE("q2 contact: tangents match central FD, through J_k over the 9-node cell", "[q2contact]") {
  const unsigned seed = GENERATE(1u, 2u, 3u);
  const bool cut = GENERATE(false, true);
  CAPTURE(seed, cut);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.08, 0.08);
  // With the cut-off part of the face lies beyond it (and some points in the taper).
  const InteractionLaw law = cut ? law_with(0.7, 1.2, 0.2) : law_with(0.7);
  const TestHalfSpace plane(Vec3(0.2, 0, 1.0));
  TestSphere sphere(3.0);
  sphere.position = Vec3(0, 0, -3.0);
  const AxisymQ2Coords X = curved_ring();
  // The current cell: stretched (J_k about 1.2) and jiggled node by node.
  AxisymQ2Coords cell = X;
  cell.row(0) *= 1.1;
  cell.row(1) = 0.8 + 1.1 * (cell.row(1).array() - 1.0);
  for (int a = 0; a < 9; ++a) cell.col(a) += Eigen::Vector2d(u(rng), u(rng));
  REQUIRE(std::abs(mean_dilatation(X, cell).J - 1) > 0.1);
  for (const RigidObstacle* ob : both(plane, sphere)) {
    // J_k = 1: the face's own tangent.
    const auto c = checked_tangent<AxisymEdge3>(bottom_edge(cell), [&](const AxisymEdge3::Nodes& y) {
      return face_contact<AxisymEdge3>(y, law, *ob, 6, Linearise::yes);
    });
    CHECK(c.active_points > 0);
    // J_k the cell's mean dilatation: f_c depends on all 9 nodes, the FD runs over the cell.
    const auto eval = [&](const AxisymQ2Coords& y) {
      return face_contact<AxisymEdge3>(bottom_edge(y), mean_dilatation(X, y), law, *ob, 6, Linearise::yes);
    };
    CHECK(rel_error(in_cell_dofs(eval(cell)), fd_tangent<Q2Ring>(cell, eval)) < fd_tol);
    // Linear theory: reference face X's bottom, current the cell's.
    const auto l = checked_tangent<AxisymEdge3>(bottom_edge(cell), [&](const AxisymEdge3::Nodes& y) {
      return linear_face_contact<AxisymEdge3>(bottom_edge(X), y, law, *ob, axis_z, 6, Linearise::yes);
    });
    CHECK(l.active_points > 0);
  }
}

TEST_CASE("q2 dilatation: ring volumes against closed forms and a finer rule", "[q2contact][dilatation]") {
  SECTION("straight sides: Pappus, and the 4-node ring's volume") {
    Eigen::Matrix<double, 2, 4> c;
    c << 0.3, 1.6, 1.9, 0.2, -0.4, -0.1, 1.2, 0.9;
    // Pappus: V = 2 pi r_c A, A and its centroid r_c from the shoelace formula.
    double A = 0, Ar = 0;
    for (int e = 0; e < 4; ++e) {
      const Eigen::Vector2d p = c.col(e), q = c.col((e + 1) % 4);
      const double cross = p(0) * q(1) - q(0) * p(1);
      A += cross / 2;
      Ar += (p(0) + q(0)) * cross / 6;
    }
    const double V = 2 * pi * Ar;
    // Both rules are exact for their cells; only roundoff of 9 (4) terms of O(V) remains.
    CHECK(cell_volume(straight_ring(c)).v == Approx(V).epsilon(1e-14));
    CHECK(cell_volume(AxisymCoords(c)).v == Approx(V).epsilon(1e-14));
    CHECK(A > 0);
  }
  SECTION("a curved top z = f(r): int 2 pi r (f(r) - z0) dr") {
    const double r1 = 0.5, r2 = 1.7, z0 = 0.2, fa = 1.0, fb = 0.3, fc = -0.25;
    auto f = [&](double r) { return fa + fb * r + fc * r * r; };
    // Nodes with r uniform in xi and z linear in eta from z0 to f(r): the biquadratic map is
    // exactly (r, z0 + (1 + eta)/2 (f(r) - z0)), which covers the region under the parabola.
    AxisymQ2Coords x;
    const double rs[3] = {r1, r2, (r1 + r2) / 2};  // xi = -1, 1, 0
    const int node[3][3] = {{0, 1, 4}, {7, 5, 8}, {3, 2, 6}};  // [eta row][xi = -1, 1, 0]
    for (int row = 0; row < 3; ++row)
      for (int k = 0; k < 3; ++k) x.col(node[row][k]) << rs[k], z0 + row / 2.0 * (f(rs[k]) - z0);
    const double V = 2 * pi *
                     ((fa - z0) * (r2 * r2 - r1 * r1) / 2 + fb * (std::pow(r2, 3) - std::pow(r1, 3)) / 3 +
                      fc * (std::pow(r2, 4) - std::pow(r1, 4)) / 4);
    CHECK(cell_volume(x).v == Approx(V).epsilon(1e-14));  // exact rule: roundoff only
  }
  SECTION("a distorted curved ring: the 3x3 rule is exact (degree 5 per direction)") {
    const AxisymQ2Coords x = curved_ring();
    // 2 pi r det(d(r, z)/dxi) from this file's polynomials, by the 8-point rule (exact to 15).
    const GaussRule& g = gauss_legendre(8, 8, "test");
    double V = 0;
    for (int i = 0; i < 8; ++i)
      for (int j = 0; j < 8; ++j) {
        const int s[9][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 0}, {1, 2}, {2, 1}, {0, 2}, {2, 2}};
        Eigen::Vector2d p = Eigen::Vector2d::Zero(), dxi = p, deta = p;
        for (int a = 0; a < 9; ++a) {
          const double lx = lagrange(s[a][0], g.x[i]), ly = lagrange(s[a][1], g.x[j]);
          p += lx * ly * x.col(a);
          dxi += lagrange_derivative(s[a][0], g.x[i]) * ly * x.col(a);
          deta += lx * lagrange_derivative(s[a][1], g.x[j]) * x.col(a);
        }
        V += g.w[i] * g.w[j] * 2 * pi * p(0) * (dxi(0) * deta(1) - deta(0) * dxi(1));
      }
    CHECK(cell_volume(x).v == Approx(V).epsilon(1e-14));  // both exact: roundoff of <= 64 terms
  }
}

TEST_CASE("q2 dilatation: J = 1 at rest, lambda^3 under x = lambda X, gradient against FD", "[q2contact][dilatation]") {
  const AxisymQ2Coords X = curved_ring();
  // At rest v and V are the same sum: exactly 1.
  CHECK(mean_dilatation(X, X).J == 1.0);
  // x = lambda X scales r and det(d(r, z)/dxi) by lambda and lambda^2; roundoff only.
  const double lambda = GENERATE(0.7, 1.3);
  CHECK(mean_dilatation(X, AxisymQ2Coords(lambda * X)).J == Approx(std::pow(lambda, 3)).epsilon(1e-14));
  // An axial translation keeps the volume.
  AxisymQ2Coords shifted = X;
  shifted.row(1).array() += 0.37;
  CHECK(mean_dilatation(X, shifted).J == Approx(1.0).epsilon(1e-14));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  AxisymQ2Coords x = X;
  for (int a = 0; a < 9; ++a) x.col(a) += Eigen::Vector2d(u(rng), u(rng));
  const Dilatation<18> d = mean_dilatation(X, x);
  Eigen::Matrix<double, 18, 1> fd;
  for (int k = 0; k < 18; ++k) {
    AxisymQ2Coords xp = x, xm = x;
    xp(k) += fd_h;  // column-major: entry k is dof k, node-major (r, z)
    xm(k) -= fd_h;
    fd(k) = (mean_dilatation(X, xp).J - mean_dilatation(X, xm).J) / (2 * fd_h);
  }
  // J is a cubic in the coordinates: central FD's truncation h^2 |J'''| / 6 ~ 1e-12; roundoff
  // eps |J| / h ~ 1e-10 against |dJ/dx| ~ 1: 1e-8 bounds both with margin.
  CHECK((d.gradient - fd).cwiseAbs().maxCoeff() < 1e-8 * d.gradient.cwiseAbs().maxCoeff());
}

// ---- The projected dilatation theta = Pr(det F) of the ring (q2p1.hpp) and the face kernel that
// carries it pointwise (contact.hpp's AxisymEdge3 overload with reference nodes).

namespace {

ProjectedDilatation projected_dilatation(const AxisymQ2Coords& X, const AxisymQ2Coords& x) {
  ProjectedDilatation theta;
  REQUIRE(axisym_q2p1_dilatation(Kinematics::finite, X, x, &theta) == ElementStatus::ok);
  return theta;
}

// A parallelogram ring with its bottom edge on Z = 0: the map from the parameter domain is affine,
// so every polynomial of degree 2 in (R, Z) is biquadratic in xi and the nodes interpolate it
// exactly.
AxisymQ2Coords parallelogram_ring() {
  Eigen::Matrix<double, 2, 4> c;
  c << 0.5, 1.7, 1.9, 0.7, 0.0, 0.0, 1.0, 1.0;
  return straight_ring(c);
}

// r = lambda R, z = h + Z + c Z^2 / 2 + d R Z: det F = (r/R) (dr/dR dz/dZ - dr/dZ dz/dR)
// = lambda^2 (1 + c Z + d R), linear in (R, Z); on the edge Z = 0 the face is flat at z = h.
struct Bending {
  double lambda, c, d, h;
  Eigen::Vector2d map(const Eigen::Vector2d& X) const {
    return {lambda * X(0), h + X(1) + c * X(1) * X(1) / 2 + d * X(0) * X(1)};
  }
  double det_F(const Eigen::Vector2d& X) const { return lambda * lambda * (1 + c * X(1) + d * X(0)); }
  AxisymQ2Coords of(const AxisymQ2Coords& X) const {
    AxisymQ2Coords x;
    for (int a = 0; a < 9; ++a) x.col(a) = map(X.col(a));
    return x;
  }
};

// The curved ring deformed non-homogeneously: stretched, bent (det F from about 1.3 at node 0 to
// 2.3 at node 2) and jiggled node by node; its bottom edge about 0.65 to 1 above z = 0.
AxisymQ2Coords bent_ring(const AxisymQ2Coords& X, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.06, 0.06);
  AxisymQ2Coords x;
  for (int a = 0; a < 9; ++a) {
    const double R = X(0, a), Z = X(1, a) - 1.0;
    x.col(a) << 1.1 * R + 0.1 * R * Z, 0.8 + Z + 0.15 * Z * Z + 0.12 * R * Z;
    x.col(a) += Eigen::Vector2d(u(rng), u(rng));
  }
  return x;
}

// The test's own 3x3 Gauss rule on the ring: the reference position, dV = 2 pi R det(dX/dxi) w,
// and det F = (r/R) det(dx/dxi) / det(dX/dxi), from this file's polynomials.
struct RingPoint {
  Eigen::Vector2d X;
  double dV, det_F;
};
std::vector<RingPoint> ring_points(const AxisymQ2Coords& X, const AxisymQ2Coords& x) {
  const int s[9][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}, {2, 0}, {1, 2}, {2, 1}, {0, 2}, {2, 2}};
  const GaussRule& g = gauss_legendre(3, 3, "test");
  std::vector<RingPoint> points;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      Eigen::Matrix2d dX = Eigen::Matrix2d::Zero(), dx = dX;  // columns d/dxi, d/deta
      Eigen::Vector2d P = Eigen::Vector2d::Zero(), p = P;
      for (int a = 0; a < 9; ++a) {
        const double lx = lagrange(s[a][0], g.x[i]), ly = lagrange(s[a][1], g.x[j]);
        const Eigen::Vector2d dN(lagrange_derivative(s[a][0], g.x[i]) * ly, lx * lagrange_derivative(s[a][1], g.x[j]));
        P += lx * ly * X.col(a);
        p += lx * ly * x.col(a);
        dX += X.col(a) * dN.transpose();
        dx += x.col(a) * dN.transpose();
      }
      points.push_back({P, g.w[i] * g.w[j] * 2 * pi * P(0) * dX.determinant(),
                        p(0) / P(0) * dx.determinant() / dX.determinant()});
    }
  return points;
}

// Reference positions where theta is compared: the nodes and the centroids of the corners.
std::vector<Eigen::Vector2d> sample_points(const AxisymQ2Coords& X) {
  std::vector<Eigen::Vector2d> at;
  for (int a = 0; a < 9; ++a) at.push_back(X.col(a));
  at.push_back(X.leftCols<4>().rowwise().mean());
  return at;
}

}  // namespace

TEST_CASE("q2 density: theta = det F wherever det F is in P1", "[q2contact][q2density]") {
  SECTION("homogeneous: u_r = a r, u_z = b z on the curved ring, det F = (1 + a)^2 (1 + b)") {
    const double a = GENERATE(0.15, -0.2), b = GENERATE(-0.1, 0.25);
    CAPTURE(a, b);
    const AxisymQ2Coords X = curved_ring();
    AxisymQ2Coords x = X;
    x.row(0) *= 1 + a;
    x.row(1) *= 1 + b;
    const double J = (1 + a) * (1 + a) * (1 + b);
    const ProjectedDilatation theta = projected_dilatation(X, x);
    // det F is J at every Gauss point up to roundoff; the projection of a constant is that
    // constant (1 is in P1), through a 3x3 solve with a Gram matrix near the identity.
    for (const Eigen::Vector2d& P : sample_points(X)) CHECK(theta.at(P) == Approx(J).epsilon(1e-13));
  }
  SECTION("bending on an affine ring: det F = lambda^2 (1 + c Z + d R)") {
    const Bending bend{1.2, 0.3, -0.25, 0.0};
    const AxisymQ2Coords X = parallelogram_ring();
    const ProjectedDilatation theta = projected_dilatation(X, bend.of(X));
    // x is interpolated exactly (degree 2 on an affine map), so det F is the linear field at every
    // Gauss point and its projection is itself: roundoff only.
    for (const Eigen::Vector2d& P : sample_points(X)) CHECK(theta.at(P) == Approx(bend.det_F(P)).epsilon(1e-13));
  }
}

TEST_CASE("q2 density: theta is the dV-weighted least-squares fit of det F in {1, R, Z}", "[q2contact][q2density]") {
  const unsigned seed = GENERATE(1u, 2u);
  CAPTURE(seed);
  const AxisymQ2Coords X = curved_ring(), x = bent_ring(X, seed);
  // The fit from the test's own quadrature, in the unscaled basis (1, R, Z) (same span).
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  double volume = 0, mean = 0;
  for (const RingPoint& q : ring_points(X, x)) {
    const Eigen::Vector3d b(1, q.X(0), q.X(1));
    normal += q.dV * b * b.transpose();
    rhs += q.dV * q.det_F * b;
    volume += q.dV;
  }
  const Eigen::Vector3d fit = normal.ldlt().solve(rhs);
  const ProjectedDilatation theta = projected_dilatation(X, x);
  // The condition number of the unscaled normal matrix (2e2 here, R and Z ~ 1) times eps and
  // the 9-term sums: 1e-12 bounds the roundoff of either solve with margin.
  for (const Eigen::Vector2d& P : sample_points(X))
    CHECK(theta.at(P) == Approx(fit.dot(Eigen::Vector3d(1, P(0), P(1)))).epsilon(1e-12));
  // theta really varies over the cell (otherwise the cell's mean would do) ...
  CHECK(std::abs(theta.at(X.col(0)) - theta.at(X.col(2))) > 0.05);
  // ... and keeps its mean: int Pr(J) dV = int J dV = v, the cell's current volume, so the mean of
  // theta is the mean dilatation (exact rules both, dilatation.hpp): roundoff only.
  for (const RingPoint& q : ring_points(X, x)) mean += q.dV * theta.at(q.X) / volume;
  CHECK(mean == Approx(mean_dilatation(X, x).J).epsilon(1e-13));
}

TEST_CASE("q2 density: the gradient of theta against central FD; small kinematics refused", "[q2contact][q2density]") {
  const AxisymQ2Coords X = curved_ring(), x = bent_ring(X, 3);
  const ProjectedDilatation theta = projected_dilatation(X, x);
  const Eigen::Vector2d P = X.col(4);  // a point on the contact edge, off the basis centre
  Eigen::Matrix<double, 3, 18> fd;
  Eigen::Matrix<double, 18, 1> fd_at;
  for (int k = 0; k < 18; ++k) {
    AxisymQ2Coords xp = x, xm = x;
    xp(k) += fd_h;  // column-major: entry k is dof k, node-major (r, z)
    xm(k) -= fd_h;
    const ProjectedDilatation tp = projected_dilatation(X, xp), tm = projected_dilatation(X, xm);
    fd.col(k) = (tp.modes - tm.modes) / (2 * fd_h);
    fd_at(k) = (tp.at(P) - tm.at(P)) / (2 * fd_h);
  }
  // The modes are cubic in x (M^-1 int phi det F dV, M fixed by X): central FD's truncation
  // h^2 |theta'''| / 6 ~ 1e-12; roundoff eps |theta| / h ~ 1e-10 against gradients ~ 1: 1e-8.
  CHECK(rel_error(theta.gradient, fd) < 1e-8);
  CHECK(rel_error(theta.gradient_at(P), fd_at) < 1e-8);
  ProjectedDilatation unused;
  CHECK_THROWS_AS(axisym_q2p1_dilatation(Kinematics::small, X, x, &unused), std::invalid_argument);
}

TEST_CASE("q2 density: a homogeneous deformation carries the cell-mean kernel's force and tangent", "[q2contact][q2density]") {
  const bool cut = GENERATE(false, true);
  CAPTURE(cut);
  const InteractionLaw law = cut ? law_with(0.7, 1.2, 0.2) : law_with(0.7);
  const TestHalfSpace plane(Vec3(0.2, 0, 1.0));
  TestSphere sphere(3.0);
  sphere.position = Vec3(0, 0, -3.0);
  const AxisymQ2Coords X = curved_ring();
  AxisymQ2Coords x = X;  // u_r = 0.15 r, u_z = -0.1 z, then down by 0.1: det F = 1.19 throughout
  x.row(0) *= 1.15;
  x.row(1) = 0.9 * x.row(1).array() - 0.1;
  const ProjectedDilatation theta = projected_dilatation(X, x);
  const Dilatation<18> mean = mean_dilatation(X, x);
  for (const RigidObstacle* ob : both(plane, sphere)) {
    const auto p = face_contact(bottom_edge(X), bottom_edge(x), theta, law, *ob, 6, Linearise::yes);
    const auto m = face_contact<AxisymEdge3>(bottom_edge(x), mean, law, *ob, 6, Linearise::yes);
    REQUIRE(m.active_points > 0);
    CHECK(p.active_points == m.active_points);
    // theta(X(xi)) and the mean are both det F up to roundoff (1e-15 relative), which the two
    // kernels carry through the same terms: 1e-12 of the largest entry bounds it with margin.
    CHECK(p.normal_force == Approx(m.normal_force).epsilon(1e-12));
    CHECK(rel_error(p.force, m.force) < 1e-12);
    CHECK(rel_error(p.tangent, m.tangent) < 1e-12);
  }
}

TEST_CASE("q2 density: pointwise J_k on a flat face is int T(h) / theta 2 pi r dr, not the mean's force", "[q2contact][q2density]") {
  const double w0 = 0.9;
  const InteractionLaw law = law_with(w0);
  const Bending bend{1.2, 0.3, 0.5, 0.9};
  const AxisymQ2Coords X = parallelogram_ring(), x = bend.of(X);
  const ProjectedDilatation theta = projected_dilatation(X, x);
  const TestHalfSpace flat(axis_z);
  const auto c = face_contact(bottom_edge(X), bottom_edge(x), theta, law, flat, 16, Linearise::no);
  // On the bottom edge (Z = 0, R from R1 to R2): r = lambda R, z = h and theta = det F =
  // lambda^2 (1 + d R) (the ring reproduces it exactly, test above), so the normal force is
  // 2 pi T(h) int R / (1 + d R) dR = 2 pi T(h) [R/d - ln(1 + d R) / d^2] from R1 to R2.
  const double R1 = X(0, 0), R2 = X(0, 1), d = bend.d;
  auto primitive = [&](double R) { return R / d - std::log(1 + d * R) / (d * d); };
  const double P = 2 * pi * traction(w0, bend.h) * (primitive(R2) - primitive(R1));
  // Along the edge R = 1.1 + 0.6 xi: the integrand's pole R = -1/d = -2 sits at xi = -5.17, a
  // Bernstein ellipse rho = 10.2, so 16 Gauss points leave rho^-32 ~ 1e-32: roundoff of 16 terms
  // of one sign remains.
  CHECK(c.normal_force == Approx(P).epsilon(1e-13));
  CHECK(c.total_force(2) == Approx(P).epsilon(1e-13));
  CHECK(c.force(1) + c.force(3) + c.force(5) == Approx(-P).epsilon(1e-13));
  // The cell's mean dilatation also sees c Z and the rest of the cell: 12% off here.
  const auto m = face_contact<AxisymEdge3>(bottom_edge(x), mean_dilatation(X, x), law, flat, 16, Linearise::no);
  CHECK(std::abs(m.normal_force - P) > 0.05 * std::abs(P));
}

TEST_CASE("q2 density: the pointwise kernel's tangent matches central FD over the 9-node cell", "[q2contact][q2density]") {
  const unsigned seed = GENERATE(1u, 2u, 3u);
  const bool cut = GENERATE(false, true);
  CAPTURE(seed, cut);
  // With the cut-off part of the face lies beyond it (and some points in the taper).
  const InteractionLaw law = cut ? law_with(0.7, 1.2, 0.2) : law_with(0.7);
  const TestHalfSpace plane(Vec3(0.2, 0, 1.0));
  TestSphere sphere(3.0);
  sphere.position = Vec3(0, 0, -3.0);
  const AxisymQ2Coords X = curved_ring(), cell = bent_ring(X, seed);
  for (const RigidObstacle* ob : both(plane, sphere)) {
    const auto eval = [&](const AxisymQ2Coords& y) {
      return face_contact(bottom_edge(X), bottom_edge(y), projected_dilatation(X, y), law, *ob, 6, Linearise::yes);
    };
    const auto c = eval(cell);
    CHECK(c.active_points > 0);
    // fixtures' fd_h and fd_tol: theta is a cubic in x, smooth as the law's terms they are set for.
    CHECK(rel_error(in_cell_dofs(c), fd_tangent<Q2Ring>(cell, eval)) < fd_tol);
    // The own-density term is a real part of it (theta varies by a factor ~ 1.8 over the cell).
    CHECK(max_abs(c.cell_tangent) > 0.05 * max_abs(c.tangent));
  }
}
