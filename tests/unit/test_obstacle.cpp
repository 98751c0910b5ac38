// Tests of the rigid obstacles (MODEL.md §1, §4): closed forms of the half-space and sphere, and
// for the Vickers pyramid a geometry re-derived here (faces from their median line, edges from
// the square cross-section), derivatives against central differences in every region (face,
// edge, tip, inside; also close to the region boundaries), continuity along a path through all
// regions, the distance against brute-force sampling of the surface, and the symmetries.
#include "cgc/model/obstacle.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <stdexcept>
#include <vector>

namespace {

using cgc::model::Closest;
using cgc::Mat3;
using cgc::Vec3;
using cgc::pi;
constexpr double degree = pi / 180;

// One tolerance helper: max-norm |a - b| <= tol * scale (scalars as 1 x 1).
void check_close(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b, double tol, double scale) {
  const double err = (a - b).cwiseAbs().maxCoeff();
  CAPTURE(err / scale, scale);
  CHECK(err <= tol * scale);
}

void check_close(double a, double b, double tol, double scale) {
  check_close(Eigen::MatrixXd::Constant(1, 1, a), Eigen::MatrixXd::Constant(1, 1, b), tol, scale);
}

// FD step and the stencil's reach: every test point keeps a margin >= 10 h from the set where
// the closest feature changes, so the stencil never straddles a kink.
constexpr double fd_step = 1e-6;

// Central differences of r and n_p against dr/dx, dn/dx at x. The scale of dn/dx is its size,
// 1/r on edges and at the tip, 1/|x - c| on the sphere (where n_p is constant the differences
// are exact). Points have |y| <~ 1 and a lever >= 0.02: roundoff ~ eps |y| / h ~ 2e-10 (for
// n_p: eps / h against a scale >= 1) and truncation ~ (h / lever)^2 <= 3e-9 (n_p's third
// derivative ~ 1/lever^3 against 1/lever); 1e-8 bounds both.
void check_derivatives(const cgc::model::RigidObstacle& body, const Vec3& x) {
  const Closest c = body.closest(x);
  const double dn_scale = std::max(1.0 / std::abs(c.r), c.dn_dx.norm());
  for (int k = 0; k < 3; ++k) {
    const Vec3 h = fd_step * Vec3::Unit(k);
    const Closest p = body.closest(x + h), m = body.closest(x - h);
    CAPTURE(k);
    check_close((p.r - m.r) / (2 * fd_step), c.dr_dx(k), 1e-8, 1.0);
    check_close((p.n_p - m.n_p) / (2 * fd_step), c.dn_dx.col(k), 1e-8, dn_scale);
  }
}

// The pyramid derived independently of the library: face i holds its median line (at alpha to
// the axis, azimuth theta_i) and the horizontal across it; the cross-section at height z is a
// square whose corner i (azimuth theta_i + 45 deg, shared by faces i and i + 1) lies at the
// horizontal distance sqrt(2) z tan(alpha).
struct Pyramid {
  std::array<Vec3, 4> n, corner, e;  // corner at height 1; e: unit edge direction
};

Pyramid reference_pyramid(double alpha_deg, double azimuth_deg) {
  Pyramid g;
  const double a = alpha_deg * degree;
  for (int i = 0; i < 4; ++i) {
    const double th = azimuth_deg * degree + i * pi / 2;
    const Vec3 median(std::sin(a) * std::cos(th), std::sin(a) * std::sin(th), std::cos(a));
    const Vec3 across(-std::sin(th), std::cos(th), 0);
    g.n[i] = median.cross(across).normalized();
    if (g.n[i].dot(Vec3::UnitZ()) > 0) g.n[i] = -g.n[i];  // the axis is inside
    const double phi = th + pi / 4, rho = std::sqrt(2.0) * std::tan(a);
    g.corner[i] = Vec3(rho * std::cos(phi), rho * std::sin(phi), 1);
    g.e[i] = g.corner[i].normalized();
  }
  return g;
}

double line_distance(const Vec3& y, const Vec3& e) { return (y - y.dot(e) * e).norm(); }

Vec3 slerp(const Vec3& a, const Vec3& b, double s) {
  const double psi = std::acos(a.dot(b));
  return (std::sin((1 - s) * psi) * a + std::sin(s * psi) * b) / std::sin(psi);
}

// A test point y (relative to the tip) and its distance to the boundary of its region.
struct Sample {
  Vec3 y;
  double margin;
};

// Above face i: foot at height z, fraction w from edge i-1 to edge i, lifted by r along n_i.
Sample face_sample(const Pyramid& g, int i, double z, double w, double r) {
  const Vec3 foot = z * ((1 - w) * g.corner[(i + 3) % 4] + w * g.corner[i]);
  const double m = std::min(line_distance(foot, g.e[(i + 3) % 4]), line_distance(foot, g.e[i]));
  return {foot + r * g.n[i], std::min(r, m)};
}

// Off edge j at t along it, at distance r in the normal cone between n_j and n_j+1 (fraction s).
Sample edge_sample(const Pyramid& g, int j, double t, double r, double s) {
  const Vec3& a = g.n[j];
  const Vec3& b = g.n[(j + 1) % 4];
  const double psi = std::acos(a.dot(b));
  return {t * g.e[j] + r * slerp(a, b, s),
          std::min({t, r * std::sin(s * psi), r * std::sin((1 - s) * psi)})};
}

// Below the tip: y in the polar cone (a positive combination of the normals), the tip's region.
Sample tip_sample(const Pyramid& g, const std::array<double, 4>& lambda) {
  Vec3 y = Vec3::Zero();
  for (int i = 0; i < 4; ++i) y += lambda[i] * g.n[i];
  double m = std::numeric_limits<double>::infinity();
  for (const Vec3& e : g.e) m = std::min(m, -y.dot(e));
  return {y, m};
}

// Inside: the region of the nearest face plane, bounded by the surface and by the planes where
// another face becomes the nearest.
Sample inside_sample(const Pyramid& g, const Vec3& y) {
  int top = 0;
  for (int i = 1; i < 4; ++i)
    if (g.n[i].dot(y) > g.n[top].dot(y)) top = i;
  double m = -g.n[top].dot(y);
  for (int i = 0; i < 4; ++i)
    if (i != top) m = std::min(m, (g.n[top] - g.n[i]).dot(y) / (g.n[top] - g.n[i]).norm());
  return {y, m};
}

// Distance from y to a dense sampling of the pyramid surface up to height zmax, and a bound
// (the largest grid-cell diameter) on how far the true closest point can be from a sample.
struct Sampled {
  double distance, resolution;
};

Sampled brute_force_distance(const Pyramid& g, const Vec3& y, double zmax, int n) {
  double best = std::numeric_limits<double>::infinity(), cell = 0;
  auto point = [&](int i, int a, int b) {  // face i, height index a, width index b
    const double z = zmax * a / n, w = double(b) / n;
    return Vec3(z * ((1 - w) * g.corner[(i + 3) % 4] + w * g.corner[i]));
  };
  for (int i = 0; i < 4; ++i)
    for (int a = 0; a <= n; ++a)
      for (int b = 0; b <= n; ++b) best = std::min(best, (y - point(i, a, b)).norm());
  for (int i = 0; i < 4; ++i)  // the cells grow with height: the top row holds the largest
    for (int b = 0; b < n; ++b) {
      const Vec3 p00 = point(i, n - 1, b), p01 = point(i, n - 1, b + 1);
      const Vec3 p10 = point(i, n, b), p11 = point(i, n, b + 1);
      cell = std::max({cell, (p00 - p11).norm(), (p01 - p10).norm(), (p00 - p01).norm(),
                       (p10 - p11).norm(), (p00 - p10).norm(), (p01 - p11).norm()});
    }
  return {best, cell};
}

std::mt19937 rng_for(int seed) { return std::mt19937(12345u + 7919u * unsigned(seed)); }

double uniform(std::mt19937& rng, double a, double b) {
  return std::uniform_real_distribution<double>(a, b)(rng);
}

// Which feature holds the closest point, read from the derivative: r tr(dn/dx) is 0 on a face,
// 1 on an edge, 2 at the tip.
int feature_of(const Closest& c) { return int(std::lround(c.r * c.dn_dx.trace())); }

const Vec3 tip(0.3, -0.2, 1.1);

}  // namespace

