// Neighbour surface projection (surface.hpp): derivatives against central finite differences,
// continuity across element boundaries, global minimality, the box tree search against brute force.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

#include "cgc/element/surface.hpp"

using namespace cgc;
using namespace cgc::model;
using namespace cgc::element;

namespace {

// Quads on an nx x ny grid over [x0, x1] x [y0, y1], height z(x, y), outward normal +z (nodes
// counterclockwise seen from above). Global ids are offset so that they differ from indices.
NeighbourSurface quad_patch(int nx, int ny, double x0, double x1, double y0, double y1,
                            const std::function<double(double, double)>& z) {
  std::vector<double> coords;
  std::vector<int> conn, ids;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = x0 + (x1 - x0) * i / nx, y = y0 + (y1 - y0) * j / ny;
      coords.insert(coords.end(), {x, y, z(x, y)});
      ids.push_back(1000 + 7 * static_cast<int>(ids.size()));
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int n0 = j * (nx + 1) + i;
      conn.insert(conn.end(), {n0, n0 + 1, n0 + nx + 2, n0 + nx + 1});
    }
  return NeighbourSurface(SurfaceKind::quad3d, coords, conn, ids);
}

// A polyline in (r, z) walked towards smaller r, so the body lies below it (outward normal ~ +z).
NeighbourSurface polyline(const std::vector<double>& r, const std::vector<double>& z) {
  std::vector<double> coords;
  std::vector<int> conn, ids;
  for (std::size_t i = r.size(); i-- > 0;) {
    coords.insert(coords.end(), {r[i], z[i]});
    ids.push_back(500 + 3 * static_cast<int>(ids.size()));
  }
  for (int i = 0; i + 1 < static_cast<int>(r.size()); ++i) conn.insert(conn.end(), {i, i + 1});
  return NeighbourSurface(SurfaceKind::axisymmetric, coords, conn, ids);
}

// Six segments of 0.5 in r from r_first, at random heights in [-0.25, 0.25].
NeighbourSurface bent_line(std::mt19937& rng, double r_first) {
  std::uniform_real_distribution<double> bend(-0.25, 0.25);
  std::vector<double> r, z;
  for (int i = 0; i <= 6; ++i) {
    r.push_back(r_first + 0.5 * i);
    z.push_back(bend(rng));
  }
  return polyline(r, z);
}

// A roof with a peak node at the centre, ridges along both axes (shared convex edges) and random
// node heights on top, so the bilinear quads are curved and non-planar.
NeighbourSurface curved_roof(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.08, 0.08);
  std::vector<double> bump(9);
  for (double& b : bump) b = u(rng);
  return quad_patch(2, 2, -1, 1, -1, 1, [bump](double x, double y) {
    const int i = static_cast<int>(std::lround(x + 1)), j = static_cast<int>(std::lround(y + 1));
    return -0.35 * (std::abs(x) + std::abs(y)) + bump[3 * j + i];
  });
}

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

// Relative error of an analytic derivative against its FD estimate, scaled by the larger of the two
// and by 1 (the derivatives of r and n_p are O(1) or O(1/length) with lengths O(1) here, so a
// vanishing block is compared in absolute terms).
double rel_error(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& fd) {
  return max_abs(analytic - fd) / std::max({max_abs(analytic), max_abs(fd), 1.0});
}

// Central FD step: truncation ~ h^2 |f'''| ~ 1e-12 and roundoff ~ eps |f| / h ~ 1e-10 for the O(1)
// lengths of these surfaces, so 1e-7 bounds both with margin.
constexpr double fd_h = 1e-6;
constexpr double fd_tol = 1e-7;

struct FdResult {
  bool stable = true;  // the perturbed projections stayed on the same element and feature
  double err_dx = 0, err_dy = 0;
};

