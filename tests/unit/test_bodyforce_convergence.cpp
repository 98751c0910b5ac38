// Convergence of the body-force formulation against a flat neighbour (issue 20): a column of BF
// cells through the depth of a body carries, per area, the surface traction T(h) of E4 (E3
// integrated through the depth, closed form below) up to the volume quadrature's error, set by
// the first cell's depth H against its gap h, and the cut-off's, which misses the tail of the
// column beyond 0.9 c. The rules found here are the ones the sphere scene's BF runs use
// (bench/results/bodyforce_convergence.md); errors are in units of the maximum tension T_max.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

#include "cgc/element/bodyforce.hpp"
#include "interaction_fixtures.hpp"

using namespace cgc;
using namespace cgc::model;
using namespace cgc::element;
using namespace cgc::fixtures;

namespace {

// (E4) without cut-off: T(r) = pi w0 [(1/45) r^-9 - (1/3) r^-3], r0 = 1, w0 = 1 here.
double traction(double r) { return pi * (std::pow(r, -9) / 45 - std::pow(r, -3) / 3); }
// -T at its extremum r = 5^(-1/6): pi (sqrt5/3 - 5^1.5/45), written out rather than taken from law.cpp.
const double T_max = pi * (std::sqrt(5.0) / 3 - std::pow(5.0, 1.5) / 45);

// The cell [x0, x0 + side] x [y0, y0 + side] x [z0, z1] in the VTK node order.
HexCell::Nodes box(double z0, double z1, double x0 = 0, double y0 = 0, double side = 1) {
  HexCell::Nodes x;
  const double c[8][3] = {{0, 0, z0}, {1, 0, z0}, {1, 1, z0}, {0, 1, z0}, {0, 0, z1}, {1, 0, z1}, {1, 1, z1}, {0, 1, z1}};
  for (int i = 0; i < 8; ++i) x.col(i) << x0 + side * c[i][0], y0 + side * c[i][1], c[i][2];
  return x;
}

// Force per area of unit-area hexahedra of depth H stacked from the gap h to h + depth over a
// rigid obstacle or a flat neighbour surface (any Neighbour body_contact accepts).
template <class Neighbour>
double column(const InteractionLaw& law, const Neighbour& flat, double h, double H, double depth, int n) {
  double f = 0;
  for (double z = h; z < h + depth - 1e-12; z += H) f += body_contact<HexCell>(box(z, z + H), law, flat, n, Linearise::no).total_force(2);
  return f;
}

// The gaps 0.8..3 r0 of the attractive zone in steps of 0.1 r0.
std::vector<double> gaps() {
  std::vector<double> g;
  for (int i = 0; i <= 22; ++i) g.push_back(0.8 + 0.1 * i);
  return g;
}

// Largest error over the gaps of a column 40 r0 deep without cut-off, against T(h) - T(h + 40).
double worst_quadrature_error(double H, int n) {
  const InteractionLaw law = law_with(1.0);
  const TestHalfSpace plane(Vec3(0, 0, 1));
  double worst = 0;
  for (double h : gaps())
    worst = std::max(worst, std::abs(column(law, plane, h, H, 40, n) - (traction(h) - traction(h + 40))));
  return worst / T_max;
}

}  // namespace