TEST_CASE("obstacle: half-space closed form and derivatives", "[obstacle]") {
  const int seed = GENERATE(range(0, 8));
  auto rng = rng_for(seed);
  const Vec3 p(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
  const Vec3 n = Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)).normalized();
  const cgc::model::HalfSpace plane(p, n);
  const Vec3 x(uniform(rng, -2, 2), uniform(rng, -2, 2), uniform(rng, -2, 2));
  CAPTURE(seed, x.transpose());
  const Closest c = plane.closest(x);
  // The foot x - r n lies on the plane and x - foot is along n: a few ulps of |x| + |p|.
  check_close(n.dot(x - c.r * c.n_p - p), 0.0, 1e-14, 4.0);
  check_close(c.n_p, n, 0, 1);
  CHECK(c.dn_dx.isZero(0));
  // On the normal's side at height 0.7 over the plane (a tangential shift does not matter).
  const Vec3 along = n.unitOrthogonal();
  check_close(plane.closest(p + 0.7 * n + 1.3 * along).r, 0.7, 1e-14, 4.0);
  check_close(plane.closest(p - 0.7 * n - 1.3 * along).r, -0.7, 1e-14, 4.0);
  check_derivatives(plane, x);
}

TEST_CASE("obstacle: sphere closed form and derivatives", "[obstacle]") {
  const int seed = GENERATE(range(0, 12));
  auto rng = rng_for(seed);
  const Vec3 c0(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
  const double R = uniform(rng, 0.3, 3);
  const cgc::model::Sphere sphere(c0, R);
  // Directions at random, distances from well inside (r = -0.9 R) to outside (r = R).
  const Vec3 d = Vec3(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1)).normalized();
  // |r| >= 0.05 R keeps the derivative test's scale max(1/|r|, |dn/dx|) near |dn/dx|.
  const double r = R * (seed % 2 ? uniform(rng, 0.05, 1.0) : uniform(rng, -0.9, -0.05));
  const Vec3 x = c0 + (R + r) * d;
  CAPTURE(seed, R, r);
  const Closest c = sphere.closest(x);
  check_close(c.r, r, 1e-14, 4.0);
  check_close(c.n_p, d, 1e-14, 1);  // roundoff of the normalisation
  CHECK((c.r < 0) == (r < 0));
  check_derivatives(sphere, x);
}