// FD of r and n_p in x and in the nodes of the holding element (by moving the global node).
FdResult fd_check(NeighbourSurface& s, const Vec3& x, const SurfaceProjection& p, double fd_h = ::fd_h) {
  FdResult out;
  const int dpn = s.dofs_per_node();
  const int comps[3] = {0, dpn == 2 ? 2 : 1, 2};  // x components to vary (axisymmetric: r and z)
  auto same = [&](const SurfaceProjection& q) { return q.element == p.element && q.feature == p.feature; };
  Eigen::MatrixXd num(4, 3), ana(4, 3);
  ana.setZero();
  num.setZero();
  for (int k = 0; k < (dpn == 2 ? 2 : 3); ++k) {
    const int c = comps[k];
    Vec3 xp = x, xm = x;
    xp(c) += fd_h;
    xm(c) -= fd_h;
    const SurfaceProjection a = s.project(xp), b = s.project(xm);
    out.stable = out.stable && same(a) && same(b);
    num(0, k) = (a.closest.r - b.closest.r) / (2 * fd_h);
    num.block(1, k, 3, 1) = (a.closest.n_p - b.closest.n_p) / (2 * fd_h);
    ana(0, k) = p.closest.dr_dx(c);
    ana.block(1, k, 3, 1) = p.closest.dn_dx.col(c);
  }
  out.err_dx = rel_error(ana, num);
  // Node ids are 1000 + 7 i (quads) or 500 + 3 i (polyline): recover the local node index. A
  // segment's stencil may name a node twice (at a surface's end): moving it moves both slots, so
  // the analytic columns are summed per node before the comparison.
  const std::vector<double> base = s.coordinates();
  std::vector<int> nodes;
  for (int a = 0; a < p.n_dofs / dpn; ++a) {
    const int node = dpn == 3 ? (p.node_ids[a] - 1000) / 7 : (p.node_ids[a] - 500) / 3;
    if (std::find(nodes.begin(), nodes.end(), node) == nodes.end()) nodes.push_back(node);
  }
  const int nu = static_cast<int>(nodes.size());
  Eigen::MatrixXd numy(4, dpn * nu), anay = Eigen::MatrixXd::Zero(4, dpn * nu);
  for (int a = 0; a < p.n_dofs / dpn; ++a) {
    const int node = dpn == 3 ? (p.node_ids[a] - 1000) / 7 : (p.node_ids[a] - 500) / 3;
    const int k = static_cast<int>(std::find(nodes.begin(), nodes.end(), node) - nodes.begin());
    anay.block(0, dpn * k, 1, dpn) += p.dr_dy.segment(dpn * a, dpn);
    anay.block(1, dpn * k, 3, dpn) += p.dn_dy.middleCols(dpn * a, dpn);
  }
  for (int k = 0; k < nu; ++k) {
    const int node = nodes[k];
    for (int c = 0; c < dpn; ++c) {
      std::vector<double> cp = base, cm = base;
      cp[dpn * node + c] += fd_h;
      cm[dpn * node + c] -= fd_h;
      s.update(cp);
      const SurfaceProjection qa = s.project(x);
      s.update(cm);
      const SurfaceProjection qb = s.project(x);
      out.stable = out.stable && same(qa) && same(qb);
      numy(0, dpn * k + c) = (qa.closest.r - qb.closest.r) / (2 * fd_h);
      numy.block(1, dpn * k + c, 3, 1) = (qa.closest.n_p - qb.closest.n_p) / (2 * fd_h);
    }
  }
  s.update(base);
  out.err_dy = rel_error(anay, numy);
  return out;
}

}  // namespace

TEST_CASE("quad surface: projection derivatives match central FD on a curved roof", "[surface]") {
  const unsigned seed = GENERATE(1u, 2u, 3u);
  CAPTURE(seed);
  std::mt19937 rng(seed);
  NeighbourSurface s = curved_roof(rng);
  std::uniform_real_distribution<double> ux(-1.6, 1.6), uz(-0.9, 0.6);
  int count[3] = {0, 0, 0}, unstable = 0, negative = 0;
  double worst_dx = 0, worst_dy = 0;
  for (int q = 0; q < 150; ++q) {
    const Vec3 x(ux(rng), ux(rng), uz(rng));
    const SurfaceProjection p = s.project(x);
    if (std::abs(p.closest.r) < 0.05) continue;  // n_p at an edge varies like 1/r: keep FD accurate
    const FdResult fd = fd_check(s, x, p);
    if (!fd.stable) {
      ++unstable;
      continue;
    }
    CAPTURE(x.transpose(), static_cast<int>(p.feature), p.element, p.closest.r);
    CHECK(fd.err_dx < fd_tol);
    CHECK(fd.err_dy < fd_tol);
    worst_dx = std::max(worst_dx, fd.err_dx);
    worst_dy = std::max(worst_dy, fd.err_dy);
    ++count[static_cast<int>(p.feature)];
    negative += p.closest.r < 0;
  }
  CAPTURE(worst_dx, worst_dy);  // measured: below 3e-10 for seeds 1-3
  // The sample must exercise every case: interior, edge and node projections, inside points.
  CHECK(count[0] >= 20);
  CHECK(count[1] >= 10);
  CHECK(count[2] >= 5);
  CHECK(negative >= 5);
  CHECK(unstable <= 3);  // a perturbation changing feature needs x within ~1e-6 of a region boundary
}

TEST_CASE("axisymmetric surface: projection derivatives match central FD on a bent polyline", "[surface]") {
  const unsigned seed = GENERATE(4u, 5u, 6u);
  CAPTURE(seed);
  std::mt19937 rng(seed);
  NeighbourSurface s = bent_line(rng, 0.4);
  std::uniform_real_distribution<double> ur(0.0, 4.0), uz(-0.8, 0.8);
  int count[3] = {0, 0, 0}, unstable = 0, negative = 0;
  double worst_dx = 0, worst_dy = 0;
  for (int q = 0; q < 150; ++q) {
    const Vec3 x(ur(rng), 0.0, uz(rng));
    const SurfaceProjection p = s.project(x);
    if (std::abs(p.closest.r) < 0.05) continue;  // as above: n_p at a node varies like 1/r
    const FdResult fd = fd_check(s, x, p);
    if (!fd.stable) {
      ++unstable;
      continue;
    }
    CAPTURE(x.transpose(), static_cast<int>(p.feature), p.element, p.closest.r);
    CHECK(fd.err_dx < fd_tol);
    CHECK(fd.err_dy < fd_tol);
    CHECK(p.closest.n_p(1) == 0.0);  // stays in the meridian plane
    worst_dx = std::max(worst_dx, fd.err_dx);
    worst_dy = std::max(worst_dy, fd.err_dy);
    ++count[static_cast<int>(p.feature)];
    negative += p.closest.r < 0;
  }
  CAPTURE(worst_dx, worst_dy);  // measured: below 2e-10 for seeds 4-6
  CHECK(count[0] >= 40);
  CHECK(count[2] >= 5);
  CHECK(count[1] == 0);  // segments have no edges
  CHECK(negative >= 20);
  CHECK(unstable <= 3);
}

