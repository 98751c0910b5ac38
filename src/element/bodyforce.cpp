#include "cgc/element/bodyforce.hpp"

#include <cmath>
#include <stdexcept>

#include "cgc/element/dilatation.hpp"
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

// The weighted current volume dv = w dv/dxi at the point and its derivative (dilatation.hpp).
template <class Cell>
void measure(const typename Cell::Nodes& xe, bool derivative, CellPoint<Cell>& p) {
  const VolumeDensity<Cell::dim> d = volume_density(xe, p.xi, derivative);
  p.dv = p.w * d.dv;
  if (derivative) p.ddv = p.w * d.gradient;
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

// The law at r with the densities' factor 1/(J_k J_l) (MODEL.md §1).
model::LawValue with_densities(const model::LawValue& B, double factor) {
  return {factor * B.value, factor * B.derivative};
}

// One quadrature point of f_b = - int N^T B n_p dv (E3, E5); returns the point's share of f_b.
template <class Cell>
typename BodyContact<Cell>::Vector add_force(const CellPoint<Cell>& p, const model::Closest& c,
                                             const model::LawValue& B, BodyContact<Cell>& out) {
  const Eigen::Matrix<double, Cell::dim, 1> g = B.value * p.dv * rows<Cell>(c.n_p);
  typename BodyContact<Cell>::Vector share;
  for (int a = 0; a < Cell::nodes; ++a) share.template segment<Cell::dim>(Cell::dim * a) = -p.N(a) * g;
  out.force += share;
  out.total_force += B.value * p.dv * c.n_p;
  out.normal_force += B.value * p.dv;
  ++out.active_points;
  return share;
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

// J_l along the normal field varies with the point x = N_b x_b: d share / d x_b = -share dJ_l/dx N_b / J_l.
template <class Cell>
void add_field_density_tangent(const CellPoint<Cell>& p, const NeighbourDensity& J_l,
                               const typename BodyContact<Cell>::Vector& share, BodyContact<Cell>& out) {
  const Eigen::Matrix<double, 1, Cell::dim> dJ = rows<Cell>(J_l.dJ_dx).transpose();
  for (int b = 0; b < Cell::nodes; ++b)
    out.tangent.template middleCols<Cell::dim>(Cell::dim * b).noalias() -= (p.N(b) / J_l.J) * share * dJ;
}

// d(B n_p dv)/dy = dv (B' n_p dr_dy + B dn_dy), y: the dofs of the projection's stencil.
template <class Cell>
void add_coupling(const CellPoint<Cell>& p, const SurfaceProjection& s, const model::LawValue& B,
                  Eigen::Matrix<double, Cell::ndof, Cell::Face::neighbour_ndof>& block) {
  constexpr int nf = Cell::Face::neighbour_ndof;
  const Eigen::Matrix<double, 3, nf> G3 =
      p.dv * (B.derivative * s.closest.n_p * s.dr_dy.template leftCols<nf>() + B.value * s.dn_dy.template leftCols<nf>());
  const Eigen::Matrix<double, Cell::dim, nf> G = rows<Cell>(G3);
  for (int a = 0; a < Cell::nodes; ++a) block.template middleRows<Cell::dim>(Cell::dim * a) -= p.N(a) * G;
}

// J_k is one value for the whole cell: f_b = f_0 / J_k, so d f_b / d x_e gains -f_b dJ_k^T / J_k.
template <class Cell>
void add_own_density_tangent(const CellDilatation<Cell>& own, BodyContact<Cell>& out) {
  out.tangent.noalias() -= (1 / own.J) * out.force * own.gradient.transpose();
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
BodyContact<Cell> body_contact(const typename Cell::Nodes& x, const CellDilatation<Cell>& own,
                               const model::InteractionLaw& law, const model::RigidObstacle& obstacle, int n_gauss,
                               Linearise linearise) {
  BodyContact<Cell> out;
  const bool lin = linearise == Linearise::yes;
  const double density = density_factor(own.J);  // J_l = 1: the obstacle does not deform
  for_each_point<Cell>(n_gauss, [&](CellPoint<Cell>& p) {
    locate(x, p);
    const model::Closest c = obstacle.closest(p.x);
    if (c.r >= law.cutoff) return;  // the law is exactly zero there: skip before the geometry
    measure(x, lin, p);
    const model::LawValue B = with_densities(body_force(law, c.r), density);
    add_force(p, c, B, out);
    if (lin) add_tangent(p, c, B, out);
  });
  if (lin) add_own_density_tangent(own, out);
  return out;
}

template <class Cell>
BodyContact<Cell> body_contact(const typename Cell::Nodes& x, const CellDilatation<Cell>& own,
                               const model::InteractionLaw& law, const NeighbourSurface& neighbour, int n_gauss,
                               Linearise linearise, CellCouplingSink<Cell>* coupling) {
  if (neighbour.kind() != Cell::Face::neighbour_kind)
    throw std::invalid_argument("body_contact: the neighbour surface kind must match the cell "
                                "(quad3d for HexCell, axisymmetric for AxisymCell)");
  BodyContact<Cell> out;
  const bool lin = linearise == Linearise::yes;
  CouplingBuffer<Cell::ndof, typename Cell::Face> buffer(coupling, neighbour);
  const bool cut = std::isfinite(law.cutoff);
  const double own_density = density_factor(own.J);
  int hint = -1;  // neighbouring quadrature points mostly project onto the same element
  for_each_point<Cell>(n_gauss, [&](CellPoint<Cell>& p) {
    locate(x, p);
    // With a cut-off the search stops at it: points beyond cost one near-empty grid look-up.
    const std::optional<SurfaceProjection> s =
        cut ? neighbour.project_within(p.x, law.cutoff, hint) : neighbour.project(p.x, hint);
    if (!s || s->closest.r >= law.cutoff) return;
    hint = s->element;
    measure(x, lin, p);
    const NeighbourDensity J_l = neighbour.density_at(*s);
    const double density = own_density * density_factor(J_l.J);
    const model::LawValue B = with_densities(body_force(law, s->closest.r), density);
    const auto share = add_force(p, s->closest, B, out);
    if (!lin) return;
    add_tangent(p, s->closest, B, out);
    if (!J_l.dJ_dx.isZero()) add_field_density_tangent(p, J_l, share, out);
    if (!coupling) return;
    add_coupling(p, *s, B, buffer.block(*s));
    buffer.add_density(*s, J_l, share);
  });
  if (lin) add_own_density_tangent(own, out);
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

template BodyContact<HexCell> body_contact<HexCell>(const HexCell::Nodes&, const CellDilatation<HexCell>&,
                                                    const model::InteractionLaw&, const model::RigidObstacle&, int,
                                                    Linearise);
template BodyContact<AxisymCell> body_contact<AxisymCell>(const AxisymCell::Nodes&, const CellDilatation<AxisymCell>&,
                                                          const model::InteractionLaw&, const model::RigidObstacle&,
                                                          int, Linearise);
template BodyContact<HexCell> body_contact<HexCell>(const HexCell::Nodes&, const CellDilatation<HexCell>&,
                                                    const model::InteractionLaw&, const NeighbourSurface&, int,
                                                    Linearise, CellCouplingSink<HexCell>*);
template BodyContact<AxisymCell> body_contact<AxisymCell>(const AxisymCell::Nodes&, const CellDilatation<AxisymCell>&,
                                                          const model::InteractionLaw&, const NeighbourSurface&, int,
                                                          Linearise, CellCouplingSink<AxisymCell>*);
template bool cell_within<HexCell>(const HexCell::Nodes&, const model::RigidObstacle&, double);
template bool cell_within<AxisymCell>(const AxisymCell::Nodes&, const model::RigidObstacle&, double);
template bool cell_within<HexCell>(const HexCell::Nodes&, const NeighbourSurface&, double);
template bool cell_within<AxisymCell>(const AxisymCell::Nodes&, const NeighbourSurface&, double);

}  // namespace cgc::element
