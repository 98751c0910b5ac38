// BF contact elements (bodyforce.hpp, E3, E5): the force of a flat block and a flat ring against
// the closed form of E3 integrated through the depth (= E4 at the near face minus E4 at the far
// face) and its quadrature convergence, BF against SF for a thick block, the ring against a thin
// hexahedral wedge, tangents and coupling blocks against central FD, the cut-off.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "cgc/element/bodyforce.hpp"
#include "interaction_fixtures.hpp"

using namespace cgc;
using namespace cgc::model;
using namespace cgc::element;
using namespace cgc::fixtures;

namespace {

// (E3) B = pi w0/r0 [(1/5) s^10 - s^4], s = r0/r, with r0 = 1. Its primitive is -T, T the traction
// (E4) pi w0 [(1/45) s^9 - (1/3) s^3]; the primitive of r B is pi w0 [-(1/40) s^8 + (1/2) s^2].
double traction(double w0, double r) { return pi * w0 * (std::pow(r, -9) / 45 - std::pow(r, -3) / 3); }
double first_moment_primitive(double w0, double r) { return pi * w0 * (-std::pow(r, -8) / 40 + std::pow(r, -2) / 2); }

// The box [x0, x0 + a] x [y0, y0 + b] x [z0, z1] in the VTK node order.
HexCell::Nodes box(double a, double b, double z0, double z1, double x0 = 0, double y0 = 0) {
  HexCell::Nodes x;
  const double c[8][3] = {{0, 0, z0}, {a, 0, z0}, {a, b, z0}, {0, b, z0}, {0, 0, z1}, {a, 0, z1}, {a, b, z1}, {0, b, z1}};
  for (int i = 0; i < 8; ++i) x.col(i) << x0 + c[i][0], y0 + c[i][1], c[i][2];
  return x;
}

// The ring section [r1, r2] x [z0, z1], counterclockwise in (r, z).
AxisymCell::Nodes ring(double r1, double r2, double z0, double z1) {
  AxisymCell::Nodes x;
  x << r1, r2, r2, r1, z0, z0, z1, z1;
  return x;
}

// d f_b / d y by FD, against every node of s.
template <class Cell>
Eigen::MatrixXd fd_coupling(NeighbourSurface& s, const typename Cell::Nodes& x, const InteractionLaw& law, int n) {
  return fd_neighbour_coupling(s, [&] { return body_contact<Cell>(x, law, s, n, Linearise::no).force; });
}

// Quad grid nx x ny over [0, lx] x [0, ly] at height(x, y), outward normal about +z.
struct QuadMesh {
  std::vector<double> coords;
  std::vector<int> conn, ids;
  std::map<int, int> index;
  NeighbourSurface surface() const { return NeighbourSurface(SurfaceKind::quad3d, coords, conn, ids); }
};

template <class Height>
QuadMesh quad_mesh(int nx, int ny, double lx, double ly, Height height) {
  QuadMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const double x = lx * i / nx, y = ly * j / ny;
      m.coords.insert(m.coords.end(), {x, y, height(x, y)});
      const int id = 100 + 7 * static_cast<int>(m.ids.size());
      m.index[id] = static_cast<int>(m.ids.size());
      m.ids.push_back(id);
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int n0 = j * (nx + 1) + i;
      m.conn.insert(m.conn.end(), {n0, n0 + 1, n0 + nx + 2, n0 + nx + 1});  // counterclockwise from +z
    }
  return m;
}

}  // namespace