TEST_CASE("quad surface: the projection is the global minimum of the distance", "[surface]") {
  std::mt19937 rng(11);
  const NeighbourSurface s = curved_roof(rng);
  const std::vector<double>& c = s.coordinates();
  // Dense sampling of every bilinear patch: spacing 2/200 in xi, element size ~1, so the sampled
  // minimum exceeds the true one by at most ~ (0.01)^2 / (2 r) < 1e-3 for r > 0.05.
  const int m = 200;
  std::vector<Vec3> samples;
  for (int e = 0; e < 4; ++e) {
    const int i0 = e % 2, j0 = e / 2;
    auto node = [&](int i, int j) { const int k = 3 * (j * 3 + i); return Vec3(c[k], c[k + 1], c[k + 2]); };
    const Vec3 y[4] = {node(i0, j0), node(i0 + 1, j0), node(i0 + 1, j0 + 1), node(i0, j0 + 1)};
    for (int a = 0; a <= m; ++a)
      for (int b = 0; b <= m; ++b) {
        const double u = static_cast<double>(a) / m, v = static_cast<double>(b) / m;
        samples.push_back((1 - u) * (1 - v) * y[0] + u * (1 - v) * y[1] + u * v * y[2] + (1 - u) * v * y[3]);
      }
  }
  std::uniform_real_distribution<double> ux(-1.4, 1.4), uz(-0.8, 0.6);
  for (int q = 0; q < 40; ++q) {
    const Vec3 x(ux(rng), ux(rng), uz(rng));
    const SurfaceProjection p = s.project(x);
    double dmin = 1e300;
    for (const Vec3& y : samples) dmin = std::min(dmin, (x - y).norm());
    CAPTURE(x.transpose(), p.closest.r, dmin);
    CHECK(std::abs(p.closest.r) <= dmin + 1e-12);  // no sample is closer (roundoff of a distance)
    if (std::abs(p.closest.r) > 0.05) CHECK(dmin - std::abs(p.closest.r) < 1e-3);  // sampling bound
    CHECK((x - p.x_p).norm() == Approx(std::abs(p.closest.r)).epsilon(1e-12));
  }
}

TEST_CASE("surface: r and n_p are continuous across element boundaries", "[surface]") {
  // r is 1-Lipschitz; n_p changes by at most |dx| (kappa_max + 1/|r|), kappa_max of these
  // patches below 2, so a jump of O(1) anywhere on the path fails the bound 3 |dx| / |r|_min.
  SECTION("3D path over ridges, the peak node and the boundary") {
    std::mt19937 rng(21);
    const NeighbourSurface s = curved_roof(rng);
    const Vec3 a(-1.3, -0.7, 0.25), b(1.3, 0.9, 0.3);
    const int steps = 4000;
    SurfaceProjection prev = s.project(a);
    int element_changes = 0, feature_changes = 0;
    double rmin = 1e300;
    for (int k = 1; k <= steps; ++k) {
      const Vec3 x = a + (b - a) * (static_cast<double>(k) / steps);
      const SurfaceProjection p = s.project(x);
      const double dx = (b - a).norm() / steps;
      rmin = std::min(rmin, std::abs(p.closest.r));
      CAPTURE(k, x.transpose());
      CHECK(std::abs(p.closest.r - prev.closest.r) <= dx * (1 + 1e-9));
      CHECK((p.closest.n_p - prev.closest.n_p).norm() <= 3 * dx / std::abs(p.closest.r));
      element_changes += p.element != prev.element;
      feature_changes += p.feature != prev.feature;
      prev = p;
    }
    CHECK(rmin > 0.1);
    CHECK(element_changes >= 2);
    CHECK(feature_changes >= 4);
  }
  SECTION("axisymmetric path over convex kinks of a polyline") {
    const NeighbourSurface s = polyline({0.0, 1.0, 2.0, 3.0}, {0.0, 0.3, 0.35, 0.1});
    const Vec3 a(0.1, 0, 0.7), b(2.9, 0, 0.6);
    const int steps = 4000;
    SurfaceProjection prev = s.project(a);
    int feature_changes = 0;
    for (int k = 1; k <= steps; ++k) {
      const Vec3 x = a + (b - a) * (static_cast<double>(k) / steps);
      const SurfaceProjection p = s.project(x);
      const double dx = (b - a).norm() / steps;
      CAPTURE(k, x.transpose());
      CHECK(std::abs(p.closest.r - prev.closest.r) <= dx * (1 + 1e-9));
      CHECK((p.closest.n_p - prev.closest.n_p).norm() <= 3 * dx / std::abs(p.closest.r));
      feature_changes += p.feature != prev.feature;
      prev = p;
    }
    CHECK(feature_changes >= 4);  // through the node regions of the kinks at r = 1 and r = 2
  }
}