TEST_CASE("obstacle: parameters are validated with messages naming them", "[obstacle]") {
  using Catch::Matchers::Contains;
  const double nan = std::nan("");
  for (const Vec3& n : {Vec3(2, 0, 0), Vec3(0, 0, 0), Vec3(0.6, 0.8, 1e-5), Vec3(nan, 0, 1)})
    REQUIRE_THROWS_WITH(cgc::model::HalfSpace(Vec3::Zero(), n), Contains("normal"));
  REQUIRE_NOTHROW(cgc::model::HalfSpace(Vec3::Zero(), Vec3(0.6, 0.8, 0)));
  for (double R : {0.0, -1.0, nan, std::numeric_limits<double>::infinity()})
    REQUIRE_THROWS_WITH(cgc::model::Sphere(Vec3::Zero(), R), Contains("radius"));
  const cgc::model::Sphere sphere(Vec3(1, 2, 3), 1.0);
  REQUIRE_THROWS_AS(sphere.closest(Vec3(1, 2, 3)), std::invalid_argument);
  for (double a : {0.0, 90.0, -10.0, 120.0, nan})
    REQUIRE_THROWS_WITH(cgc::model::VickersPyramid(Vec3::Zero(), a), Contains("half_angle"));
  for (double az : {-181.0, 180.5, nan})
    REQUIRE_THROWS_WITH(cgc::model::VickersPyramid(Vec3::Zero(), 68.0, az), Contains("azimuth"));
  REQUIRE_NOTHROW(cgc::model::VickersPyramid(Vec3::Zero(), 45.0, -180.0));
}

