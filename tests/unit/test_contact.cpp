// SF contact face elements (contact.hpp, E4-E6): closed-form forces, quadrature convergence, the
// energy they derive from against a half-space, tangents and coupling blocks against central FD,
// action and reaction between two deformable faces; with the current densities, the closed form
// of a dilated cell and the tangent and coupling over both bodies' cells.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "cgc/element/bodyforce.hpp"
#include "cgc/element/contact.hpp"
#include "cgc/mesh/faces.hpp"
#include "interaction_fixtures.hpp"

using namespace cgc;
using namespace cgc::model;
using namespace cgc::element;
using namespace cgc::fixtures;

namespace {

// (E4) derived here from the law's statement: T = pi w0 [(1/45) s^9 - (1/3) s^3], s = r0/r, and its
// primitive in r, int T dr = pi w0 r0 [-(1/360) s^8 + (1/6) s^2].
double traction(double w0, double r0, double r) {
  const double s = r0 / r;
  return pi * w0 * (std::pow(s, 9) / 45 - std::pow(s, 3) / 3);
}
double traction_primitive(double w0, double r0, double r) {
  const double s = r0 / r;
  return pi * w0 * r0 * (-std::pow(s, 8) / 360 + s * s / 6);
}

// A rectangle [0, a] x [0, b] at height z with outward normal -z (facing down): nodes
// counterclockwise seen from below.
QuadFace::Nodes flat_face_down(double a, double b, double z) {
  QuadFace::Nodes x;
  x.col(0) << 0, 0, z;
  x.col(1) << 0, b, z;
  x.col(2) << a, b, z;
  x.col(3) << a, 0, z;
  return x;
}

// d f_c / d y by FD, against every node of s.
template <class Face>
Eigen::MatrixXd fd_coupling(NeighbourSurface& s, const typename Face::Nodes& x, const InteractionLaw& law, int n) {
  return fd_neighbour_coupling(s, [&] { return face_contact<Face>(x, law, s, n, Linearise::no).force; });
}

// Quad grid nx x ny over [x0, x0 + lx] x [0, ly] at height z(x, y); normal +z (up) or -z (down).
struct QuadMesh {
  std::vector<double> coords;
  std::vector<int> conn, ids;
  std::map<int, int> index;
  std::vector<QuadFace::Nodes> faces;
  NeighbourSurface surface() const { return NeighbourSurface(SurfaceKind::quad3d, coords, conn, ids); }
};

template <class Height>
QuadMesh quad_mesh(int nx, int ny, double lx, double ly, bool up, Height height) {
  QuadMesh m;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const Vec3 p = height(lx * i / nx, ly * j / ny);
      m.coords.insert(m.coords.end(), {p(0), p(1), p(2)});
      m.index[200 + 3 * static_cast<int>(m.ids.size())] = static_cast<int>(m.ids.size());
      m.ids.push_back(200 + 3 * static_cast<int>(m.ids.size()));
    }
  auto node = [&](int n) { return Vec3(m.coords[3 * n], m.coords[3 * n + 1], m.coords[3 * n + 2]); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int n0 = j * (nx + 1) + i;
      std::array<int, 4> q{n0, n0 + 1, n0 + nx + 2, n0 + nx + 1};  // counterclockwise from +z
      if (!up) std::swap(q[1], q[3]);
      m.conn.insert(m.conn.end(), q.begin(), q.end());
      QuadFace::Nodes f;
      for (int a = 0; a < 4; ++a) f.col(a) = node(q[a]);
      m.faces.push_back(f);
    }
  return m;
}


// Face 0 of a cell, outward (faces.hpp): the hexahedron's bottom {0, 3, 2, 1}, the quadrilateral's
// bottom edge {0, 1}; with its cell's nodes x.
template <class Face, class CellNodes>
typename Face::Nodes bottom_face(const CellNodes& x) {
  typename Face::Nodes f;
  for (int a = 0; a < Face::nodes; ++a) f.col(a) = x.col(mesh::cell_face(Face::dim, 0)[a]);
  return f;
}

// d f_c / d x over the cell's dofs: the face's tangent in its nodes' columns, plus cell_tangent.
template <class Face>
Eigen::MatrixXd in_cell_dofs(const FaceContact<Face>& c) {
  Eigen::MatrixXd K = c.cell_tangent;
  for (int b = 0; b < Face::nodes; ++b)
    K.middleCols(Face::dim * mesh::cell_face(Face::dim, 0)[b], Face::dim) += c.tangent.middleCols(Face::dim * b, Face::dim);
  return K;
}