TEST_CASE("surface: at a concave kink n_p jumps by the kink angle on the bisector", "[surface]") {
  // Not an element-boundary effect but the medial axis of the closest-point map: above a valley
  // the closest point jumps from one flank to the other. The jump is the angle between the
  // flank normals, O(h / R) for a mesh of a smooth surface.
  const NeighbourSurface s = polyline({0.0, 1.0, 2.0}, {0.2, 0.0, 0.2});
  const SurfaceProjection left = s.project(Vec3(1.0 - 1e-9, 0, 0.5));
  const SurfaceProjection right = s.project(Vec3(1.0 + 1e-9, 0, 0.5));
  const double angle = 2 * std::atan(0.2);
  CHECK(std::acos(left.closest.n_p.dot(right.closest.n_p)) == Approx(angle).epsilon(1e-6));
  CHECK(left.closest.r == Approx(right.closest.r).margin(1e-8));  // r itself stays continuous
}

namespace {

struct FieldSweep {
  int along = 0, unstable = 0, negative = 0;
};

// 150 random points over the surface (r in [0, 3.4], z in [-0.6, 0.6]): each that projects along
// the field, not within 0.05 of it, has its r, n_p and s derivatives checked against central
// differences of the given step, and x - x_p along n_p (the defining condition).
FieldSweep check_field_derivatives(NeighbourSurface& s, std::mt19937& rng, double step) {
  std::uniform_real_distribution<double> ur(0.0, 3.4), uz(-0.6, 0.6);
  FieldSweep out;
  for (int q = 0; q < 150; ++q) {
    const Vec3 x(ur(rng), 0.0, uz(rng));
    const SurfaceProjection p = s.project(x);
    if (!p.along_field || std::abs(p.closest.r) < 0.05) continue;
    const FdResult fd = fd_check(s, x, p, step);
    if (!fd.stable) {
      ++out.unstable;
      continue;
    }
    // ds/dx by FD (s is what J_l is interpolated with).
    Eigen::Vector2d ds_num;
    for (int k = 0; k < 2; ++k) {
      Vec3 xp = x, xm = x;
      xp(2 * k) += step;
      xm(2 * k) -= step;
      ds_num(k) = (s.project(xp).s - s.project(xm).s) / (2 * step);
    }
    const double err_ds = (Eigen::Vector2d(p.ds_dx(0), p.ds_dx(2)) - ds_num).cwiseAbs().maxCoeff() /
                          std::max(1.0, ds_num.cwiseAbs().maxCoeff());
    CAPTURE(x.transpose(), p.element, p.s, p.closest.r);
    CHECK(fd.err_dx < fd_tol);
    CHECK(fd.err_dy < fd_tol);
    CHECK(err_ds < fd_tol);
    CHECK(p.closest.n_p(1) == 0.0);
    CHECK(std::abs(p.closest.n_p.norm() - 1) < 1e-14);
    const Vec3 v = x - p.x_p;  // to the root finder's roundoff
    CHECK(std::abs(v(0) * p.closest.n_p(2) - v(2) * p.closest.n_p(0)) < 1e-13);
    ++out.along;
    out.negative += p.closest.r < 0;
  }
  return out;
}

}  // namespace

TEST_CASE("normal field: projection derivatives match central FD on a bent polyline", "[surface][normal_field]") {
  const unsigned seed = GENERATE(4u, 5u, 6u);
  CAPTURE(seed);
  std::mt19937 rng(seed);
  NeighbourSurface s = bent_line(rng, 0.0);  // from the axis: its node's normal is the mirrored surface's
  s.set_projection(NeighbourProjection::normal_field);
  const FieldSweep sweep = check_field_derivatives(s, rng, fd_h);
  CHECK(sweep.along >= 60);
  CHECK(sweep.negative >= 20);
  CHECK(sweep.unstable <= 3);  // x within ~1e-6 of a node's normal ray
}