TEST_CASE("bodyforce: flat block over a half-space carries T(h) - T(h + H) per area, exponentially convergent", "[bodyforce]") {
  // E3 integrated through the depth: int_h^{h+H} B dz = T(h) - T(h + H) (E4 at the near face minus
  // E4 at the far face). Laterally the integrand is bilinear times a constant (any rule is exact);
  // in the depth coordinate zeta the pole r = 0 sits at zeta_p = -(1 + 2h/H), so Gauss-Legendre
  // converges like n^9 rho^(-2n) with rho = |zeta_p| + sqrt(zeta_p^2 - 1) (pole of order 10).
  const double h = 0.7, H = 1.0, a = 1.3, b = 0.8, w0 = 0.9;
  const InteractionLaw law = law_with(w0);
  const TestHalfSpace plane(Vec3(0, 0, 1));
  const double P = a * b * (traction(w0, h) - traction(w0, h + H));
  const double zp = 1 + 2 * h / H, rho = zp + std::sqrt(zp * zp - 1);
  std::vector<double> err(17);
  for (int n = 2; n <= 16; ++n) {
    const auto c = body_contact<HexCell>(box(a, b, h, h + H), law, plane, n, Linearise::no);
    err[n] = std::abs(c.total_force(2) / P - 1);
    CHECK(c.active_points == n * n * n);
    CHECK(c.normal_force == Approx(c.total_force(2)).epsilon(1e-14));  // n_p = e_z: same sum
  }
  // Measured: err(4) = 5.6e-2, err(6) = 1.5e-3, err(8) = 2.3e-5, err(10) = 2.4e-7, err(12) = 2.1e-9.
  for (int n = 4; n <= 12; n += 2) {
    const double raw = std::log(err[n] / err[n + 2]) / 2;
    const double corrected = raw + 4.5 * std::log((n + 2.0) / n);  // minus the n^9 prefactor
    CAPTURE(n, err[n], raw, corrected, 2 * std::log(rho));
    CHECK(raw < 2 * std::log(rho));  // the prefactor slows the pre-asymptotic rate
    if (n > 4) CHECK(std::log(err[n - 2] / err[n]) / 2 < raw);  // and the rate grows towards 2 ln(rho)
    // The corrected rate approaches 2 ln(rho) = 3.04 from above, within 6 % from n = 10 on
    // (measured 4.8 % at 10, 3.8 % at 12: the lower-order terms of the pole fade like 1/n).
    if (n >= 10) CHECK(corrected == Approx(2 * std::log(rho)).epsilon(0.06));
  }
  CHECK(err[16] < 5e-13);  // n^9 rho^(-2n) from err(14) predicts 1e-13: still quadrature, not roundoff

  // Nodal split at n = 16: bottom nodes (h + H - z)/H, top nodes (z - h)/H of the depth integral.
  const auto c = body_contact<HexCell>(box(a, b, h, h + H), law, plane, 16, Linearise::no);
  const double I0 = traction(w0, h) - traction(w0, h + H);
  const double I1 = first_moment_primitive(w0, h + H) - first_moment_primitive(w0, h);  // int z B dz
  const double bottom = -a * b / (4 * H) * ((h + H) * I0 - I1), top = -a * b / (4 * H) * (I1 - h * I0);
  for (int k = 0; k < 8; ++k) {
    CAPTURE(k);
    // Quadrature error like that of the total (1e-13 of P) plus cancellation in (h + H) I0 - I1.
    CHECK(c.force(3 * k + 2) == Approx(k < 4 ? bottom : top).epsilon(1e-11));
    CHECK(std::abs(c.force(3 * k)) + std::abs(c.force(3 * k + 1)) == 0.0);  // n_p has no lateral part
  }
}

TEST_CASE("bodyforce: flat ring carries pi (r2^2 - r1^2) [T(h) - T(h + H)] with the block's depth error", "[bodyforce]") {
  // dv = 2 pi r det(j) dxi: in r the integrand is quadratic (exact from 2 points), in z it is the
  // block's integrand, so the ring's relative error equals the block's at every n.
  const double h = GENERATE(0.65, 1.2), H = GENERATE(0.5, 1.0), r1 = GENERATE(0.0, 0.7), r2 = 2.1;
  CAPTURE(h, H, r1);
  const InteractionLaw law = law_with(1.1);
  const TestHalfSpace plane(Vec3(0, 0, 1));
  const double P = pi * (r2 * r2 - r1 * r1) * (traction(1.1, h) - traction(1.1, h + H));
  const double Pb = 1.0 * (traction(1.1, h) - traction(1.1, h + H));
  for (int n = 2; n <= 16; n += 2) {
    CAPTURE(n);
    const auto c = body_contact<AxisymCell>(ring(r1, r2, h, h + H), law, plane, n, Linearise::no);
    const auto d = body_contact<HexCell>(box(1, 1, h, h + H), law, plane, n, Linearise::no);
    // The two errors come from the same depth rule; they differ by roundoff (~1e-15 per point sum).
    CHECK(std::abs((c.total_force(2) / P - 1) - (d.total_force(2) / Pb - 1)) < 1e-13);
    CHECK(c.force(1) + c.force(3) + c.force(5) + c.force(7) == Approx(-c.total_force(2)).epsilon(1e-14));
  }
  // n = 16 leaves 3.8e-12 (measured) in the worst case here, h = 0.65, H = 1 (rho = 4.4): near the
  // equilibrium gap T(h) is small, so the same absolute error is a larger relative one.
  const auto c = body_contact<AxisymCell>(ring(r1, r2, h, h + H), law, plane, 16, Linearise::no);
  CHECK(c.total_force(2) == Approx(P).epsilon(1e-11));
}

