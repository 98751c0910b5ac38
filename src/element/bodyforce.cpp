#include "cgc/element/bodyforce.hpp"

#include <cmath>
#include <stdexcept>

#include "cgc/element/quadrature.hpp"
#include "cgc/element/shape.hpp"

namespace cgc::element {

namespace {

// A quadrature point of the cell: shape functions, embedded position and, once it is known to be
// inside the cut-off, the weighted current volume dv and its derivatives d dv / d x_b (column b).
template <class Cell>
struct CellPoint {
  Eigen::Matrix<double, Cell::dim, 1> xi;
  double w;
  Eigen::Matrix<double, Cell::nodes, 1> N;
  Vec3 x;
  double dv;
  Eigen::Matrix<double, Cell::dim, Cell::nodes> ddv;
};

template <class Cell>
void locate(const typename Cell::Nodes& xe, CellPoint<Cell>& p) {
  p.N = Q1<Cell::dim>::values(p.xi);
  const Eigen::Matrix<double, Cell::dim, 1> y = xe * p.N;
  if constexpr (Cell::dim == 3)
    p.x = y;
  else
    p.x = Vec3(y(0), 0, y(1));
}

// Hexahedron: dv = w det(j), j = dx/dxi; d det(j) / d j = cof(j), so d dv / d x_b = w cof(j) dN_b.
void measure(const HexCell::Nodes& xe, bool derivative, CellPoint<HexCell>& p) {
  const TrilinearHex::Gradients dN = TrilinearHex::gradients(p.xi);
  const Mat3 j = xe * dN.transpose();
  Mat3 cof;
  cof.col(0) = j.col(1).cross(j.col(2));
  cof.col(1) = j.col(2).cross(j.col(0));
  cof.col(2) = j.col(0).cross(j.col(1));
  p.dv = p.w * j.col(0).dot(cof.col(0));
  if (derivative) p.ddv = p.w * cof * dN;
}

// Ring: det F = det(j) / det(J0) * r / R and dV = 2 pi R det(J0) dxi give dv = w 2 pi r det(j),
// j = d(r, z)/dxi; the derivative has the hoop part via r = N . r_e.
void measure(const AxisymCell::Nodes& xe, bool derivative, CellPoint<AxisymCell>& p) {
  const BilinearQuad::Gradients dN = BilinearQuad::gradients(p.xi);
  const Eigen::Matrix2d j = xe * dN.transpose();
  const double det = j.determinant(), r = p.x(0);
  p.dv = p.w * 2 * pi * r * det;
  if (!derivative) return;
  Eigen::Matrix2d cof;
  cof << j(1, 1), -j(1, 0), -j(0, 1), j(0, 0);
  p.ddv = p.w * 2 * pi * r * cof * dN;
  p.ddv.row(0) += p.w * 2 * pi * det * p.N.transpose();
}

// The cell's own components of 3D vectors and matrices (axisymmetric: rows/columns r and z).
template <class Cell, class M>
Eigen::Matrix<double, Cell::dim, M::ColsAtCompileTime> rows(const M& m) {
  if constexpr (Cell::dim == 3) {
    return m;
  } else {
    Eigen::Matrix<double, 2, M::ColsAtCompileTime> out;
    out.row(0) = m.row(0);
    out.row(1) = m.row(2);
    return out;
  }
}

template <class Cell>
Eigen::Matrix<double, Cell::dim, Cell::dim> reduced(const Mat3& m) {
  if constexpr (Cell::dim == 3) {
    return m;
  } else {
    Eigen::Matrix2d out;
    out << m(0, 0), m(0, 2), m(2, 0), m(2, 2);
    return out;
  }
}

// Visits the n^dim Gauss points, direction 0 fastest (consecutive points are neighbours).
template <class Cell, class Visit>
void for_each_point(int n_gauss, Visit&& visit) {
  const GaussRule& g = gauss_legendre(n_gauss, max_body_gauss, "body_contact");
  int total = 1;
  for (int d = 0; d < Cell::dim; ++d) total *= n_gauss;
  CellPoint<Cell> p;
  for (int q = 0; q < total; ++q) {
    p.w = 1;
    for (int d = 0, rest = q; d < Cell::dim; ++d, rest /= n_gauss) {
      p.xi(d) = g.x[rest % n_gauss];
      p.w *= g.w[rest % n_gauss];
    }
    visit(p);
  }
}

// One quadrature point of f_b = - int N^T B n_p dv (E3, E5).
template <class Cell>
void add_force(const CellPoint<Cell>& p, const model::Closest& c, const model::LawValue& B, BodyContact<Cell>& out) {
  const Eigen::Matrix<double, Cell::dim, 1> g = B.value * p.dv * rows<Cell>(c.n_p);
  for (int a = 0; a < Cell::nodes; ++a) out.force.template segment<Cell::dim>(Cell::dim * a) -= p.N(a) * g;
  out.total_force += B.value * p.dv * c.n_p;
  out.normal_force += B.value * p.dv;
  ++out.active_points;
}

// d(B n_p dv)/d x_b = N_b dv (B' n_p dr_dx^T + B dn_dx) + B n_p (d dv / d x_b)^T; f_b takes -N_a of it.
template <class Cell>
void add_tangent(const CellPoint<Cell>& p, const model::Closest& c, const model::LawValue& B, BodyContact<Cell>& out) {
  using Mat = Eigen::Matrix<double, Cell::dim, Cell::dim>;
  const Mat3 M3 = p.dv * (B.derivative * c.n_p * c.dr_dx.transpose() + B.value * c.dn_dx);
  const Mat M = reduced<Cell>(M3);
  const Eigen::Matrix<double, Cell::dim, 1> Bn = B.value * rows<Cell>(c.n_p);
  for (int b = 0; b < Cell::nodes; ++b) {
    const Mat G = p.N(b) * M + Bn * p.ddv.col(b).transpose();
    for (int a = 0; a < Cell::nodes; ++a)
      out.tangent.template block<Cell::dim, Cell::dim>(Cell::dim * a, Cell::dim * b) -= p.N(a) * G;
  }
}

// d(B n_p dv)/dy = dv (B' n_p dr_dy + B dn_dy), y: the neighbour element's node dofs.
template <class Cell>
void add_coupling(const CellPoint<Cell>& p, const SurfaceProjection& s, const model::LawValue& B,
                  Eigen::Matrix<double, Cell::ndof, Cell::Face::ndof>& block) {
  constexpr int nf = Cell::Face::ndof;
  const Eigen::Matrix<double, 3, nf> G3 =
      p.dv * (B.derivative * s.closest.n_p * s.dr_dy.template leftCols<nf>() + B.value * s.dn_dy.template leftCols<nf>());
  const Eigen::Matrix<double, Cell::dim, nf> G = rows<Cell>(G3);
  for (int a = 0; a < Cell::nodes; ++a) block.template middleRows<Cell::dim>(Cell::dim * a) -= p.N(a) * G;
}

// Centre (embedded) and half-diagonal of the nodes' bounding box, which holds the whole cell.
template <class Cell>
std::pair<Vec3, double> bounding_ball(const typename Cell::Nodes& x) {
  const Eigen::Matrix<double, Cell::dim, 1> lo = x.rowwise().minCoeff(), hi = x.rowwise().maxCoeff();
  const Eigen::Matrix<double, Cell::dim, 1> c = 0.5 * (lo + hi);
  const double radius = 0.5 * (hi - lo).norm();
  if constexpr (Cell::dim == 3)
    return {c, radius};
  else
    return {Vec3(c(0), 0, c(1)), radius};
}

}  // namespace

template <class Cell>
BodyContact<Cell> body_contact(const typename Cell::Nodes& x, const model::InteractionLaw& law,
                               const model::RigidObstacle& obstacle, int n_gauss, Linearise linearise) {
  BodyContact<Cell> out;
  const bool lin = linearise == Linearise::yes;
  for_each_point<Cell>(n_gauss, [&](CellPoint<Cell>& p) {
    locate(x, p);
    const model::Closest c = obstacle.closest(p.x);
    if (c.r >= law.cutoff) return;  // the law is exactly zero there: skip before the geometry
    measure(x, lin, p);
    const model::LawValue B = body_force(law, c.r);
    add_force(p, c, B, out);
    if (lin) add_tangent(p, c, B, out);
  });
  return out;
}

template <class Cell>
BodyContact<Cell> body_contact(const typename Cell::Nodes& x, const model::InteractionLaw& law,
                               const NeighbourSurface& neighbour, int n_gauss, Linearise linearise,
                               CellCouplingSink<Cell>* coupling) {
  if (neighbour.kind() != Cell::Face::neighbour_kind)
    throw std::invalid_argument("body_contact: the neighbour surface kind must match the cell "
                                "(quad3d for HexCell, axisymmetric for AxisymCell)");
  BodyContact<Cell> out;
  const bool lin = linearise == Linearise::yes;
  CouplingBuffer<Cell::ndof, typename Cell::Face> buffer(coupling);
  const bool cut = std::isfinite(law.cutoff);
  int hint = -1;  // neighbouring quadrature points mostly project onto the same element
  for_each_point<Cell>(n_gauss, [&](CellPoint<Cell>& p) {
    locate(x, p);
    // With a cut-off the search stops at it: points beyond cost one near-empty grid look-up.
    const std::optional<SurfaceProjection> s =
        cut ? neighbour.project_within(p.x, law.cutoff, hint) : neighbour.project(p.x, hint);
    if (!s || s->closest.r >= law.cutoff) return;
    hint = s->element;
    measure(x, lin, p);
    const model::LawValue B = body_force(law, s->closest.r);
    add_force(p, s->closest, B, out);
    if (!lin) return;
    add_tangent(p, s->closest, B, out);
    if (coupling) add_coupling(p, *s, B, buffer.block(*s));
  });
  if (coupling) buffer.flush();
  return out;
}

template <class Cell>
bool cell_within(const typename Cell::Nodes& x, const model::RigidObstacle& obstacle, double distance) {
  const auto [centre, radius] = bounding_ball<Cell>(x);
  return obstacle.closest(centre).r - radius < distance;
}

template <class Cell>
bool cell_within(const typename Cell::Nodes& x, const NeighbourSurface& neighbour, double distance) {
  if (!std::isfinite(distance)) return true;
  const auto [centre, radius] = bounding_ball<Cell>(x);
  return neighbour.project_within(centre, distance + radius).has_value();
}

template BodyContact<HexCell> body_contact<HexCell>(const HexCell::Nodes&, const model::InteractionLaw&,
                                                    const model::RigidObstacle&, int, Linearise);
template BodyContact<AxisymCell> body_contact<AxisymCell>(const AxisymCell::Nodes&, const model::InteractionLaw&,
                                                          const model::RigidObstacle&, int, Linearise);
template BodyContact<HexCell> body_contact<HexCell>(const HexCell::Nodes&, const model::InteractionLaw&,
                                                    const NeighbourSurface&, int, Linearise,
                                                    CellCouplingSink<HexCell>*);
template BodyContact<AxisymCell> body_contact<AxisymCell>(const AxisymCell::Nodes&, const model::InteractionLaw&,
                                                          const NeighbourSurface&, int, Linearise,
                                                          CellCouplingSink<AxisymCell>*);
template bool cell_within<HexCell>(const HexCell::Nodes&, const model::RigidObstacle&, double);
template bool cell_within<AxisymCell>(const AxisymCell::Nodes&, const model::RigidObstacle&, double);
template bool cell_within<HexCell>(const HexCell::Nodes&, const NeighbourSurface&, double);
template bool cell_within<AxisymCell>(const AxisymCell::Nodes&, const NeighbourSurface&, double);

}  // namespace cgc::element