TEST_CASE("obstacle: pyramid geometry matches the independent construction", "[obstacle]") {
  const double azimuth = GENERATE(0.0, 17.0, -45.0);
  const double alpha = GENERATE(68.0, 30.0);
  CAPTURE(azimuth, alpha);
  const cgc::model::VickersPyramid body(tip, alpha, azimuth);
  const Pyramid g = reference_pyramid(alpha, azimuth);
  // Trigonometry and cross products in double: a few ulps.
  for (int i = 0; i < 4; ++i) {
    check_close(body.normals()[i], g.n[i], 1e-15, 1);
    check_close(body.edges()[i], g.e[i], 1e-15, 1);
    // corner i lies on faces i and i + 1
    CHECK(std::abs(g.n[i].dot(g.corner[i])) <= 1e-14);
    CHECK(std::abs(g.n[(i + 1) % 4].dot(g.corner[i])) <= 1e-14);
  }
  // Opposite face planes open by 2 alpha (Vickers: 136 deg): the normals enclose 180 - 2 alpha.
  const double between = std::acos(g.n[0].dot(g.n[2])) / degree;
  CHECK(std::abs(between - (180 - 2 * alpha)) <= 1e-12);
  if (azimuth == 0.0) {  // face normals in the x-z and y-z planes
    CHECK(std::abs(body.normals()[0].y()) <= 1e-15);
    CHECK(std::abs(body.normals()[1].x()) <= 1e-15);
  }
}

namespace {
// Test points of every region with the feature expected there (0 face, 1 edge, 2 tip, -1
// inside): seeds 0-4 well inside their regions, seeds 5-9 within 1e-5 to 2e-4 (10 to 200 h)
// of a boundary between regions.
std::vector<std::pair<Sample, int>> region_samples(const Pyramid& g, int seed) {
  auto rng = rng_for(seed);
  const int i = seed % 4;
  const bool near = seed >= 5;
  const double z = uniform(rng, 0.05, 0.25), w = uniform(rng, 0.1, 0.9);
  std::array<double, 4> lam;
  for (double& l : lam) l = uniform(rng, 0.05, 0.5);
  Vec3 in = Vec3::Zero();
  for (const Vec3& e : g.e) in += uniform(rng, 0.02, 0.2) * e;
  if (near) {
    lam[(i + 2) % 4] = lam[(i + 3) % 4] = 2e-4;  // tip region, close to the edge i region
    // inside, first close to the plane where face i + 1 becomes the nearest, ...
    in = 0.3 * Vec3::UnitZ() + 0.2 * g.e[i] + 2e-4 * (g.n[i] - g.n[(i + 1) % 4]);
  }
  std::vector<std::pair<Sample, int>> out = {
      {face_sample(g, i, z, near ? 2e-4 : w, uniform(rng, 0.02, 0.3)), 0},
      {edge_sample(g, i, near ? 2e-4 : uniform(rng, 0.05, 0.3), uniform(rng, 0.05, 0.5),
                   near ? 1e-3 : uniform(rng, 0.1, 0.9)),
       1},
      {tip_sample(g, lam), 2},
      {inside_sample(g, in), -1}};
  if (near)  // ... then just below face i
    out.push_back({inside_sample(g, z * 0.5 * (g.corner[i] + g.corner[(i + 3) % 4]) -
                                        2e-4 * g.n[i]),
                   -1});
  return out;
}
}  // namespace