HexCoords box_cell(double a, double b, double z0, double z1, double x0 = 0, double y0 = 0) {
  HexCoords x;
  const double c[8][3] = {{0, 0, z0}, {a, 0, z0}, {a, b, z0}, {0, b, z0}, {0, 0, z1}, {a, 0, z1}, {a, b, z1}, {0, b, z1}};
  for (int i = 0; i < 8; ++i) x.col(i) << x0 + c[i][0], y0 + c[i][1], c[i][2];
  return x;
}

AxisymCoords ring_cell(double r1, double r2, double z0, double z1) {
  AxisymCoords x;
  x << r1, r2, r2, r1, z0, z0, z1, z1;
  return x;
}

// The cell over face x (face 0 of it, as bottom_face reads it): its other nodes `height` above.
HexCoords cell_over(const QuadFace::Nodes& x, double height) {
  HexCoords c;
  for (int k = 0; k < 4; ++k) c.col(mesh::cell_face(3, 0)[k]) = x.col(k);
  for (int a = 0; a < 4; ++a) c.col(a + 4) = c.col(a) + Vec3(0, 0, height);
  return c;
}
AxisymCoords cell_over(const AxisymEdge::Nodes& x, double height) {
  AxisymCoords c;
  c << x(0, 0), x(0, 1), x(0, 1), x(0, 0), x(1, 0), x(1, 1), x(1, 1) + height, x(1, 0) + height;
  return c;
}

}  // namespace

TEST_CASE("contact: flat quad face parallel to a half-space carries T(h) times its area", "[contact]") {
  const double h = GENERATE(0.55, 0.7, 1.3, 2.5), a = 1.7, b = 0.9;
  const int n = GENERATE(1, 3, 6);
  CAPTURE(h, n);
  const InteractionLaw law = law_with(0.8);
  const TestHalfSpace plane(Vec3(0, 0, 1));
  const auto c = face_contact<QuadFace>(flat_face_down(a, b, h), law, plane, n, Linearise::no);
  const double P = traction(0.8, 1.0, h) * a * b;
  // The integrand is constant: any rule is exact, only roundoff remains.
  CHECK(c.normal_force == Approx(P).epsilon(1e-13));
  CHECK((c.total_force - Vec3(0, 0, P)).norm() < 1e-13 * std::abs(P));
  for (int k = 0; k < 4; ++k)  // bilinear shape functions share a uniform load equally
    CHECK((c.force.segment<3>(3 * k) - Vec3(0, 0, -P / 4)).norm() < 1e-13 * std::abs(P));
  CHECK(c.active_points == n * n);
}

TEST_CASE("contact: flat axisymmetric ring at gap h carries T(h) 2 pi (r2^2 - r1^2)/2", "[contact]") {
  const double h = GENERATE(0.6, 1.1, 2.0), r1 = GENERATE(0.0, 0.8), r2 = 2.3;
  const int n = GENERATE(1, 6);
  CAPTURE(h, r1, n);
  const InteractionLaw law = law_with(1.3);
  AxisymEdge::Nodes x;  // body above, walked towards larger r: outward normal -z
  x << r1, r2, h, h;
  const double P = traction(1.3, 1.0, h) * 2 * pi * (r2 * r2 - r1 * r1) / 2;
  // The integrand 2 pi r T(h) is linear in r: one Gauss point is exact; only roundoff remains.
  const auto c = face_contact<AxisymEdge>(x, law, TestHalfSpace(Vec3(0, 0, 1)), n, Linearise::no);
  CHECK(c.normal_force == Approx(P).epsilon(1e-13));
  CHECK(c.total_force(2) == Approx(P).epsilon(1e-13));
  CHECK(c.force(1) + c.force(3) == Approx(-P).epsilon(1e-13));
  // The same against a flat deformable neighbour (a polyline at z = 0, body below).
  const NeighbourSurface flat(SurfaceKind::axisymmetric, {3.0, 0.0, 1.5, 0.0, 0.0, 0.0}, {0, 1, 1, 2}, {7, 8, 9});
  const auto d = face_contact<AxisymEdge>(x, law, flat, n, Linearise::no);
  CHECK(d.normal_force == Approx(P).epsilon(1e-13));
}

