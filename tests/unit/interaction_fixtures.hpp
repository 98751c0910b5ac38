#pragma once
// What the SF face (test_contact.cpp) and BF cell (test_bodyforce.cpp) kernel tests share: their
// own rigid obstacles (the library's live in obstacle.cpp and have tests of their own), the law,
// and the central finite differences that the tangents and coupling blocks are checked against.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "cgc/element/coupling.hpp"
#include "cgc/element/dilatation.hpp"
#include "cgc/model/law.hpp"
#include "cgc/model/obstacle.hpp"
#include "cgc/element/surface.hpp"

namespace cgc::fixtures {

using namespace cgc::model;
using namespace cgc::element;

class TestHalfSpace : public RigidObstacle {
public:
  explicit TestHalfSpace(const Vec3& n) : normal(n.normalized()) {}
  Closest closest(const Vec3& x) const override {
    Closest c;
    c.r = (x - position).dot(normal);
    c.n_p = c.dr_dx = normal;
    c.dn_dx.setZero();
    return c;
  }
  Vec3 normal;
};

class TestSphere : public RigidObstacle {
public:
  explicit TestSphere(double R) : radius(R) {}
  Closest closest(const Vec3& x) const override {
    const Vec3 d = x - position;
    const double rho = d.norm();
    Closest c;
    c.r = rho - radius;
    c.n_p = c.dr_dx = d / rho;
    c.dn_dx = (Mat3::Identity() - c.n_p * c.n_p.transpose()) / rho;
    return c;
  }
  double radius;
};

// The two rigid obstacles the tangent tests sweep, as one list.
inline std::array<const RigidObstacle*, 2> both(const TestHalfSpace& plane, const TestSphere& sphere) {
  return {&plane, &sphere};
}

inline InteractionLaw law_with(double w0, double cutoff = std::numeric_limits<double>::infinity(),
                               double taper = 0) {
  InteractionLaw law;
  law.w0 = w0;
  law.cutoff = cutoff;
  law.taper = taper;
  law.validate();
  return law;
}

inline double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }
inline double rel_error(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& fd) {
  return max_abs(analytic - fd) / std::max(max_abs(analytic), max_abs(fd));
}

// Central FD step and tolerance for forces of O(1) geometry: truncation ~ h^2 |f'''| / |f'| ~ 1e-10
// (the law varies on the scale r0 = 1, steepest near r = 0.6 r0 where it brings factors of
// ~ (1/0.6)^2 per derivative), roundoff ~ eps |f| / (h |f'|) ~ 1e-10 to 1e-9 (the latter where
// the tangent is much smaller than the force over a unit length); 1e-6 leaves margin for both.
constexpr double fd_h = 1e-6;
constexpr double fd_tol = 1e-6;

// FD of an element's force (eval(x).force) in the dofs of x, node-major: the element's own, or
// (an SF face's force in its cell's nodes) those of the cell it belongs to.
template <class Element, class Eval>
Eigen::MatrixXd fd_tangent(const typename Element::Nodes& x, Eval eval) {
  Eigen::MatrixXd K(eval(x).force.size(), Element::ndof);
  for (int a = 0; a < Element::nodes; ++a)
    for (int c = 0; c < Element::dim; ++c) {
      typename Element::Nodes xp = x, xm = x;
      xp(c, a) += fd_h;
      xm(c, a) -= fd_h;
      K.col(Element::dim * a + c) = (eval(xp).force - eval(xm).force) / (2 * fd_h);
    }
  return K;
}

// Checks the tangent of eval(x) against central FD of its force and returns eval(x) for the
// caller's own checks.
template <class Element, class Eval>
auto checked_tangent(const typename Element::Nodes& x, Eval eval) {
  const auto c = eval(x);
  CHECK(rel_error(c.tangent, fd_tangent<Element>(x, eval)) < fd_tol);
  return c;
}

// FD of an element's force (force(), evaluated against s as it stands) in the coordinates of
// every node of the neighbour surface s; s is left as it was.
template <class Force>
Eigen::MatrixXd fd_neighbour_coupling(NeighbourSurface& s, Force force) {
  const std::vector<double> base = s.coordinates();
  Eigen::MatrixXd C(force().size(), base.size());
  for (std::size_t k = 0; k < base.size(); ++k) {
    std::vector<double> cp = base, cm = base;
    cp[k] += fd_h;
    cm[k] -= fd_h;
    s.update(cp);
    const Eigen::VectorXd fp = force();
    s.update(cm);
    const Eigen::VectorXd fm = force();
    C.col(k) = (fp - fm) / (2 * fd_h);
  }
  s.update(base);
  return C;
}

