// The contact of the linear theory (linear_contact.hpp, -kinematics small): the pairing along
// the axis against closed forms, forces that depend on the normal displacement jump alone,
// tangents and coupling blocks against central FD, action and reaction between two bodies.
#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "cgc/element/linear_contact.hpp"
#include "interaction_fixtures.hpp"

using namespace cgc;
using namespace cgc::model;
using namespace cgc::element;
using namespace cgc::fixtures;

namespace {

const Vec3 axis_z(0, 0, 1);

// A rectangle [0, a] x [0, b] at height z with outward normal -z, counterclockwise from below.
QuadFace::Nodes face_down(double a, double b, double z) {
  QuadFace::Nodes x;
  x << 0, 0, a, a, 0, b, b, 0, z, z, z, z;
  return x;
}

// Flat quad surfaces [0, L]^2 at height z meshed n x n, normal +z (up) or -z, ids 100 + node.
struct Flat {
  std::vector<double> coords;
  std::vector<int> conn, ids;
  std::map<int, int> index;
};
Flat flat_surface(int n, double L, double z, bool up) {
  Flat f;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      f.coords.insert(f.coords.end(), {L * i / n, L * j / n, z});
      f.index[100 + static_cast<int>(f.ids.size())] = static_cast<int>(f.ids.size());
      f.ids.push_back(100 + static_cast<int>(f.ids.size()));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int n0 = j * (n + 1) + i;
      if (up) f.conn.insert(f.conn.end(), {n0, n0 + 1, n0 + n + 2, n0 + n + 1});
      else f.conn.insert(f.conn.end(), {n0, n0 + n + 1, n0 + n + 2, n0 + 1});
    }
  return f;
}
NeighbourSurface surface(const Flat& f) { return NeighbourSurface(SurfaceKind::quad3d, f.coords, f.conn, f.ids); }

double traction(double w0, double r) {
  const double s = 1.0 / r;
  return pi * w0 * (std::pow(s, 9) / 45 - std::pow(s, 3) / 3);
}

}  // namespace

TEST_CASE("linear contact: the partner along the axis of a rigid sphere is the vertical gap", "[linear_contact]") {
  TestSphere sphere(3.0);
  sphere.position = Vec3(0.4, -0.2, -3.0);
  const double rho = GENERATE(0.0, 1.1, 2.5);
  const Vec3 X = sphere.position + Vec3(rho, 0, 3.0 + 0.8);
  const AxialPair p = pair_along_axis(X, sphere, axis_z);
  // The sphere's top at horizontal distance rho from its centre is at sqrt(R^2 - rho^2) above it;
  // Newton converges quadratically to the root, so only roundoff remains.
  CHECK(p.gap == Approx(3.8 - std::sqrt(9.0 - rho * rho)).epsilon(1e-12));
  CHECK((p.nu - axis_z).norm() == 0);
  // Beside the sphere the vertical line misses it: no partner.
  CHECK_FALSE(std::isfinite(pair_along_axis(sphere.position + Vec3(3.2, 0, 1.0), sphere, axis_z).gap));
  // From below the sphere faces down: the fixed normal turns with it.
  const AxialPair below = pair_along_axis(sphere.position + Vec3(rho, 0, -3.5), sphere, axis_z);
  CHECK((below.nu + axis_z).norm() == 0);
  CHECK(below.gap == Approx(3.5 - std::sqrt(9.0 - rho * rho)).epsilon(1e-12));
}

TEST_CASE("linear contact: a face carries T(g_ref + u . nu) on its projected reference area", "[linear_contact]") {
  const double h = GENERATE(0.7, 1.3), a = 1.7, b = 0.9, w0 = 0.8;
  CAPTURE(h);
  const InteractionLaw law = law_with(w0);
  const TestHalfSpace plane(axis_z);
  const QuadFace::Nodes X = face_down(a, b, h + 0.4);
  // Moved down by 0.4 and sheared sideways: the linear theory sees the normal displacement only,
  // on the reference area (the finite theory would see the sheared area).
  QuadFace::Nodes x = X;
  for (int k = 0; k < 4; ++k) x.col(k) += Vec3(0.3 + 0.1 * k, -0.2 * k, -0.4);
  const auto c = linear_face_contact<QuadFace>(X, x, law, plane, axis_z, 3, Linearise::no);
  const double P = traction(w0, h) * a * b;
  // The integrand is constant: the rule is exact, only roundoff remains.
  CHECK(c.normal_force == Approx(P).epsilon(1e-13));
  CHECK((c.total_force - Vec3(0, 0, P)).norm() < 1e-13 * std::abs(P));
  for (int k = 0; k < 4; ++k) CHECK((c.force.segment<3>(3 * k) - Vec3(0, 0, -P / 4)).norm() < 1e-13 * std::abs(P));
}

