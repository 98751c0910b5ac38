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
#include <vector>

#include <Eigen/Dense>

#include "cgc/element/coupling.hpp"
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

// FD of an element's force (eval(x).force) in the element's own dofs, node-major.
template <class Element, class Eval>
Eigen::MatrixXd fd_tangent(const typename Element::Nodes& x, Eval eval) {
  Eigen::MatrixXd K(Element::ndof, Element::ndof);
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

// Coupling blocks collected into a dense matrix over all neighbour dofs (node index by global id).
template <int Rows, class Face>
class DenseCoupling : public CouplingSink<Rows, Face> {
public:
  DenseCoupling(int n_nodes, std::map<int, int> index)
      : C(Eigen::MatrixXd::Zero(Rows, Face::dim * n_nodes)), index_(std::move(index)) {}
  void add(const CouplingBlock<Rows, Face>& b) override {
    elements.push_back(b.element);
    for (int a = 0; a < Face::nodes; ++a)
      C.middleCols(Face::dim * index_.at(b.node_ids[a]), Face::dim) += b.block.middleCols(Face::dim * a, Face::dim);
  }
  Eigen::MatrixXd C;
  std::vector<int> elements;

private:
  std::map<int, int> index_;
};

}  // namespace cgc::fixtures