TEST_CASE("normal field: r, n_p and J_l are continuous across a concave node, where the closest point's n_p jumps",
          "[surface][normal_field]") {
  // The valley of the kink test above, with a cell under each segment of different dilatation.
  // Its middle node's normal is vertical (the chord of its neighbours is level): x on either side
  // of that ray projects to either segment, at the same point.
  const std::vector<double> coords = {2, 0.2, 1, 0, 0, 0.2, 2, -1, 1, -1, 0, -1};
  NeighbourSurface s(SurfaceKind::axisymmetric, coords, {0, 1, 1, 2}, {10, 11, 12, 13, 14, 15});
  s.set_cells({4, 3, 0, 1, 5, 4, 1, 2}, {0.8 * pi * 3 * 1.1, 1.1 * pi * 1 * 1.1});
  const SurfaceProjection closest_l = s.project(Vec3(1.0 - 1e-9, 0, 0.5));
  const SurfaceProjection closest_r = s.project(Vec3(1.0 + 1e-9, 0, 0.5));
  CHECK(closest_l.closest.n_p.dot(closest_r.closest.n_p) < std::cos(0.3));  // the jump: 2 atan(0.2)
  s.set_projection(NeighbourProjection::normal_field);
  const SurfaceProjection left = s.project(Vec3(1.0 - 1e-9, 0, 0.5));
  const SurfaceProjection right = s.project(Vec3(1.0 + 1e-9, 0, 0.5));
  REQUIRE(left.along_field);
  REQUIRE(right.along_field);
  CHECK(left.element != right.element);
  // Differences O(1e-9) (the offset times the O(1) derivatives).
  CHECK((left.closest.n_p - right.closest.n_p).norm() < 1e-8);
  CHECK(std::abs(left.closest.r - right.closest.r) < 1e-8);
  CHECK((left.x_p - right.x_p).norm() < 1e-8);
  CHECK(left.closest.n_p.isApprox(Vec3(0, 0, 1), 1e-8));
  CHECK(left.closest.r == Approx(0.5).margin(1e-8));
  const double J_l = s.density_at(left).J, J_r = s.density_at(right).J;
  CHECK(s.dilatation(left.element) != Approx(s.dilatation(right.element)).epsilon(0.01));  // the cells differ
  CHECK(J_l == Approx(J_r).margin(1e-8));
  CHECK(J_l == Approx(0.5 * (s.dilatation(0) + s.dilatation(1))).epsilon(1e-8));  // the node's value
}

TEST_CASE("normal field: a straight surface gives the closest point and the axis node has the normal along z",
          "[surface][normal_field]") {
  NeighbourSurface line = polyline({0.2, 0.7, 1.5, 2.0}, {0.1, 0.1 + 0.25, 0.1 + 0.65, 0.1 + 0.9});
  NeighbourSurface field = line;
  field.set_projection(NeighbourProjection::normal_field);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> ur(0.3, 1.7), uz(-0.5, 1.5);
  for (int q = 0; q < 20; ++q) {
    const Vec3 x(ur(rng), 0, uz(rng));
    const SurfaceProjection a = line.project(x), b = field.project(x);
    if (a.feature != Feature::face) continue;
    CHECK(b.along_field);
    CHECK(b.closest.r == Approx(a.closest.r).margin(1e-12));
    CHECK((b.closest.n_p - a.closest.n_p).norm() < 1e-12);
  }
  // On the axis above a surface's node there: the mirrored surface's normal, +z, at that node.
  NeighbourSurface cone = polyline({0.0, 0.7, 1.5}, {0.1, 0.45, 0.85});
  cone.set_projection(NeighbourProjection::normal_field);
  const SurfaceProjection axis = cone.project(Vec3(0, 0, 0.6));
  CHECK(axis.along_field);
  CHECK(axis.closest.n_p.isApprox(Vec3(0, 0, 1), 1e-12));
  CHECK(axis.closest.r == Approx(0.5).margin(1e-12));
  CHECK_THROWS_AS(quad_patch(1, 1, 0, 1, 0, 1, [](double, double) { return 0.0; })
                      .set_projection(NeighbourProjection::normal_field),
                  std::invalid_argument);
}