TEST_CASE("obstacle: pyramid derivatives in each region", "[obstacle]") {
  const double azimuth = GENERATE(0.0, 17.0);
  const int seed = GENERATE(range(0, 10));
  const cgc::model::VickersPyramid body(tip, 68.0, azimuth);
  const Pyramid g = reference_pyramid(68.0, azimuth);
  for (const auto& [s, feature] : region_samples(g, seed)) {
    CAPTURE(azimuth, seed, feature, s.y.transpose(), s.margin);
    REQUIRE(s.margin >= 10 * fd_step);
    const Closest c = body.closest(tip + s.y);
    CHECK((c.r < 0) == (feature < 0));
    if (feature >= 0) CHECK(feature_of(c) == feature);
    check_derivatives(body, tip + s.y);
  }
}

TEST_CASE("obstacle: pyramid distance against brute-force sampling of its surface", "[obstacle]") {
  const double azimuth = GENERATE(0.0, 17.0);
  const int seed = GENERATE(range(0, 10));
  const cgc::model::VickersPyramid body(tip, 68.0, azimuth);
  const Pyramid g = reference_pyramid(68.0, azimuth);
  for (const auto& [s, feature] : region_samples(g, seed)) {
    CAPTURE(azimuth, seed, feature, s.y.transpose());
    const Closest c = body.closest(tip + s.y);
    const Vec3 foot = s.y - c.r * c.n_p;
    // x_p is on the surface: on or inside every face plane, on one of them (a few ulps of |y|).
    double top = -std::numeric_limits<double>::infinity();
    for (const Vec3& n : g.n) top = std::max(top, n.dot(foot));
    CHECK(std::abs(top) <= 1e-14);
    // The projection onto a convex cone splits y into orthogonal parts, and so does the foot on
    // the nearest face plane inside: |x_p|^2 + r^2 = |y|^2.
    CHECK(std::abs(foot.squaredNorm() + c.r * c.r - s.y.squaredNorm()) <= 1e-14);
    // |x_p| <= |y|, so samples up to the height |y| hold the closest point. Every sample is a
    // surface point (|r| may not exceed the least sampled distance, up to roundoff), and the
    // closest point is within one cell diameter of a sample.
    const Sampled b = brute_force_distance(g, s.y, s.y.norm(), 300);
    CAPTURE(c.r, b.distance, b.resolution);
    CHECK(std::abs(c.r) <= b.distance + 1e-14);
    CHECK(b.distance - std::abs(c.r) <= b.resolution);
  }
}

TEST_CASE("obstacle: pyramid closed forms on the axis", "[obstacle]") {
  const double alpha = GENERATE(68.0, 30.0);
  const double h = GENERATE(0.01, 0.7, 3.0);
  const cgc::model::VickersPyramid body(tip, alpha, 17.0);
  CAPTURE(alpha, h);
  // x - tip recovers h along the axis to eps (|tip| + h); a few of those relative to h.
  const double tol = 4 * std::numeric_limits<double>::epsilon() * (tip.norm() + h) / h;
  // Above the tip every face plane is at h sin(alpha); below it the tip is the closest point.
  const Closest above = body.closest(tip + h * Vec3::UnitZ());
  CHECK(std::abs(above.r + h * std::sin(alpha * degree)) <= tol * h);
  CHECK(above.dn_dx.isZero(0));
  const Closest below = body.closest(tip - h * Vec3::UnitZ());
  CHECK(std::abs(below.r - h) <= tol * h);
  check_close(below.n_p, -Vec3::UnitZ(), tol, 1);
  check_close(below.dn_dx, (Mat3::Identity() - Vec3::UnitZ() * Vec3::UnitZ().transpose()) / h,
              tol, 1 / h);
}