TEST_CASE("contact: tilted face converges exponentially to the closed-form force", "[contact]") {
  // A square of side L tilted by theta about the y axis, lowest edge at gap h0 over z <= 0:
  // r = h0 + s sin(theta), cos(alpha) = cos(theta), so P = L cot(theta) [F(h0 + L sin) - F(h0)],
  // F the primitive of T. In the variable xi of the face the integrand has its pole (r = 0) at
  // xi_p = -(1 + 2 h0 / (L sin theta)); Gauss-Legendre then converges like rho^(-2n) with
  // rho = |xi_p| + sqrt(xi_p^2 - 1), the Bernstein ellipse through the pole, times the algebraic
  // factor n^(p-1) of a pole of order p (here p = 9, the (r0/r)^9 term): err(n) ~ n^8 rho^(-2n).
  const double h0 = 0.6, L = 4.0, th = pi / 6;
  const InteractionLaw law = law_with(1.0);
  QuadFace::Nodes x;
  const double c = std::cos(th), s = std::sin(th);
  x.col(0) << 0, 0, h0;
  x.col(1) << 0, L, h0;
  x.col(2) << L * c, L, h0 + L * s;
  x.col(3) << L * c, 0, h0 + L * s;
  const double P = L / std::tan(th) * (traction_primitive(1, 1, h0 + L * s) - traction_primitive(1, 1, h0));
  const double xi_p = 1 + 2 * h0 / (L * s), rho = xi_p + std::sqrt(xi_p * xi_p - 1);
  std::vector<double> err(21);
  for (int n = 1; n <= 20; ++n)
    err[n] = std::abs(face_contact<QuadFace>(x, law, TestHalfSpace(Vec3(0, 0, 1)), n, Linearise::no).normal_force - P) / std::abs(P);
  // Measured: err(6) = 2.1e-2, err(10) = 1.0e-4, err(14) = 2.2e-7, err(18) = 2.8e-10.
  for (int n = 4; n <= 16; n += 2) {
    const double raw = std::log(err[n] / err[n + 2]) / 2;  // observed rate per Gauss point
    const double corrected = raw + 4 * std::log((n + 2.0) / n);  // minus the n^8 prefactor
    CAPTURE(n, err[n], raw, corrected, 2 * std::log(rho));
    CHECK(raw < 2 * std::log(rho));  // the prefactor slows the pre-asymptotic rate
    CHECK(std::log(err[n - 2] / err[n]) / 2 < raw);  // and the rate grows towards 2 ln(rho)
    // The n^8 law is asymptotic: its corrected rate approaches 2 ln(rho) = 2.09 from above,
    // within 6 % from n = 12 on (the lower-order terms of the pole fade like 1/n).
    if (n >= 12) CHECK(corrected == Approx(2 * std::log(rho)).epsilon(0.06));
  }
  CHECK(err[20] < 2e-11);  // the n^8 rho^(-2n) law from err(18) predicts 1e-11: still quadrature, not roundoff
}

TEST_CASE("contact: against a half-space f_c is the gradient of the projected-area energy in the normal direction", "[contact]") {
  // Pi_h = sum_q w Phi(r) (-n . A), Phi(r) = int_r^inf T = pi w0 r0 [(1/360) s^8 - (1/6) s^2]:
  // for a variation along the plane normal n . dA = 0 (dA is then normal to n), so
  // dPi_h = sum_q w T (n . A)(n . dx) = f_c . dx exactly at any quadrature. Tangential variations
  // move the projected domain instead: f_c has no component along the plane (it is not a
  // gradient there, a property of the SF formulation).
  const unsigned seed = GENERATE(1u, 2u, 3u);
  CAPTURE(seed);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  QuadFace::Nodes x = flat_face_down(1.5, 1.2, 0.0);
  for (int a = 0; a < 4; ++a) x.col(a) += Vec3(u(rng), u(rng), 0.9 + 2 * u(rng));  // warped face
  const InteractionLaw law = law_with(1.0);
  const TestHalfSpace plane(Vec3(0, 0, 1));
  const int n = 5;
  const auto energy = [&](const QuadFace::Nodes& y) {
    double Pi = 0;
    struct Collect : PointSink {
      double sum = 0;
      void add(const ContactPoint& p) override {
        const double s = 1 / p.r;
        sum += pi * (std::pow(s, 8) / 360 - s * s / 6) * p.area;
      }
    } sink;
    face_contact<QuadFace>(y, law, plane, n, Linearise::no, &sink);
    Pi = sink.sum;
    return Pi;
  };
  const auto c = face_contact<QuadFace>(x, law, plane, n, Linearise::no);
  for (int a = 0; a < 4; ++a) {
    QuadFace::Nodes xp = x, xm = x;
    xp(2, a) += fd_h;
    xm(2, a) -= fd_h;
    const double dPi = (energy(xp) - energy(xm)) / (2 * fd_h);
    CAPTURE(a, dPi, c.force(3 * a + 2));
    CHECK(c.force(3 * a + 2) == Approx(dPi).epsilon(fd_tol));
    CHECK(std::abs(c.force(3 * a)) + std::abs(c.force(3 * a + 1)) < 1e-15 * c.force.norm());
  }
}