TEST_CASE("surface: the box tree search equals brute force, bounded search honours its limit", "[surface]") {
  std::mt19937 rng(31);
  SECTION("wavy quad surface, 40 x 40 elements") {
    const NeighbourSurface s = quad_patch(40, 40, 0, 10, 0, 10, [](double x, double y) {
      return 0.8 * std::sin(0.9 * x) * std::cos(0.7 * y);
    });
    std::uniform_real_distribution<double> ux(-2, 12), uz(-3, 3);
    for (int q = 0; q < 3000; ++q) {
      const Vec3 x(ux(rng), ux(rng), uz(rng));
      const SurfaceProjection p = s.project(x), b = s.project_brute_force(x);
      CAPTURE(x.transpose());
      // The same minimum; ties (shared edges) may pick another element with the same point.
      CHECK(p.closest.r == Approx(b.closest.r).margin(1e-12));
      CHECK((p.x_p - b.x_p).norm() < 1e-9);
      const int hint = static_cast<int>(rng() % 1600);  // any hint, near or far, changes nothing
      CHECK(s.project(x, hint).closest.r == Approx(b.closest.r).margin(1e-12));
      const double limit = 0.5;
      const auto bounded = s.project_within(x, limit);
      CHECK(bounded.has_value() == (std::abs(b.closest.r) <= limit));
      if (bounded) CHECK(bounded->closest.r == Approx(b.closest.r).margin(1e-12));
    }
    std::uniform_real_distribution<double> far(-30, 40);
    for (int q = 0; q < 500; ++q) {  // far from the patch, above, below and beside it
      const Vec3 x(far(rng), far(rng), far(rng));
      CAPTURE(x.transpose());
      CHECK(s.project(x).closest.r == Approx(s.project_brute_force(x).closest.r).margin(1e-12));
    }
  }
  SECTION("axisymmetric arc, 500 segments") {
    std::vector<double> r, z;
    for (int i = 0; i <= 500; ++i) {
      const double t = 3.0 * i / 500;  // a quarter-circle-like arc of radius 5
      r.push_back(5 * std::sin(t / 3 * 1.5));
      z.push_back(5 - 5 * std::cos(t / 3 * 1.5));
    }
    const NeighbourSurface s = polyline(r, z);
    std::uniform_real_distribution<double> ur(0, 6), uz(-1, 6);
    for (int q = 0; q < 3000; ++q) {
      const Vec3 x(ur(rng), 0, uz(rng));
      const SurfaceProjection p = s.project(x), b = s.project_brute_force(x);
      CAPTURE(x.transpose());
      CHECK(p.closest.r == Approx(b.closest.r).margin(1e-12));
      const auto bounded = s.project_within(x, 0.3);
      CHECK(bounded.has_value() == (std::abs(b.closest.r) <= 0.3));
    }
  }
  SECTION("graded arc, points up to 100 away, before and after a deformation") {
    // The sphere scene's surfaces: segments growing by 1.1 from the axis, queried from the far
    // side of the scene too; then moved (the tree keeps its shape, only its boxes are refitted).
    std::vector<double> r{0}, z{0};
    for (double h = 0.25; r.back() < 60; h *= 1.1) {
      r.push_back(r.back() + h);
      z.push_back(0.01 * r.back() * r.back());
    }
    NeighbourSurface s = polyline(r, z);
    std::uniform_real_distribution<double> ur(0, 100), uz(-20, 100), shear(-0.3, 0.3);
    for (int pass = 0; pass < 2; ++pass) {
      for (int q = 0; q < 2000; ++q) {
        const Vec3 x(ur(rng), 0, uz(rng));
        const SurfaceProjection p = s.project(x, static_cast<int>(rng() % s.n_elements())), b = s.project_brute_force(x);
        CAPTURE(pass, x.transpose());
        CHECK(p.closest.r == Approx(b.closest.r).margin(1e-12));
        const auto bounded = s.project_within(x, 5.0);
        CHECK(bounded.has_value() == (std::abs(b.closest.r) <= 5.0));
      }
      std::vector<double> moved = s.coordinates();  // a smooth large motion: a wave and a shift
      for (std::size_t i = 0; i < moved.size(); i += 2) {
        moved[i] *= 1.2;
        moved[i + 1] += 3 * std::sin(0.1 * moved[i]) + shear(rng) * 1e-3;
      }
      s.update(moved);
    }
  }
}

TEST_CASE("surface: flat patch gives the height and the plane normal", "[surface]") {
  const NeighbourSurface s = quad_patch(3, 2, 0, 3, 0, 2, [](double, double) { return 1.0; });
  const SurfaceProjection p = s.project(Vec3(1.3, 0.7, 1.8));
  CHECK(p.feature == Feature::face);
  CHECK(p.closest.r == Approx(0.8).epsilon(1e-14));
  CHECK((p.closest.n_p - Vec3(0, 0, 1)).norm() < 1e-14);
  CHECK(p.closest.dn_dx.norm() < 1e-14);
  const SurfaceProjection q = s.project(Vec3(1.3, 0.7, 0.4));  // below: inside the body
  CHECK(q.closest.r == Approx(-0.6).epsilon(1e-14));
}

TEST_CASE("surface: invalid input is rejected", "[surface]") {
  CHECK_THROWS_AS(NeighbourSurface(SurfaceKind::quad3d, {0, 0, 0, 1, 0}, {0, 1, 1, 0}, {0, 1}),
                  std::invalid_argument);
  CHECK_THROWS_AS(NeighbourSurface(SurfaceKind::axisymmetric, {0, 0, 1, 0}, {0, 2}, {0, 1}),
                  std::invalid_argument);
  CHECK_THROWS_AS(NeighbourSurface(SurfaceKind::axisymmetric, {0, 0, 1, 0}, {0, 1}, {0}),
                  std::invalid_argument);
  CHECK_THROWS_AS(NeighbourSurface(SurfaceKind::axisymmetric, {1, 0, 1, 0}, {0, 1}, {0, 1}),
                  std::invalid_argument);  // a segment of zero length
  NeighbourSurface s(SurfaceKind::axisymmetric, {0, 0, 1, 0}, {0, 1}, {0, 1});
  CHECK_THROWS_AS(s.update({0, 0, 1}), std::invalid_argument);
}