TEST_CASE("bodyforce: a thick block agrees with the SF face, the difference is the far face's traction", "[bodyforce]") {
  // A column of 14 hexahedra growing by 1.5 from 0.5 r0 (the near layers resolved at n = 12, error
  // < 1e-12 each, measured above) through H = 1.5^14 - 1: BF - SF = -a b T(h + H) exactly
  // in the continuum, and T(h + H)/T(h) -> 0 like (h/H)^3.
  const double h = GENERATE(0.62, 0.8, 1.5), a = 1.1, b = 0.9, w0 = 1.0;
  CAPTURE(h);
  const InteractionLaw law = law_with(w0);
  const TestHalfSpace plane(Vec3(0, 0, 1));
  double z = h, dz = 0.5, bf = 0;
  for (int k = 0; k < 14; ++k, z += dz, dz *= 1.5)
    bf += body_contact<HexCell>(box(a, b, z, z + dz), law, plane, 12, Linearise::no).total_force(2);
  QuadFace::Nodes face;  // the block's near face, outward normal -z
  face.col(0) << 0, 0, h;
  face.col(1) << 0, b, h;
  face.col(2) << a, b, h;
  face.col(3) << a, 0, h;
  const double sf = face_contact<QuadFace>(face, law, plane, 2, Linearise::no).total_force(2);
  const double far = a * b * traction(w0, z);
  CAPTURE(z, sf, bf, far);
  CHECK(z > 250);  // a thick block: the far face's traction is below 1e-6 of the near face's
  CHECK(std::abs(far / sf) < 1e-6);
  // BF - SF - (-far): the quadrature error of the first layers, < 1e-11 of the force (measured
  // 1.6e-12 at h = 0.62, 1e-15 at 0.8 and 1.5); a mix-up of the far face would leave
  // |far| ~ 1e-7 |sf| here.
  CHECK(std::abs(bf - sf + far) < 1e-11 * std::abs(sf));
}