TEST_CASE("obstacle: pyramid r and n_p are continuous along a path through the regions",
          "[obstacle]") {
  const double azimuth = GENERATE(0.0, 17.0, 45.0);
  CAPTURE(azimuth);
  const cgc::model::VickersPyramid body(tip, 68.0, azimuth);
  const Pyramid g = reference_pyramid(68.0, azimuth);
  const Vec3 foot = 0.2 * 0.5 * (g.corner[3] + g.corner[0]);  // on face 0, height 0.2
  const std::vector<Vec3> waypoints = {foot - 0.1 * g.n[0], foot + 0.2 * g.n[0],
                                       0.25 * g.e[0] + 0.2 * (g.n[0] + g.n[1]).normalized(),
                                       -0.25 * Vec3::UnitZ()};
  std::vector<int> features;  // the sequence of regions visited, repeats removed
  Closest last = body.closest(tip + waypoints[0]);
  Vec3 y_last = waypoints[0];
  const int steps = 4000;
  for (std::size_t leg = 0; leg + 1 < waypoints.size(); ++leg)
    for (int k = 1; k <= steps; ++k) {
      const Vec3 y = waypoints[leg] + (waypoints[leg + 1] - waypoints[leg]) * k / steps;
      const Closest c = body.closest(tip + y);
      const int f = c.r < 0 ? -1 : feature_of(c);
      if (features.empty() || features.back() != f) features.push_back(f);
      // |grad r| = 1 and |dn/dx| <= 1/r (zero on faces and inside): between neighbours r moves
      // by at most the step, n_p by at most step / (least r - step); the factor 1 + 1e-9
      // covers roundoff in the differences.
      const double step = (y - y_last).norm();
      CAPTURE(leg, k, f);
      CHECK(std::abs(c.r - last.r) <= step * (1 + 1e-9));
      if (f <= 0 && (last.r < 0 || feature_of(last) == 0)) {
        CHECK((c.n_p - last.n_p).norm() <= 1e-15);  // the same face: n_p constant
      } else {
        const double lever = std::min(c.r, last.r) - step;
        REQUIRE(lever > 0);
        CHECK((c.n_p - last.n_p).norm() <= step / lever * (1 + 1e-9));
      }
      last = c;
      y_last = y;
    }
  CHECK(features == std::vector<int>{-1, 0, 1, 2});
}