TEST_CASE("contact: tangent matches central FD against rigid obstacles", "[contact][densities]") {
  const unsigned seed = GENERATE(1u, 2u, 3u, 4u);
  const bool cut = GENERATE(false, true);
  CAPTURE(seed, cut);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.25, 0.25);
  // With the cut-off part of the face lies beyond it (and some points in the taper).
  const InteractionLaw law = cut ? law_with(0.7, 2.0, 0.6) : law_with(0.7);
  const TestHalfSpace plane(Vec3(0.2, -0.1, 1.0));
  TestSphere sphere(3.0);
  sphere.position = Vec3(0.5, 0.4, -3.0);
  SECTION("quad face") {
    QuadFace::Nodes x = flat_face_down(1.6, 1.3, 0.0);
    for (int a = 0; a < 4; ++a) x.col(a) += Vec3(u(rng), u(rng), 0.8 + 3 * u(rng) + 0.5 * a);
    // The same face of a stretched cell (J_k about 1.3, the current densities): f_c depends on
    // all of the cell's nodes through J_k, and the FD runs over the cell.
    const HexCoords cell = cell_over(x, 1.3), X = cell_over(x, 1.0);
    for (const RigidObstacle* ob : both(plane, sphere)) {
      const auto c = checked_tangent<QuadFace>(
          x, [&](const QuadFace::Nodes& y) { return face_contact<QuadFace>(y, law, *ob, 6, Linearise::yes); });
      CHECK(c.active_points > 0);
      const auto eval = [&](const HexCoords& y) {
        return face_contact<QuadFace>(bottom_face<QuadFace>(y), mean_dilatation(X, y), law, *ob, 6, Linearise::yes);
      };
      CHECK(rel_error(in_cell_dofs(eval(cell)), fd_tangent<HexCell>(cell, eval)) < fd_tol);
    }
  }
  SECTION("axisymmetric edge") {
    AxisymEdge::Nodes x;  // body above, normal about -z, a sphere on the axis below
    x << 0.3 + u(rng), 1.9 + u(rng), 0.8 + u(rng), 1.2 + 2 * u(rng);
    sphere.position = Vec3(0, 0, -3.0);
    const AxisymCoords cell = cell_over(x, 1.3), X = cell_over(x, 1.0);
    for (const RigidObstacle* ob : both(plane, sphere)) {
      const auto c = checked_tangent<AxisymEdge>(
          x, [&](const AxisymEdge::Nodes& y) { return face_contact<AxisymEdge>(y, law, *ob, 6, Linearise::yes); });
      CHECK(c.active_points > 0);
      const auto eval = [&](const AxisymCoords& y) {
        return face_contact<AxisymEdge>(bottom_face<AxisymEdge>(y), mean_dilatation(X, y), law, *ob, 6, Linearise::yes);
      };
      CHECK(rel_error(in_cell_dofs(eval(cell)), fd_tangent<AxisymCell>(cell, eval)) < fd_tol);
    }
  }
}