TEST_CASE("bodyforce: the axisymmetric ring equals a thin hexahedral wedge times 2 pi / theta", "[bodyforce]") {
  // The wedge spans the angle theta about the axis; its trilinear chords differ from the ring's
  // arcs by O(theta^2) = 1e-7 in volume and in distance, below the 1e-6 tolerance. A rigid sphere
  // on the axis keeps the problem axisymmetric, with n_p varying over the cell.
  const unsigned seed = GENERATE(1u, 2u, 3u);
  CAPTURE(seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  AxisymCell::Nodes q = ring(0.6, 1.7, 0.7, 1.6);
  for (int a = 0; a < 4; ++a) q.col(a) += Eigen::Vector2d(u(rng), u(rng));
  TestSphere sphere(4.0);
  sphere.position = Vec3(0, 0, -4.0);
  const InteractionLaw law = law_with(1.0, 3.0, 0.5);
  const double th = 1e-3;
  HexCell::Nodes x;  // nodes 0..3 at +theta/2, 4..7 at -theta/2: positive det(dx/dxi)
  for (int a = 0; a < 4; ++a) {
    x.col(a) << q(0, a) * std::cos(th / 2), q(0, a) * std::sin(th / 2), q(1, a);
    x.col(a + 4) << q(0, a) * std::cos(th / 2), -q(0, a) * std::sin(th / 2), q(1, a);
  }
  const auto c = body_contact<AxisymCell>(q, law, sphere, 8, Linearise::no);
  const auto d = body_contact<HexCell>(x, law, sphere, 8, Linearise::no);
  const double scale = 2 * pi / th;
  CHECK(d.total_force(2) * scale == Approx(c.total_force(2)).epsilon(1e-6));
  CHECK(d.normal_force * scale == Approx(c.normal_force).epsilon(1e-6));
  for (int a = 0; a < 4; ++a) {
    CAPTURE(a);
    const Vec3 er(std::cos(th / 2), std::sin(th / 2), 0), er2(std::cos(th / 2), -std::sin(th / 2), 0);
    const double fr = (d.force.segment<3>(3 * a).dot(er) + d.force.segment<3>(3 * a + 12).dot(er2)) * scale;
    const double fz = (d.force(3 * a + 2) + d.force(3 * a + 14)) * scale;
    CHECK(fr == Approx(c.force(2 * a)).epsilon(1e-6).margin(1e-6 * c.force.norm()));
    CHECK(fz == Approx(c.force(2 * a + 1)).epsilon(1e-6).margin(1e-6 * c.force.norm()));
  }
}

TEST_CASE("bodyforce: tangent matches central FD against rigid obstacles", "[bodyforce][densities]") {
  const unsigned seed = GENERATE(1u, 2u, 3u);
  const bool cut = GENERATE(false, true);
  CAPTURE(seed, cut);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  // With the cut-off the cell reaches past it and has points in the taper.
  const InteractionLaw law = cut ? law_with(0.8, 1.6, 0.5) : law_with(0.8);
  const TestHalfSpace plane(Vec3(0.2, -0.1, 1.0));
  TestSphere sphere(3.0);
  SECTION("hexahedron") {
    HexCell::Nodes x = box(1.2, 1.0, 0.75, 1.65);
    for (int a = 0; a < 8; ++a) x.col(a) += Vec3(u(rng), u(rng), u(rng));
    sphere.position = Vec3(0.5, 0.4, -3.0);
    const HexCoords X = box(1.2, 1.0, 0.75, 1.45);  // as a reference, J_k about 1.3 (current densities)
    for (const RigidObstacle* ob : both(plane, sphere)) {
      const auto c = checked_tangent<HexCell>(
          x, [&](const HexCell::Nodes& y) { return body_contact<HexCell>(y, law, *ob, 5, Linearise::yes); });
      CHECK(c.active_points > (cut ? 0 : 124));
      if (cut) CHECK(c.active_points < 125);
      checked_tangent<HexCell>(x, [&](const HexCell::Nodes& y) {
        return body_contact<HexCell>(y, mean_dilatation(X, y), law, *ob, 5, Linearise::yes);
      });
    }
  }
  SECTION("axisymmetric quadrilateral") {
    AxisymCell::Nodes x = ring(0.5, 1.8, 0.75, 1.7);
    for (int a = 0; a < 4; ++a) x.col(a) += Eigen::Vector2d(u(rng), u(rng));
    sphere.position = Vec3(0, 0, -3.0);
    const AxisymCoords X = ring(0.5, 1.8, 0.75, 1.45);
    for (const RigidObstacle* ob : both(plane, sphere)) {
      const auto c = checked_tangent<AxisymCell>(
          x, [&](const AxisymCell::Nodes& y) { return body_contact<AxisymCell>(y, law, *ob, 7, Linearise::yes); });
      CHECK(c.active_points > 0);
      if (cut) CHECK(c.active_points < 49);
      checked_tangent<AxisymCell>(x, [&](const AxisymCell::Nodes& y) {
        return body_contact<AxisymCell>(y, mean_dilatation(X, y), law, *ob, 7, Linearise::yes);
      });
    }
  }
}

TEST_CASE("bodyforce: tangent and coupling blocks match central FD against a deformable neighbour", "[bodyforce][densities]") {
  const unsigned seed = GENERATE(1u, 2u, 3u);
  const bool cut = GENERATE(false, true);
  CAPTURE(seed, cut);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  const InteractionLaw law = cut ? law_with(0.9, 1.8, 0.5) : law_with(0.9);
  SECTION("hexahedron over a wavy 3 x 3 quad surface") {
    const double b0 = u(rng), b1 = u(rng);
    const QuadMesh mesh = quad_mesh(3, 3, 3.0, 3.0, [&](double px, double py) {
      return 0.15 * std::sin(1.7 * px + b0) * std::cos(1.3 * py + b1);
    });
    NeighbourSurface s = mesh.surface();
    HexCell::Nodes x = box(1.3, 1.2, 0.8, 1.6, 0.8, 0.9);
    for (int a = 0; a < 8; ++a) x.col(a) += Vec3(u(rng), u(rng), u(rng));
    const auto eval = [&](const HexCell::Nodes& y) { return body_contact<HexCell>(y, law, s, 5, Linearise::no); };
    DenseCoupling<HexCell::ndof, QuadFace> sink(s.n_nodes(), mesh.index);
    const auto c = body_contact<HexCell>(x, law, s, 5, Linearise::yes, &sink);
    CHECK(c.active_points > 0);
    CHECK(rel_error(c.tangent, fd_tangent<HexCell>(x, eval)) < fd_tol);
    CHECK(rel_error(sink.C, fd_coupling<HexCell>(s, x, law, 5)) < fd_tol);
    std::sort(sink.elements.begin(), sink.elements.end());
    CHECK(std::unique(sink.elements.begin(), sink.elements.end()) - sink.elements.begin() >= 3);
  }
  // Both projections onto an axisymmetric neighbour (closest point, normal field).
  const NeighbourProjection projection = GENERATE(NeighbourProjection::closest_point, NeighbourProjection::normal_field);
  CAPTURE(static_cast<int>(projection));
  SECTION("axisymmetric quadrilateral over a bent polyline") {
    std::map<int, int> index;
    NeighbourSurface s = bent_polyline([&] { return u(rng); }, &index);
    s.set_projection(projection);
    AxisymCell::Nodes x = ring(0.4, 2.5, 0.8, 1.7);
    for (int a = 0; a < 4; ++a) x.col(a) += Eigen::Vector2d(u(rng), u(rng));
    const auto eval = [&](const AxisymCell::Nodes& y) { return body_contact<AxisymCell>(y, law, s, 8, Linearise::no); };
    DenseCoupling<AxisymCell::ndof, AxisymEdge> sink(s.n_nodes(), index);
    const auto c = body_contact<AxisymCell>(x, law, s, 8, Linearise::yes, &sink);
    CHECK(c.active_points > 0);
    CHECK(rel_error(c.tangent, fd_tangent<AxisymCell>(x, eval)) < fd_tol);
    CHECK(rel_error(sink.C, fd_coupling<AxisymCell>(s, x, law, 8)) < fd_tol);
    std::sort(sink.elements.begin(), sink.elements.end());
    CHECK(std::unique(sink.elements.begin(), sink.elements.end()) - sink.elements.begin() >= 3);
  }
  // With the current densities: a stretched cell (J_k about 1.3) over a layer of cells whose J_l
  // changes from element to element; the coupling's FD runs over all of the neighbour's nodes,
  // the cells' lower ones included.
  SECTION("hexahedron over a wavy layer of hexahedra") {
    std::map<int, int> index;
    NeighbourSurface s = wavy_quad_layer(rng, 0.15, &index);
    const HexCoords X = box(1.3, 1.2, 0.8, 1.4, 0.8, 0.9);
    HexCell::Nodes x = box(1.3, 1.2, 0.8, 1.6, 0.8, 0.9);
    for (int a = 0; a < 8; ++a) x.col(a) += Vec3(u(rng), u(rng), u(rng));
    const auto eval = [&](const HexCell::Nodes& y) {
      return body_contact<HexCell>(y, mean_dilatation(X, y), law, s, 5, Linearise::no);
    };
    DenseCoupling<HexCell::ndof, QuadFace> sink(s.n_nodes(), index);
    const auto c = body_contact<HexCell>(x, mean_dilatation(X, x), law, s, 5, Linearise::yes, &sink);
    CHECK(c.active_points > 0);
    CHECK(rel_error(c.tangent, fd_tangent<HexCell>(x, eval)) < fd_tol);
    check_coupling_with_cells(sink, s, [&] { return eval(x).force; });
  }
  SECTION("axisymmetric quadrilateral over a bent layer of rings") {
    std::map<int, int> index;
    NeighbourSurface s = bent_ring_layer(rng, &index);
    s.set_projection(projection);
    const AxisymCoords X = ring(0.4, 2.5, 0.8, 1.4);
    AxisymCell::Nodes x = ring(0.4, 2.5, 0.8, 1.7);
    for (int a = 0; a < 4; ++a) x.col(a) += Eigen::Vector2d(u(rng), u(rng));
    const auto eval = [&](const AxisymCell::Nodes& y) {
      return body_contact<AxisymCell>(y, mean_dilatation(X, y), law, s, 8, Linearise::no);
    };
    DenseCoupling<AxisymCell::ndof, AxisymEdge> sink(s.n_nodes(), index);
    const auto c = body_contact<AxisymCell>(x, mean_dilatation(X, x), law, s, 8, Linearise::yes, &sink);
    CHECK(c.active_points > 0);
    CHECK(rel_error(c.tangent, fd_tangent<AxisymCell>(x, eval)) < fd_tol);
    check_coupling_with_cells(sink, s, [&] { return eval(x).force; });
  }
}

TEST_CASE("bodyforce: a flat deformable neighbour gives the rigid half-space's force and tangent", "[bodyforce]") {
  // Projections inside the neighbour's interior see n_p = e_z, r = z: the same integrand.
  const InteractionLaw law = law_with(1.0, 2.5, 0.5);
  const QuadMesh mesh = quad_mesh(4, 4, 4.0, 4.0, [](double, double) { return 0.0; });
  const NeighbourSurface s = mesh.surface();
  HexCell::Nodes x = box(1.0, 1.2, 0.7, 1.5, 1.3, 1.1);
  x(2, 6) += 0.3;
  const auto c = body_contact<HexCell>(x, law, s, 6, Linearise::yes);
  const auto d = body_contact<HexCell>(x, law, TestHalfSpace(Vec3(0, 0, 1)), 6, Linearise::yes);
  CHECK(c.active_points == d.active_points);
  // Same sums of the same terms; the projection's r = z differs from the plane's by roundoff only.
  CHECK((c.force - d.force).norm() < 1e-13 * d.force.norm());
  CHECK((c.tangent - d.tangent).norm() < 1e-12 * d.tangent.norm());
}

TEST_CASE("bodyforce: beyond the cut-off a cell contributes exactly zero; cell_within is conservative", "[bodyforce]") {
  const InteractionLaw law = law_with(1.0, 2.0, 0.5);
  const TestHalfSpace plane(Vec3(0, 0, 1));
  const QuadMesh mesh = quad_mesh(3, 3, 3.0, 3.0, [](double px, double py) { return 0.1 * std::sin(px + 2 * py); });
  const NeighbourSurface s = mesh.surface();
  SECTION("exact zeros") {
    const HexCell::Nodes far = box(1, 1, 2.0, 3.0, 1, 1);  // its lowest points touch the cut-off
    const auto c = body_contact<HexCell>(far, law, plane, 6, Linearise::yes);
    CHECK(c.active_points == 0);
    CHECK(c.force.norm() == 0.0);
    CHECK(c.tangent.norm() == 0.0);
    CHECK(c.total_force.norm() == 0.0);
    // The box test accepts it (centre 2.5 less half-diagonal 0.87 < 2), not one a layer higher.
    CHECK(cell_within<HexCell>(far, plane, law.cutoff));
    CHECK_FALSE(cell_within<HexCell>(box(1, 1, 3.0, 4.0, 1, 1), plane, law.cutoff));
    CHECK_FALSE(cell_within<HexCell>(box(1, 1, 3.0, 4.0, 1, 1), s, law.cutoff));
    const HexCell::Nodes far2 = box(1, 1, 2.2, 3.0, 1, 1);
    const auto d = body_contact<HexCell>(far2, law, s, 6, Linearise::yes);
    CHECK(d.active_points == 0);
    CHECK(d.force.norm() == 0.0);
    CHECK(d.tangent.norm() == 0.0);
    const auto e = body_contact<AxisymCell>(ring(0.5, 1.5, 2.0, 2.8), law, plane, 6, Linearise::yes);
    CHECK(e.active_points == 0);
    CHECK(e.force.norm() == 0.0);
  }
  SECTION("random cells: active points imply cell_within; far cells are rejected") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(-0.2, 0.2), z0(0.7, 4.5);
    int active = 0, rejected = 0;
    for (int t = 0; t < 60; ++t) {
      HexCell::Nodes x = box(0.8, 0.8, 0, 0.8, 1.0, 1.0);
      const double z = z0(rng);
      for (int a = 0; a < 8; ++a) x.col(a) += Vec3(u(rng), u(rng), z + u(rng));
      const bool within_plane = cell_within<HexCell>(x, plane, law.cutoff);
      const bool within_s = cell_within<HexCell>(x, s, law.cutoff);
      const int np = body_contact<HexCell>(x, law, plane, 4, Linearise::no).active_points;
      const int ns = body_contact<HexCell>(x, law, s, 4, Linearise::no).active_points;
      CAPTURE(t, z, np, ns);
      if (np > 0) CHECK(within_plane);
      if (ns > 0) CHECK(within_s);
      // The test accepts cells at most the half-diagonal of their bounding box (<= 0.6 sqrt(3)
      // here) beyond the cut-off.
      if (x.row(2).minCoeff() > law.cutoff + 0.6 * std::sqrt(3.0)) CHECK_FALSE(within_plane);
      active += np > 0;
      rejected += !within_plane;
    }
    CHECK(active > 10);  // both outcomes occur in the sample
    CHECK(rejected > 10);
  }
}