// An axisymmetric neighbour: five segments from r = 3 to r = 0, walked towards smaller r (the
// body below), at heights 0.3 bump(); node ids 40, 41, ... with their index in *index.
template <class Bump>
NeighbourSurface bent_polyline(Bump bump, std::map<int, int>* index) {
  std::vector<double> coords;
  std::vector<int> conn, ids;
  for (int i = 0; i <= 5; ++i) {
    coords.insert(coords.end(), {3.0 - 0.6 * i, 0.3 * bump()});
    (*index)[40 + i] = i;
    ids.push_back(40 + i);
    if (i < 5) conn.insert(conn.end(), {i, i + 1});
  }
  return NeighbourSurface(SurfaceKind::axisymmetric, coords, conn, ids);
}

// A neighbour body of cells under its surface (NeighbourSurface::set_cells): the surface nodes
// `top`, a second layer `bottom` below them, and between them one cell per surface element whose
// reference volume is its volume now divided by J0(e): cell e's dilatation J0(e). Node ids are
// 500 + 3 k with their index in *index.
struct LayeredNeighbour {
  std::vector<double> coords;
  std::vector<int> faces, cells, ids;
  std::map<int, int> index;
  std::vector<double> volumes;
  NeighbourSurface surface(SurfaceKind kind) const {
    NeighbourSurface s(kind, coords, faces, ids);
    s.set_cells(cells, volumes);
    return s;
  }
};

inline void number_nodes(LayeredNeighbour* m, int count) {
  for (int k = 0; k < count; ++k) {
    m->ids.push_back(500 + 3 * k);
    m->index[500 + 3 * k] = k;
  }
}

// Hexahedra under an nx x ny quad grid over [0, lx] x [0, ly]: top(x, y) and bottom(x, y) the
// heights of the two layers, outward normal about +z.
template <class Top, class Bottom, class Stretch>
NeighbourSurface quad_layer(int nx, int ny, double lx, double ly, Top top, Bottom bottom, Stretch J0,
                            std::map<int, int>* index) {
  LayeredNeighbour m;
  const int nt = (nx + 1) * (ny + 1);
  for (int layer = 0; layer < 2; ++layer)
    for (int j = 0; j <= ny; ++j)
      for (int i = 0; i <= nx; ++i) {
        const double x = lx * i / nx, y = ly * j / ny;
        m.coords.insert(m.coords.end(), {x, y, layer == 0 ? top(x, y) : bottom(x, y)});
      }
  number_nodes(&m, 2 * nt);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int n0 = j * (nx + 1) + i;
      const std::array<int, 4> q{n0, n0 + 1, n0 + nx + 2, n0 + nx + 1};  // counterclockwise from +z
      m.faces.insert(m.faces.end(), q.begin(), q.end());
      HexCoords x;
      for (int a = 0; a < 8; ++a) {
        const int node = q[a % 4] + (a < 4 ? nt : 0);  // kernel order: the bottom quad first
        m.cells.push_back(node);
        x.col(a) << m.coords[3 * node], m.coords[3 * node + 1], m.coords[3 * node + 2];
      }
      m.volumes.push_back(cell_volume(x).v / J0(static_cast<int>(m.volumes.size())));
    }
  *index = m.index;
  return m.surface(SurfaceKind::quad3d);
}

// Axisymmetric quadrilaterals under a polyline of n segments from r = r_max down to r = 0 (the
// body below), the surface at height top(r), the second layer at bottom(r).
template <class Top, class Bottom, class Stretch>
NeighbourSurface ring_layer(int n, double r_max, Top top, Bottom bottom, Stretch J0, std::map<int, int>* index) {
  LayeredNeighbour m;
  for (int layer = 0; layer < 2; ++layer)
    for (int i = 0; i <= n; ++i) {
      const double r = r_max * (n - i) / n;
      m.coords.insert(m.coords.end(), {r, layer == 0 ? top(r) : bottom(r)});
    }
  number_nodes(&m, 2 * (n + 1));
  for (int i = 0; i < n; ++i) {
    m.faces.insert(m.faces.end(), {i, i + 1});
    // Counterclockwise in (r, z): the bottom edge outwards, then the top edge inwards.
    const std::array<int, 4> q{n + 1 + i + 1, n + 1 + i, i, i + 1};
    AxisymCoords x;
    for (int a = 0; a < 4; ++a) {
      m.cells.push_back(q[a]);
      x.col(a) << m.coords[2 * q[a]], m.coords[2 * q[a] + 1];
    }
    m.volumes.push_back(cell_volume(x).v / J0(i));
  }
  *index = m.index;
  return m.surface(SurfaceKind::axisymmetric);
}