TEST_CASE("contact: tangent and coupling blocks match central FD against a deformable neighbour", "[contact][densities]") {
  const unsigned seed = GENERATE(1u, 2u, 3u);
  const bool cut = GENERATE(false, true);
  CAPTURE(seed, cut);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  const InteractionLaw law = cut ? law_with(0.9, 2.2, 0.5) : law_with(0.9);
  SECTION("quad face over a wavy 3 x 3 quad surface") {
    const double b0 = u(rng), b1 = u(rng);
    const QuadMesh mesh = quad_mesh(3, 3, 3.0, 3.0, true, [&](double px, double py) {
      return Vec3(px, py, 0.25 * std::sin(1.7 * px + b0) * std::cos(1.3 * py + b1));
    });
    NeighbourSurface s = mesh.surface();
    QuadFace::Nodes x = flat_face_down(2.0, 1.8, 0.0);
    for (int a = 0; a < 4; ++a) x.col(a) += Vec3(0.5 + u(rng), 0.6 + u(rng), 0.9 + 2 * u(rng));
    const auto eval = [&](const QuadFace::Nodes& y) { return face_contact<QuadFace>(y, law, s, 6, Linearise::no); };
    DenseCoupling<QuadFace::ndof, QuadFace> sink(s.n_nodes(), mesh.index);
    const auto c = face_contact<QuadFace>(x, law, s, 6, Linearise::yes, &sink);
    CHECK(rel_error(c.tangent, fd_tangent<QuadFace>(x, eval)) < fd_tol);
    CHECK(rel_error(sink.C, fd_coupling<QuadFace>(s, x, law, 6)) < fd_tol);
    std::sort(sink.elements.begin(), sink.elements.end());
    CHECK(std::unique(sink.elements.begin(), sink.elements.end()) - sink.elements.begin() >= 3);
  }
  // Both projections onto an axisymmetric neighbour (closest point, normal field); the normal
  // field's derivatives run over the segment's stencil and, with cells, J_l's three cells.
  const NeighbourProjection projection = GENERATE(NeighbourProjection::closest_point, NeighbourProjection::normal_field);
  CAPTURE(static_cast<int>(projection));
  SECTION("axisymmetric edge over a bent polyline") {
    std::map<int, int> index;
    NeighbourSurface s = bent_polyline([&] { return u(rng); }, &index);
    s.set_projection(projection);
    AxisymEdge::Nodes x;
    x << 0.4 + u(rng), 2.5 + u(rng), 0.9 + u(rng), 1.1 + u(rng);
    const auto eval = [&](const AxisymEdge::Nodes& y) { return face_contact<AxisymEdge>(y, law, s, 8, Linearise::no); };
    DenseCoupling<AxisymEdge::ndof, AxisymEdge> sink(s.n_nodes(), index);
    const auto c = face_contact<AxisymEdge>(x, law, s, 8, Linearise::yes, &sink);
    CHECK(rel_error(c.tangent, fd_tangent<AxisymEdge>(x, eval)) < fd_tol);
    CHECK(rel_error(sink.C, fd_coupling<AxisymEdge>(s, x, law, 8)) < fd_tol);
    std::sort(sink.elements.begin(), sink.elements.end());
    CHECK(std::unique(sink.elements.begin(), sink.elements.end()) - sink.elements.begin() >= 3);
  }
  // With the current densities: the face of a stretched cell (J_k about 1.3) over a layer of
  // cells whose J_l changes from element to element. The FD runs over the face's cell and over
  // all of the neighbour's nodes, the cells' lower ones included.
  SECTION("face of a hexahedron over a wavy layer of hexahedra") {
    std::map<int, int> index;
    NeighbourSurface s = wavy_quad_layer(rng, 0.25, &index);
    const HexCoords X = box_cell(2.0, 1.8, 0.0, 1.0);
    HexCoords x = box_cell(2.0, 1.8, 0.0, 1.3);
    for (int a = 0; a < 8; ++a) x.col(a) += Vec3(0.5 + u(rng), 0.6 + u(rng), 0.9 + u(rng));
    const auto eval = [&](const HexCoords& y) {
      return face_contact<QuadFace>(bottom_face<QuadFace>(y), mean_dilatation(X, y), law, s, 6, Linearise::no);
    };
    DenseCoupling<QuadFace::ndof, QuadFace> sink(s.n_nodes(), index);
    const auto c = face_contact<QuadFace>(bottom_face<QuadFace>(x), mean_dilatation(X, x), law, s, 6, Linearise::yes, &sink);
    CHECK(rel_error(in_cell_dofs(c), fd_tangent<HexCell>(x, eval)) < fd_tol);
    check_coupling_with_cells(sink, s, [&] { return eval(x).force; });
  }
  SECTION("edge of an axisymmetric quadrilateral over a bent layer of rings") {
    std::map<int, int> index;
    NeighbourSurface s = bent_ring_layer(rng, &index);
    s.set_projection(projection);
    const AxisymCoords X = ring_cell(0.4, 2.5, 0.0, 1.0);
    AxisymCoords x = ring_cell(0.4, 2.5, 0.0, 1.3);
    for (int a = 0; a < 4; ++a) x.col(a) += Eigen::Vector2d(u(rng), 0.9 + u(rng));
    const auto eval = [&](const AxisymCoords& y) {
      return face_contact<AxisymEdge>(bottom_face<AxisymEdge>(y), mean_dilatation(X, y), law, s, 8, Linearise::no);
    };
    DenseCoupling<AxisymEdge::ndof, AxisymEdge> sink(s.n_nodes(), index);
    const auto c =
        face_contact<AxisymEdge>(bottom_face<AxisymEdge>(x), mean_dilatation(X, x), law, s, 8, Linearise::yes, &sink);
    CHECK(rel_error(in_cell_dofs(c), fd_tangent<AxisymCell>(x, eval)) < fd_tol);
    check_coupling_with_cells(sink, s, [&] { return eval(x).force; });
  }
}