TEST_CASE("bodyforce convergence: a column of cells reaches E4 to 1e-3 and 1e-4 T_max at the measured rules", "[bodyforce][convergence]") {
  // Gauss-Legendre on the first cell's pole r = 0 (zeta_p = -(1 + 2h/H)): the rule needed depends
  // on h/H, so halving the cells' depth saves about two points per direction. The sharp statement:
  // each rule meets its target and the rule below it does not (so the table in
  // bench/results/bodyforce_convergence.md is the least rule, not a safe one).
  struct Rule {
    double H;
    int n;
    double target;
  };
  // Measured worst errors / T_max over h in [0.8, 3] (bench_bodyforce_column, steps of 0.05 r0):
  // H = 0.25: n = 2..4: 4.7e-3, 1.7e-4, 4.0e-6;  H = 0.5: n = 3..5: 3.8e-3, 2.8e-4, 1.6e-5;
  // H = 1: n = 5..7: 1.1e-3, 1.4e-4, 1.5e-5;     H = 2: n = 7..9: 1.3e-3, 3.0e-4, 6.1e-5.
  // The worst gap is the nearest, 0.8 r0, in both sweeps, so the margins are the quadrature's own.
  const Rule rule = GENERATE(Rule{0.25, 3, 1e-3}, Rule{0.25, 4, 1e-4}, Rule{0.5, 4, 1e-3}, Rule{0.5, 5, 1e-4},
                             Rule{1.0, 6, 1e-3}, Rule{1.0, 7, 1e-4}, Rule{2.0, 8, 1e-3}, Rule{2.0, 9, 1e-4});
  CAPTURE(rule.H, rule.n, rule.target);
  CHECK(worst_quadrature_error(rule.H, rule.n) < rule.target);
  CHECK(worst_quadrature_error(rule.H, rule.n - 1) > rule.target);
}

TEST_CASE("bodyforce convergence: the cut-off misses the column's tail, between T(c) and T(0.9 c)", "[bodyforce][convergence]") {
  // The scenes' law (taper over the last tenth): s = 1 up to 0.9 c, so the column carries
  // T(h) - m with m = int_{0.9c}^{c} B (1 - s) dz + T(c), and B < 0 there: m lies between T(c)
  // (no taper) and T(0.9 c) (taper dropping at once), the same for every gap inside the cut. The
  // column's quadrature (H = 0.25, n = 8: < 1e-7 T_max, measured above) is far below both ends.
  const TestHalfSpace plane(Vec3(0, 0, 1));
  for (double c : {8.0, 20.0, 40.0}) {
    const InteractionLaw law = scene_law(1.0, c);
    for (double h : {0.8, 1.5, 3.0}) {
      CAPTURE(c, h);
      const double missing = traction(h) - column(law, plane, h, 0.25, c, 8);
      CHECK(missing < traction(c));  // both negative: the column lacks attraction
      CHECK(missing > traction(0.9 * c));
    }
  }
  // Hence the cut-off for a target: |T(0.9 c)| < 1e-3 T_max from c = 9.8, < 1e-4 T_max from c = 21.
  CHECK(std::abs(traction(0.9 * 9.8)) < 1e-3 * T_max);
  CHECK(std::abs(traction(0.9 * 21)) < 1e-4 * T_max);
}

TEST_CASE("bodyforce convergence: a layer of cells over a flat deformable block carries the rigid flat's E4", "[bodyforce][convergence]") {
  // The block's surface is a flat quad mesh (4 x 4 elements of 2 r0); a layer of 2 x 2 cells of
  // the body, lateral offsets across the block's element edges, and its column beneath: every
  // projection lands on the flat with n_p = e_z, r = z, so the layer carries 4 T(h)-columns. Same
  // rule as the rigid half-space (H = 0.5, n = 5: < 1e-4 T_max, above); the check is against the
  // closed form, to that target.
  std::vector<double> coords;
  std::vector<int> conn, ids;
  for (int j = 0; j <= 4; ++j)
    for (int i = 0; i <= 4; ++i) {
      coords.insert(coords.end(), {-3.0 + 2.0 * i, -3.0 + 2.0 * j, 0.0});
      ids.push_back(static_cast<int>(ids.size()));
    }
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) conn.insert(conn.end(), {5 * j + i, 5 * j + i + 1, 5 * j + i + 6, 5 * j + i + 5});
  const NeighbourSurface block(SurfaceKind::quad3d, coords, conn, ids);
  const InteractionLaw law = scene_law(1.0, 20.0);
  for (double h : {0.8, 1.2, 2.0, 3.0}) {
    CAPTURE(h);
    double f = 0;
    for (double z = h; z < h + 20; z += 0.5)
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j)
          f += body_contact<HexCell>(box(z, z + 0.5, -1.3 + i, -0.6 + j), law, block, 5, Linearise::no).total_force(2);
    // 1e-4 T_max of quadrature plus the cut-off's |T(18)| = 1.15e-4 T_max (previous case).
    CHECK(std::abs(f / 4 - traction(h)) < (1e-4 + 1.2e-4) * T_max);
    CHECK(f / 4 - traction(h) > 0);  // and the cut-off's share is a lack of attraction (-m > 0)
  }
}