TEST_CASE("surface: the cells under the elements follow update(); inconsistent cells are refused", "[surface][densities]") {
  // One ring cell [1, 2] x [-1, 0] under the segment from r = 2 to r = 1 at z = 0; its reference
  // volume that of the cell now. Moved to lambda times itself, J = lambda^3 (dilatation.hpp's
  // closed form); without cells J = 1.
  const std::vector<double> coords = {2, 0, 1, 0, 1, -1, 2, -1};
  NeighbourSurface s(SurfaceKind::axisymmetric, coords, {0, 1}, {10, 11, 12, 13});
  CHECK(!s.has_cells());
  CHECK(s.dilatation(0) == 1.0);
  const double V = pi * (4 - 1) * 1;
  s.set_cells({2, 3, 0, 1}, {V});
  REQUIRE(s.has_cells());
  CHECK(s.dilatation(0) == Approx(1).epsilon(1e-14));
  CHECK(s.cell(0).node_ids == std::array<int, 9>{12, 13, 10, 11, 0, 0, 0, 0, 0});
  const double lambda = 1.1;
  std::vector<double> moved = coords;
  for (double& c : moved) c *= lambda;
  s.update(moved);
  CHECK(s.dilatation(0) == Approx(std::pow(lambda, 3)).epsilon(1e-14));
  CHECK_THROWS_AS(s.set_cells({2, 3, 0}, {V}), std::invalid_argument);        // 3 nodes for a quadrilateral
  CHECK_THROWS_AS(s.set_cells({2, 3, 0, 4}, {V}), std::invalid_argument);     // no node 4
  CHECK_THROWS_AS(s.set_cells({2, 3, 0, 1}, {0.0}), std::invalid_argument);   // no volume
  CHECK_THROWS_AS(s.set_cells({2, 3, 0, 1}, {V, V}), std::invalid_argument);  // one cell per element
}

namespace {

// A surface of order 2: curved 3-node segments through the points (r[i], z[i]) with middles at
// mid_r[i], mid_z[i], walked from the last point to the first (as polyline's); ids 500 + 3 i.
NeighbourSurface quadratic_line(const std::vector<double>& r, const std::vector<double>& z,
                                const std::vector<double>& mid_r, const std::vector<double>& mid_z) {
  std::vector<double> coords;
  std::vector<int> conn, ids;
  const int n = static_cast<int>(r.size());
  for (int i = n; i-- > 0;) coords.insert(coords.end(), {r[i], z[i]});  // node k = point n - 1 - k
  for (int i = 0; i + 1 < n; ++i) coords.insert(coords.end(), {mid_r[i], mid_z[i]});
  for (int k = 0; k < static_cast<int>(coords.size()) / 2; ++k) ids.push_back(500 + 3 * k);
  for (int i = 0; i + 1 < n; ++i)  // from point i + 1 (node n - 2 - i) to point i (node n - 1 - i)
    conn.insert(conn.end(), {n - 2 - i, n - 1 - i, n + i});
  return NeighbourSurface(SurfaceKind::axisymmetric, coords, conn, ids, 2);
}

// Six curved segments of 0.5 in r from r_first, ends and middles at random heights.
NeighbourSurface bent_curve(std::mt19937& rng, double r_first) {
  std::uniform_real_distribution<double> bend(-0.25, 0.25), off(-0.06, 0.06);
  std::vector<double> r, z, mr, mz;
  for (int i = 0; i <= 6; ++i) {
    r.push_back(r_first + 0.5 * i);
    z.push_back(bend(rng));
  }
  for (int i = 0; i < 6; ++i) {
    mr.push_back(0.5 * (r[i] + r[i + 1]) + 0.5 * off(rng));
    mz.push_back(0.5 * (z[i] + z[i + 1]) + off(rng));
  }
  return quadratic_line(r, z, mr, mz);
}

// The arc of the circle of radius rho about (c_r, c_z) from angle phi0 to phi1, in n curved
// segments (nodes on the circle), or in 2 n straight ones through the same nodes; the body inside.
NeighbourSurface arc(double c_r, double c_z, double rho, double phi0, double phi1, int n, int order) {
  std::vector<double> r, z, mr, mz;
  const int points = order == 2 ? n : 2 * n;
  auto on_circle = [&](double t, std::vector<double>& rr, std::vector<double>& zz) {
    const double phi = phi1 + (phi0 - phi1) * t;  // polyline order: walked from the last point back
    rr.push_back(c_r + rho * std::cos(phi));
    zz.push_back(c_z + rho * std::sin(phi));
  };
  for (int i = 0; i <= points; ++i) on_circle(static_cast<double>(i) / points, r, z);
  if (order == 1) return polyline(r, z);
  for (int i = 0; i < n; ++i) on_circle((i + 0.5) / n, mr, mz);
  return quadratic_line(r, z, mr, mz);
}

}  // namespace

TEST_CASE("curved normal field: projection derivatives match central FD on bent 3-node segments",
          "[surface][normal_field]") {
  const unsigned seed = GENERATE(4u, 5u, 6u);
  CAPTURE(seed);
  std::mt19937 rng(seed);
  NeighbourSurface s = bent_curve(rng, 0.0);  // from the axis, as the straight test's
  REQUIRE(s.order() == 2);
  REQUIRE(s.projection() == NeighbourProjection::normal_field);
  // The quadratics' higher derivatives make the FD truncation larger than on straight segments:
  // measured 1.1e-5 at a step of 1e-5 and 1.1e-7 at 1e-6 (h^2), so a step of 2e-7 (truncation
  // ~5e-9, roundoff eps |f| / h ~5e-9) and the same bound.
  const FieldSweep sweep = check_field_derivatives(s, rng, 2e-7);
  CHECK(sweep.along >= 60);
  CHECK(sweep.negative >= 20);
  CHECK(sweep.unstable <= 3);
}