TEST_CASE("contact: two deformable faces, action and reaction", "[contact]") {
  const InteractionLaw law = law_with(1.0);
  const int n = 10;
  auto total = [&](const QuadMesh& faces, const NeighbourSurface& other) {
    Vec3 F = Vec3::Zero();
    for (const auto& f : faces.faces) F += face_contact<QuadFace>(f, law, other, n, Linearise::no).total_force;
    return F;
  };
  SECTION("parallel, differently meshed: exact balance, T(h) L^2 each") {
    const double h = 0.9, L = 2.0;
    const QuadMesh m1 = quad_mesh(2, 2, L, L, true, [](double x, double y) { return Vec3(x, y, 0); });
    const QuadMesh m2 = quad_mesh(3, 3, L, L, false, [&](double x, double y) { return Vec3(x, y, h); });
    const Vec3 F1 = total(m1, m2.surface()), F2 = total(m2, m1.surface());
    const double P = traction(1, 1, h) * L * L;
    // Constant integrand, every projection inside the other square: only roundoff remains.
    CHECK((F1 - Vec3(0, 0, -P)).norm() < 1e-13 * std::abs(P));
    CHECK((F1 + F2).norm() < 1e-13 * std::abs(P));
  }
  SECTION("tilted by theta: the imbalance is the normal misalignment 2 sin(theta/2) |F|") {
    // Gamma_2 is the mirror image of Gamma_1 about the bisector of the two planes, so both
    // carry the same magnitude |F| = cos(theta) int T(s sin theta) da; but the SF traction acts along
    // the other body's normal, and the normals differ by theta: |F1 + F2| = 2 sin(theta/2) |F|.
    const double th = 0.05, s0 = 14.0, L = 4.0;
    const QuadMesh m1 = quad_mesh(2, 2, L, L, true, [&](double x, double y) { return Vec3(s0 + x, y, 0); });
    const QuadMesh m2 = quad_mesh(3, 3, L, L, false, [&](double x, double y) {
      return Vec3((s0 + x) * std::cos(th), y, (s0 + x) * std::sin(th));
    });
    const Vec3 F1 = total(m1, m2.surface()), F2 = total(m2, m1.surface());
    // Points within s0 (1/cos(theta) - 1) of a face's low edge (0.44 % of it) project onto the
    // other face's boundary edge, where n_p tilts: measured, that moves |F1 + F2| by 3.5e-5 of
    // itself. The magnitudes differ only by the quadrature on the two meshes (9e-8 at n = 10).
    CHECK((F1 + F2).norm() == Approx(2 * std::sin(th / 2) * F1.norm()).epsilon(1e-4));
    CHECK(F1.norm() == Approx(F2.norm()).epsilon(1e-6));
  }
}

TEST_CASE("contact: beyond the cut-off a face contributes exactly zero", "[contact]") {
  const InteractionLaw law = law_with(1.0, 2.0, 0.5);
  const TestHalfSpace plane(Vec3(0, 0, 1));
  const auto c = face_contact<QuadFace>(flat_face_down(1, 1, 2.0), law, plane, 6, Linearise::yes);
  CHECK(c.active_points == 0);
  CHECK(c.force.norm() == 0.0);
  CHECK(c.tangent.norm() == 0.0);
  const QuadMesh m = quad_mesh(2, 2, 1.0, 1.0, true, [](double x, double y) { return Vec3(x, y, 0); });
  const auto d = face_contact<QuadFace>(flat_face_down(1, 1, 2.5), law, m.surface(), 6, Linearise::yes);
  CHECK(d.active_points == 0);
  CHECK(d.force.norm() == 0.0);
}