TEST_CASE("bodyforce convergence: under a tilted neighbour BF carries T(h) per area, SF T(h) cos^2(theta)", "[bodyforce][convergence]") {
  // The model difference of SF on a curved neighbour. A vertical column of body k carries along
  // the body's normal e_z: int B(r) n_p . e_z dz = int B dr = T(h_top) - T(h_bottom), since
  // n_p = grad r, whatever the neighbour's shape; SF carries T(h) n_p . e_z cos(alpha) da with
  // cos(alpha) = |n_p . e_z| = cos(theta): it lacks T sin^2(theta), theta the tilt between the
  // body's normal and the neighbour's. A thin column (0.1 x 0.1 r0) of a flat body at the radius
  // x0 under a rigid sphere of radius 50 r0 (gap 0.8 r0 on the axis): the references are the
  // closed forms averaged over the column's top (and bottom) by a 100 x 100 midpoint rule.
  const double R = 50, h0 = 0.8, a = 0.1, depth = 40, H = 0.5;
  const double x0 = GENERATE(0.0, 5.0, 10.0);
  CAPTURE(x0);
  TestSphere sphere(R);
  sphere.position = Vec3(0, 0, R + h0);
  const InteractionLaw law = law_with(1.0);
  auto gap = [&](double x, double y, double z) { return (Vec3(x, y, z) - sphere.position).norm() - R; };
  double bf_ref = 0, sf_ref = 0;
  const int m = 100;
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < m; ++j) {
      const double x = x0 - a / 2 + a * (i + 0.5) / m, y = -a / 2 + a * (j + 0.5) / m, w = a * a / (m * m);
      const double nz = (sphere.position.z() - 0) / (gap(x, y, 0) + R);  // |n_p . e_z| at the top face
      bf_ref += w * (traction(gap(x, y, 0)) - traction(gap(x, y, -depth)));
      sf_ref += w * traction(gap(x, y, 0)) * nz * nz;
    }
  double bf = 0;
  for (double z = -depth; z < -1e-12; z += H)
    bf -= body_contact<HexCell>(box(z, z + H, x0 - a / 2, -a / 2, a), law, sphere, 8, Linearise::no).total_force(2);
  QuadFace::Nodes face;  // the column's top, outward normal +z (towards the sphere)
  face.col(0) << x0 - a / 2, -a / 2, 0;
  face.col(1) << x0 + a / 2, -a / 2, 0;
  face.col(2) << x0 + a / 2, a / 2, 0;
  face.col(3) << x0 - a / 2, a / 2, 0;
  const double sf = -face_contact<QuadFace>(face, law, sphere, 8, Linearise::no).total_force(2);
  const double theta = std::atan2(x0, R + h0);
  CAPTURE(bf, bf_ref, sf, sf_ref, theta);
  // Each against its own closed form: the depth quadrature (first cell H = 0.5 at h >= 0.8, n = 8:
  // 1e-9 T_max, above) and the midpoint rule's (a/m)^2 T''/24 ~ 1e-8 relative; 1e-6 leaves margin.
  CHECK(bf == Approx(bf_ref).epsilon(1e-6));
  CHECK(sf == Approx(sf_ref).epsilon(1e-6));
  // And the difference is the tilt's: SF / BF = cos^2(theta) up to its variation over the column
  // (|d cos^2/dx| a / 2 ~ 1e-4 at x0 = 10, averaging to second order) and T(h_bottom) / T(h_top) < 2e-4
  // (measured 1e-5, 2e-5, 8e-5 at x0 = 0, 5, 10).
  CHECK(sf / bf == Approx(std::pow(std::cos(theta), 2)).epsilon(3e-4));
  if (x0 == 10.0) CHECK(1 - sf / bf > 0.03);  // sin^2(theta) = 3.7 %: a real difference, not roundoff
}