TEST_CASE("linear contact: axisymmetric ring over a flat neighbour moved by d", "[linear_contact]") {
  const double h = 1.1, r1 = 0.5, r2 = 2.3, d = GENERATE(0.0, 0.3);
  CAPTURE(d);
  const InteractionLaw law = law_with(1.3);
  AxisymEdge::Nodes X;  // body above, walked towards larger r: outward normal -z
  X << r1, r2, h, h;
  const NeighbourSurface reference(SurfaceKind::axisymmetric, {3.0, 0.0, 1.5, 0.0, 0.0, 0.0}, {0, 1, 1, 2}, {7, 8, 9});
  NeighbourSurface current = reference;
  current.update({3.0 + 0.2, d, 1.5 - 0.1, d, 0.0, d});  // lifted by d (and moved radially)
  const auto pairs = pair_face<AxisymEdge>(X, reference, axis_z, 4);
  const auto c = linear_face_contact<AxisymEdge>(X, X, law, pairs, reference, current, 4, Linearise::no);
  // 2 pi r T(h - d) is linear in r: the rule is exact, only roundoff remains.
  CHECK(c.normal_force == Approx(traction(1.3, h - d) * pi * (r2 * r2 - r1 * r1)).epsilon(1e-13));
}

TEST_CASE("linear contact: tangent matches central FD against rigid obstacles", "[linear_contact]") {
  const unsigned seed = GENERATE(1u, 2u, 3u);
  const bool cut = GENERATE(false, true);
  CAPTURE(seed, cut);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  const InteractionLaw law = cut ? law_with(0.7, 2.0, 0.6) : law_with(0.7);
  const TestHalfSpace plane(Vec3(0.1, -0.1, 1.0));
  TestSphere sphere(3.0);
  sphere.position = Vec3(0.5, 0.4, -3.0);
  SECTION("quad face") {
    QuadFace::Nodes X = face_down(1.6, 1.3, 1.2);
    for (int a = 0; a < 4; ++a) X.col(a) += Vec3(u(rng), u(rng), 0.3 * a);
    QuadFace::Nodes x = X;
    for (int a = 0; a < 4; ++a) x.col(a) += Vec3(u(rng), u(rng), -0.2 + u(rng));
    for (const RigidObstacle* ob : both(plane, sphere)) {
      const auto eval = [&](const QuadFace::Nodes& y) {
        return linear_face_contact<QuadFace>(X, y, law, *ob, axis_z, 6, Linearise::yes);
      };
      const auto c = checked_tangent<QuadFace>(x, eval);
      CHECK(c.active_points > 0);
    }
  }
  SECTION("axisymmetric edge") {
    AxisymEdge::Nodes X;
    X << 0.3 + u(rng), 1.9 + u(rng), 1.0 + u(rng), 1.3 + u(rng);
    AxisymEdge::Nodes x = X;
    x.row(1) += Eigen::RowVector2d(-0.3 + u(rng), -0.3 + u(rng));
    sphere.position = Vec3(0, 0, -3.0);
    for (const RigidObstacle* ob : both(plane, sphere)) {
      const auto eval = [&](const AxisymEdge::Nodes& y) {
        return linear_face_contact<AxisymEdge>(X, y, law, *ob, axis_z, 6, Linearise::yes);
      };
      CHECK(checked_tangent<AxisymEdge>(x, eval).active_points > 0);
    }
  }
}