// Coupling blocks collected into a dense matrix over all neighbour dofs (node index by global id).
template <int Rows, class Face>
class DenseCoupling : public CouplingSink<Rows, Face> {
public:
  DenseCoupling(int n_nodes, std::map<int, int> index)
      : C(Eigen::MatrixXd::Zero(Rows, Face::dim * n_nodes)), index_(std::move(index)) {}
  void add(const CouplingBlock<Rows, Face>& b) override {
    elements.push_back(b.element);
    for (int a = 0; a < Face::neighbour_nodes; ++a)
      C.middleCols(Face::dim * index_.at(b.node_ids[a]), Face::dim) += b.block.middleCols(Face::dim * a, Face::dim);
    with_cells += b.n_cells > 0;
    for (int k = 0; k < b.n_cells; ++k)
      for (int a = 0; a < Face::cell_nodes; ++a)
        C.middleCols(Face::dim * index_.at(b.cell_node_ids[k][a]), Face::dim) +=
            b.cell_blocks[k].middleCols(Face::dim * a, Face::dim);
  }
  Eigen::MatrixXd C;
  std::vector<int> elements;
  int with_cells = 0;  // blocks that came with their cell's block

private:
  std::map<int, int> index_;
};

// Flat neighbours at z = 0 over a layer of cells 1 deep, all of dilatation J: 3 x 3 hexahedra over
// [0, 3]^2, 5 rings out to r = 3.
inline NeighbourSurface flat_quad_layer(double J, std::map<int, int>* index) {
  return quad_layer(3, 3, 3.0, 3.0, [](double, double) { return 0.0; }, [](double, double) { return -1.0; },
                    [&](int) { return J; }, index);
}
inline NeighbourSurface flat_ring_layer(double J, std::map<int, int>* index) {
  return ring_layer(5, 3.0, [](double) { return 0.0; }, [](double) { return -1.0; }, [&](int) { return J; }, index);
}

// The neighbours of the coupling tests with the current densities: a wavy layer of 3 x 3
// hexahedra (surface height amplitude) and a bent layer of 5 rings, their lower nodes jiggled and
// their cells' dilatations differing from element to element (J_l changes along the surface).
inline double layer_J0(int e) { return 0.9 + 0.05 * (e % 5); }

inline NeighbourSurface wavy_quad_layer(std::mt19937& rng, double amplitude, std::map<int, int>* index) {
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  const double b0 = u(rng), b1 = u(rng);
  return quad_layer(
      3, 3, 3.0, 3.0,
      [&](double px, double py) { return amplitude * std::sin(1.7 * px + b0) * std::cos(1.3 * py + b1); },
      [&](double px, double py) { return -1.0 + 0.2 * std::cos(2.1 * px + py); }, layer_J0, index);
}

inline NeighbourSurface bent_ring_layer(std::mt19937& rng, std::map<int, int>* index) {
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  std::vector<double> bump(6), dip(6);
  for (int i = 0; i < 6; ++i) bump[i] = 0.3 * u(rng), dip[i] = -1.0 + u(rng);
  auto at = [](const std::vector<double>& v, double r) { return v[static_cast<int>(std::lround(5 - r / 0.6))]; };
  return ring_layer(
      5, 3.0, [&](double r) { return at(bump, r); }, [&](double r) { return at(dip, r); }, layer_J0, index);
}

// The coupling blocks in `sink` against FD of force() over every node of s: each block came with
// its cell's, and at least 3 neighbour elements took part.
template <int Rows, class Face, class Force>
void check_coupling_with_cells(DenseCoupling<Rows, Face>& sink, NeighbourSurface& s, Force force) {
  CHECK(rel_error(sink.C, fd_neighbour_coupling(s, force)) < fd_tol);
  CHECK(sink.with_cells == static_cast<int>(sink.elements.size()));
  std::vector<int> elements = sink.elements;
  std::sort(elements.begin(), elements.end());
  CHECK(std::unique(elements.begin(), elements.end()) - elements.begin() >= 3);
}

}  // namespace cgc::fixtures