TEST_CASE("curved normal field: the distance to a circle from its 3-node segments, against its chords",
          "[surface][normal_field]") {
  // Points at distance d outside an arc of radius 20 (about the curvature of a deformed contact
  // edge over a few r0), the arc in segments of angle theta: the chords through the same nodes lie
  // up to their sagitta rho (theta/2)^2 / 8 inside the circle; the quadratics interpolate it to
  // O(rho theta^3) in general, O(rho theta^4) here (the middle node halfway along a circle: the
  // error's odd terms cancel).
  const double rho = 20, c_z = -rho;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uphi(1.2, 1.5), ud(0.2, 2.0);
  auto worst = [&](int n, int order) {
    const NeighbourSurface s = arc(0, c_z, rho, 1.0, 1.5707963267948966, n, order);
    double e = 0;
    for (int q = 0; q < 200; ++q) {
      const double phi = uphi(rng), d = ud(rng);
      const Vec3 x((rho + d) * std::cos(phi), 0, c_z + (rho + d) * std::sin(phi));
      e = std::max(e, std::abs(s.project(x).closest.r - d));
    }
    return e;
  };
  const double chords_8 = worst(8, 1), curved_8 = worst(8, 2), curved_16 = worst(16, 2);
  CAPTURE(chords_8, curved_8, curved_16);
  const double theta = (1.5707963267948966 - 1.0) / 8, sagitta = rho * (theta / 2) * (theta / 2) / 8;
  CHECK(chords_8 == Approx(sagitta).epsilon(0.1));  // the chords' error is their sagitta
  CHECK(curved_8 < 1e-3 * chords_8);  // measured 1.0e-6 against 3.2e-3
  CHECK(curved_8 / curved_16 > 12);   // measured 16.0: theta^4
}

TEST_CASE("curved normal field: r and n_p are continuous across the node of two curved segments; closest point refused",
          "[surface][normal_field]") {
  std::mt19937 rng(11);
  NeighbourSurface s = bent_curve(rng, 1.0);
  // Points just either side of the normal ray of the shared end node of segments 2 and 3
  // (counted from the far end): both sides project onto their own segment at the same point.
  const std::vector<double> c = s.coordinates();
  const int node = s.element_nodes(3)[1];  // (segment 3 runs into it, segment 2 out of it)
  REQUIRE(node == s.element_nodes(2)[0]);
  const Vec3 y(c[2 * node], 0, c[2 * node + 1]);
  // The node's normal: the chord from the middle before it to the middle after it, rotated outward.
  const int from = s.element_nodes(3)[2], to = s.element_nodes(2)[2];
  const Vec3 chord(c[2 * to] - c[2 * from], 0, c[2 * to + 1] - c[2 * from + 1]);
  const Vec3 ray = Vec3(chord(2), 0, -chord(0)).normalized(), side(ray(2), 0, -ray(0));
  const SurfaceProjection left = s.project(y + 0.4 * ray + 1e-9 * side), right = s.project(y + 0.4 * ray - 1e-9 * side);
  REQUIRE(left.along_field);
  REQUIRE(right.along_field);
  CHECK(left.element != right.element);
  CHECK((left.closest.n_p - right.closest.n_p).norm() < 1e-7);  // O(1e-9) times O(1) derivatives
  CHECK(std::abs(left.closest.r - right.closest.r) < 1e-7);
  CHECK((left.x_p - right.x_p).norm() < 1e-7);
  CHECK_THROWS_AS(s.set_projection(NeighbourProjection::closest_point), std::invalid_argument);
  CHECK_THROWS_AS(NeighbourSurface(SurfaceKind::quad3d, {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}, {0, 1, 2, 3},
                                   {0, 1, 2, 3}, 2),
                  std::invalid_argument);
}

TEST_CASE("curved normal field: beyond the surface's end the chords' closest point, its derivatives against FD",
          "[surface][normal_field]") {
  std::mt19937 rng(13);
  NeighbourSurface s = bent_curve(rng, 1.0);  // r in [1, 4]
  // Beyond either end: r > 4 meets the first chord (a-m) of the segment there, r < 1 the second
  // (m-b) of the other end's, so both chords' columns are checked.
  std::uniform_real_distribution<double> far(4.3, 5.0), near(0.1, 0.7), uz(-0.6, 0.6);
  int off = 0, unstable = 0;
  for (int q = 0; q < 120; ++q) {
    const Vec3 x(q % 2 ? far(rng) : near(rng), 0.0, uz(rng));
    const SurfaceProjection p = s.project(x);
    if (p.along_field) continue;
    ++off;
    const FdResult fd = fd_check(s, x, p);  // a straight chord: the straight segments' step and bound
    if (!fd.stable) {
      ++unstable;
      continue;
    }
    CAPTURE(x.transpose(), p.element, static_cast<int>(p.feature), p.closest.r);
    CHECK(fd.err_dx < fd_tol);
    CHECK(fd.err_dy < fd_tol);
    CHECK(std::abs(p.closest.r) == Approx((x - p.x_p).norm()).epsilon(1e-12));
  }
  CHECK(off >= 60);
  CHECK(unstable <= 3);
}