TEST_CASE("contact: quadrature point output sums to the normal force", "[contact]") {
  struct Sum : PointSink {
    double force = 0;
    int count = 0;
    void add(const ContactPoint& p) override {
      force += p.traction * p.area;
      ++count;
    }
  } sink;
  QuadFace::Nodes x = flat_face_down(1.2, 1.0, 0.7);
  x(2, 2) += 0.4;
  const auto c = face_contact<QuadFace>(x, law_with(1.0), TestHalfSpace(Vec3(0, 0, 1)), 4, Linearise::no, &sink);
  CHECK(sink.count == 16);
  CHECK(sink.force == Approx(c.normal_force).epsilon(1e-14));
}

TEST_CASE("contact: invalid arguments are rejected", "[contact]") {
  const InteractionLaw law = law_with(1.0);
  const TestHalfSpace plane(Vec3(0, 0, 1));
  const QuadFace::Nodes x = flat_face_down(1, 1, 1);
  CHECK_THROWS_AS(face_contact<QuadFace>(x, law, plane, 0, Linearise::no), std::invalid_argument);
  CHECK_THROWS_AS(face_contact<QuadFace>(x, law, plane, max_contact_gauss + 1, Linearise::no), std::invalid_argument);
  const NeighbourSurface axi(SurfaceKind::axisymmetric, {0, 0, 1, 0}, {0, 1}, {0, 1});
  CHECK_THROWS_AS(face_contact<QuadFace>(x, law, axi, 4, Linearise::no), std::invalid_argument);
}

TEST_CASE("contact: a uniformly dilated cell's face carries T(h) da / (J_k J_l)", "[contact][densities]") {
  // The cell is its reference cell scaled by lambda (J_k = lambda^3), the neighbour's cells by mu
  // (J_l = mu^3); the face at gap h over a flat neighbour: the closed form of the first test,
  // divided by J_k J_l. Constant integrand: only roundoff remains.
  const double lambda = GENERATE(0.9, 1.15), mu = GENERATE(1.0, 1.2), h = GENERATE(0.6, 1.4);
  CAPTURE(lambda, mu, h);
  const double Jk = std::pow(lambda, 3), Jl = std::pow(mu, 3);
  const InteractionLaw law = law_with(0.8);
  const TestHalfSpace plane(Vec3(0, 0, 1));
  std::map<int, int> index;
  SECTION("hexahedron over a half-space and over a layer of hexahedra") {
    const HexCoords x = box_cell(1.2, 0.9, h, h + 1.0, 0.7, 0.8), X = x / lambda;
    const auto own = mean_dilatation(X, x);
    const double P = traction(0.8, 1.0, h) * 1.2 * 0.9;
    CHECK(face_contact<QuadFace>(bottom_face<QuadFace>(x), own, law, plane, 3, Linearise::no).normal_force ==
          Approx(P / Jk).epsilon(1e-13));
    CHECK(face_contact<QuadFace>(bottom_face<QuadFace>(x), own, law, flat_quad_layer(Jl, &index), 3, Linearise::no)
              .normal_force ==
          Approx(P / (Jk * Jl)).epsilon(1e-13));
  }
  SECTION("axisymmetric quadrilateral over a half-space and over a layer of rings") {
    const AxisymCoords x = ring_cell(0.3, 2.2, h, h + 0.8), X = x / lambda;
    const auto own = mean_dilatation(X, x);
    const double P = traction(0.8, 1.0, h) * pi * (2.2 * 2.2 - 0.3 * 0.3);
    CHECK(face_contact<AxisymEdge>(bottom_face<AxisymEdge>(x), own, law, plane, 2, Linearise::no).normal_force ==
          Approx(P / Jk).epsilon(1e-13));
    CHECK(face_contact<AxisymEdge>(bottom_face<AxisymEdge>(x), own, law, flat_ring_layer(Jl, &index), 2, Linearise::no)
              .normal_force ==
          Approx(P / (Jk * Jl)).epsilon(1e-13));
  }
}