TEST_CASE("obstacle: pyramid symmetry under quarter turns and mirror planes", "[obstacle]") {
  const double azimuth = GENERATE(0.0, 17.0);
  const int seed = GENERATE(range(0, 20));
  auto rng = rng_for(seed);
  const cgc::model::VickersPyramid body(tip, 68.0, azimuth);
  const Vec3 y(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
  const Closest c = body.closest(tip + y);
  if (std::abs(c.r) < 0.02) return;  // dn/dx ~ 1/r: keep the scale finite
  CAPTURE(azimuth, seed, y.transpose());
  std::vector<Mat3> maps;
  for (int k = 1; k < 4; ++k)  // quarter turns about the axis
    maps.push_back(Eigen::AngleAxisd(k * pi / 2, Vec3::UnitZ()).toRotationMatrix());
  for (int k = 0; k < 4; ++k) {  // mirrors through the axis, along face normals and edges
    const double phi = (azimuth + 45.0 * k) * degree;
    const Vec3 m(-std::sin(phi), std::cos(phi), 0);
    maps.push_back(Mat3::Identity() - 2 * m * m.transpose());
  }
  // Roundoff of the trigonometric construction and of the maps: a few ulps of |y| for r and
  // n_p, relative to 1/|r| for dn/dx.
  for (const Mat3& Q : maps) {
    const Closest q = body.closest(tip + Q * y);
    check_close(q.r, c.r, 1e-14, 1);
    check_close(q.n_p, Q * c.n_p, 1e-14, 1);
    check_close(q.dn_dx, Q * c.dn_dx * Q.transpose(), 1e-14, 1 / std::abs(c.r));
  }
}

// The cone seen independently: its surface points are tip + t (sin a e(phi) + cos a e_z), t >= 0.
Vec3 cone_point(double a, double t, double phi) {
  return t * Vec3(std::sin(a) * std::cos(phi), std::sin(a) * std::sin(phi), std::cos(a));
}

TEST_CASE("obstacle: cone distance against sampling of its surface, derivatives against FD", "[obstacle]") {
  const double half_angle = GENERATE(30.0, 70.3);
  const int seed = GENERATE(range(0, 20));
  auto rng = rng_for(seed);
  const double a = half_angle * degree;
  const cgc::model::Cone body(tip, half_angle);
  const Vec3 y(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
  CAPTURE(half_angle, seed, y.transpose());
  const Closest c = body.closest(tip + y);
  // The foot x_p = y - r n_p lies on the surface: at angle a from the axis (or at the tip).
  const Vec3 foot = y - c.r * c.n_p;
  const double rho_f = std::hypot(foot(0), foot(1));
  CHECK(std::abs(rho_f * std::cos(a) - foot(2) * std::sin(a)) <= 1e-14);
  CHECK(foot(2) >= -1e-14);
  // Outside, r is the least distance to the surface: against a grid of 400 x 400 surface points
  // up to t = 2 (|x_p| <= |y| <= sqrt 3) the least sampled distance is at least |r| (up to
  // roundoff) and exceeds it by at most one grid cell's diagonal. Inside, the depth below the
  // generator of the point's own meridian.
  if (c.r > 0) {
    double best = std::numeric_limits<double>::infinity();
    const int n = 400;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; j < n; ++j) best = std::min(best, (y - cone_point(a, 2.0 * i / n, 2 * pi * j / n)).norm());
    const double cell = std::hypot(2.0 / n, 2 * pi * 2.0 * std::sin(a) / n);
    CHECK(c.r <= best + 1e-14);
    CHECK(best - c.r <= cell);
  } else {
    const double rho = std::hypot(y(0), y(1));
    CHECK(c.r == Approx(rho * std::cos(a) - y(2) * std::sin(a)).margin(1e-15));
  }
  // Derivatives away from the axis (n_p turns with lever rho) and from the tip (lever |y|):
  // the FD stencil keeps a margin there (see check_derivatives).
  const double t = std::hypot(y(0), y(1)) * std::sin(a) + y(2) * std::cos(a);
  if (std::hypot(y(0), y(1)) > 0.02 && y.norm() > 0.02 && std::abs(t) > 10 * fd_step) check_derivatives(body, tip + y);
}

TEST_CASE("obstacle: cone closed forms and the equal-area half-angle", "[obstacle]") {
  const cgc::model::Cone body(tip, 60.0);
  // Below the tip on the axis: the tip is closest, at the distance below it.
  const Closest below = body.closest(tip - Vec3(0, 0, 0.4));
  CHECK(below.r == Approx(0.4).epsilon(1e-15));
  CHECK((below.n_p - Vec3(0, 0, -1)).norm() <= 1e-15);
  // On the generator's normal from a face point: r and n_p exactly.
  const Vec3 n(std::cos(60 * degree), 0, -std::sin(60 * degree));
  const Closest out = body.closest(tip + cone_point(60 * degree, 0.5, 0) + 0.3 * n);
  CHECK(out.r == Approx(0.3).epsilon(1e-14));
  CHECK((out.n_p - n).norm() <= 1e-15);
  // pi tan^2(a) = 4 tan^2(68 deg): the Vickers equivalent cone, 70.30 degrees.
  const double a = cgc::model::Cone::equal_area_half_angle(68.0);
  CHECK(pi * std::pow(std::tan(a * degree), 2) == Approx(4 * std::pow(std::tan(68 * degree), 2)).epsilon(1e-14));
  CHECK(a == Approx(70.30).margin(0.005));
  CHECK_THROWS_WITH(cgc::model::Cone(tip, 90.0), Catch::Contains("half_angle"));
}