TEST_CASE("bodyforce: invalid arguments are rejected", "[bodyforce]") {
  const InteractionLaw law = law_with(1.0);
  const TestHalfSpace plane(Vec3(0, 0, 1));
  const HexCell::Nodes x = box(1, 1, 1, 2);
  CHECK_THROWS_AS(body_contact<HexCell>(x, law, plane, 0, Linearise::no), std::invalid_argument);
  CHECK_THROWS_AS(body_contact<HexCell>(x, law, plane, max_body_gauss + 1, Linearise::no), std::invalid_argument);
  const NeighbourSurface axi(SurfaceKind::axisymmetric, {0, 0, 1, 0}, {0, 1}, {0, 1});
  CHECK_THROWS_AS(body_contact<HexCell>(x, law, axi, 4, Linearise::no), std::invalid_argument);
  const QuadMesh m = quad_mesh(1, 1, 1.0, 1.0, [](double, double) { return 0.0; });
  CHECK_THROWS_AS(body_contact<AxisymCell>(ring(0, 1, 1, 2), law, m.surface(), 4, Linearise::no), std::invalid_argument);
}

// ---- The current densities (MODEL.md §1): the body force divided by J_k J_l. ----

TEST_CASE("bodyforce: a uniformly dilated cell carries [T(h) - T(h + H)] area / (J_k J_l)", "[bodyforce][densities]") {
  // The cell is its reference cell scaled by lambda (J_k = lambda^3), the flat neighbour's cells
  // by mu (J_l = mu^3): the closed forms of the first two tests divided by J_k J_l, to their
  // quadrature error at n = 16 (below 1e-11, measured there).
  const double lambda = GENERATE(0.9, 1.15), mu = GENERATE(1.0, 1.2), h = 0.7, H = 1.0;
  CAPTURE(lambda, mu);
  const double Jk = std::pow(lambda, 3), Jl = std::pow(mu, 3);
  const InteractionLaw law = law_with(0.9);
  const TestHalfSpace plane(Vec3(0, 0, 1));
  std::map<int, int> index;
  SECTION("hexahedron over a half-space and over a layer of hexahedra") {
    const HexCell::Nodes x = box(1.3, 0.8, h, h + H, 0.9, 1.1);
    const auto own = mean_dilatation(HexCoords(x / lambda), x);
    const double P = 1.3 * 0.8 * (traction(0.9, h) - traction(0.9, h + H));
    CHECK(body_contact<HexCell>(x, own, law, plane, 16, Linearise::no).total_force(2) == Approx(P / Jk).epsilon(1e-11));
    CHECK(body_contact<HexCell>(x, own, law, flat_quad_layer(Jl, &index), 16, Linearise::no).total_force(2) ==
          Approx(P / (Jk * Jl)).epsilon(1e-11));
  }
  SECTION("axisymmetric quadrilateral over a half-space and over a layer of rings") {
    const AxisymCell::Nodes x = ring(0.3, 2.1, h, h + H);
    const auto own = mean_dilatation(AxisymCoords(x / lambda), x);
    const double P = pi * (2.1 * 2.1 - 0.3 * 0.3) * (traction(0.9, h) - traction(0.9, h + H));
    CHECK(body_contact<AxisymCell>(x, own, law, plane, 16, Linearise::no).total_force(2) == Approx(P / Jk).epsilon(1e-11));
    CHECK(body_contact<AxisymCell>(x, own, law, flat_ring_layer(Jl, &index), 16, Linearise::no).total_force(2) ==
          Approx(P / (Jk * Jl)).epsilon(1e-11));
  }
}