TEST_CASE("linear contact: tangent and coupling match central FD against a deformable neighbour", "[linear_contact]") {
  const unsigned seed = GENERATE(1u, 2u, 3u);
  CAPTURE(seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  const InteractionLaw law = law_with(0.9, 2.4, 0.5);
  SECTION("quad face over a displaced 3 x 3 flat surface") {
    const Flat f = flat_surface(3, 3.0, 0.0, true);
    const NeighbourSurface reference = surface(f);
    NeighbourSurface current = reference;
    std::vector<double> y = f.coords;
    for (double& v : y) v += u(rng);
    current.update(y);
    QuadFace::Nodes X = face_down(2.0, 1.8, 1.3);
    for (int a = 0; a < 4; ++a) X.col(a) += Vec3(0.5 + u(rng), 0.6 + u(rng), u(rng));
    QuadFace::Nodes x = X;
    for (int a = 0; a < 4; ++a) x.col(a) += Vec3(u(rng), u(rng), -0.3 + u(rng));
    const auto pairs = pair_face<QuadFace>(X, reference, axis_z, 6);
    const auto eval = [&](const QuadFace::Nodes& z) {
      return linear_face_contact<QuadFace>(X, z, law, pairs, reference, current, 6, Linearise::no);
    };
    DenseCoupling<QuadFace::ndof, QuadFace> sink(current.n_nodes(), f.index);
    const auto c = linear_face_contact<QuadFace>(X, x, law, pairs, reference, current, 6, Linearise::yes, &sink);
    REQUIRE(c.active_points > 0);
    CHECK(rel_error(c.tangent, fd_tangent<QuadFace>(x, eval)) < fd_tol);
    CHECK(rel_error(sink.C, fd_neighbour_coupling(current, [&] { return eval(x).force; })) < fd_tol);
  }
  SECTION("axisymmetric edge over a bent polyline") {
    std::map<int, int> index;
    const NeighbourSurface reference = bent_polyline([&] { return u(rng); }, &index);
    NeighbourSurface current = reference;
    std::vector<double> y = reference.coordinates();
    for (double& v : y) v += u(rng);
    current.update(y);
    AxisymEdge::Nodes X;
    X << 0.4 + u(rng), 2.5 + u(rng), 1.2 + u(rng), 1.4 + u(rng);
    AxisymEdge::Nodes x = X;
    x.row(1) += Eigen::RowVector2d(-0.2 + u(rng), -0.2 + u(rng));
    const auto pairs = pair_face<AxisymEdge>(X, reference, axis_z, 8);
    const auto eval = [&](const AxisymEdge::Nodes& z) {
      return linear_face_contact<AxisymEdge>(X, z, law, pairs, reference, current, 8, Linearise::no);
    };
    DenseCoupling<AxisymEdge::ndof, AxisymEdge> sink(current.n_nodes(), index);
    const auto c = linear_face_contact<AxisymEdge>(X, x, law, pairs, reference, current, 8, Linearise::yes, &sink);
    REQUIRE(c.active_points > 0);
    CHECK(rel_error(c.tangent, fd_tangent<AxisymEdge>(x, eval)) < fd_tol);
    CHECK(rel_error(sink.C, fd_neighbour_coupling(current, [&] { return eval(x).force; })) < fd_tol);
  }
}

TEST_CASE("linear contact: two flat bodies, differently meshed, act and react exactly", "[linear_contact]") {
  const InteractionLaw law = law_with(1.0);
  const double h = 1.4, L = 2.0, d = 0.35;
  const Flat lower = flat_surface(2, L, 0.0, true), upper = flat_surface(3, L, h, false);
  const NeighbourSurface lower_ref = surface(lower), upper_ref = surface(upper);
  NeighbourSurface lower_now = lower_ref;
  std::vector<double> y = lower.coords;
  for (std::size_t k = 2; k < y.size(); k += 3) y[k] += d;  // the lower body lifted by d
  lower_now.update(y);
  // Each face of one body against the other; faces from the connectivity of the Flat grids.
  auto total = [&](const Flat& own, const std::vector<double>& own_now, const NeighbourSurface& other_ref,
                   const NeighbourSurface& other_now) {
    Vec3 F = Vec3::Zero();
    for (std::size_t e = 0; e < own.conn.size() / 4; ++e) {
      QuadFace::Nodes X, x;
      for (int a = 0; a < 4; ++a) {
        const int n = own.conn[4 * e + a];
        X.col(a) = Vec3(own.coords[3 * n], own.coords[3 * n + 1], own.coords[3 * n + 2]);
        x.col(a) = Vec3(own_now[3 * n], own_now[3 * n + 1], own_now[3 * n + 2]);
      }
      const auto pairs = pair_face<QuadFace>(X, other_ref, axis_z, 4);
      F += linear_face_contact<QuadFace>(X, x, law, pairs, other_ref, other_now, 4, Linearise::no).total_force;
    }
    return F;
  };
  const Vec3 F_upper = total(upper, upper.coords, lower_ref, lower_now);
  const Vec3 F_lower = total(lower, y, upper_ref, upper_ref);
  const double P = traction(1.0, h - d) * L * L;
  // Constant integrands over the same projected square: only roundoff remains.
  CHECK((F_upper - Vec3(0, 0, P)).norm() < 1e-13 * std::abs(P));  // attraction pulls the upper body down
  CHECK((F_upper + F_lower).norm() < 1e-13 * std::abs(P));
}
