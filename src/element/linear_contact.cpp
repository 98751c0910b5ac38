#include "cgc/element/linear_contact.hpp"

#include <cmath>
#include <stdexcept>

#include "cgc/element/face_point.hpp"

namespace cgc::element {

namespace {

// The root g of r(X - g nu) = 0 by Newton from g = 0, r the signed distance of the partner
// surface (`distance`: y -> model::Closest): X - g nu is then on that surface. nu is the axis
// turned to the side the surface faces at X's closest point. No partner when the surface is
// parallel to the axis there, or the line misses it (Newton then cannot settle).
template <class Distance>
AxialPair axial_root(const Vec3& X, const Vec3& axis, Distance&& distance) {
  AxialPair pair;
  const double facing = distance(X).n_p.dot(axis);
  if (!(std::abs(facing) > 1e-12)) return pair;
  const Vec3 nu = facing > 0 ? axis : Vec3(-axis);
  double g = 0;
  constexpr int max_newton = 50;  // a smooth surface settles in a few; a kink in a few more
  for (int it = 0; it < max_newton; ++it) {
    const model::Closest c = distance(X - g * nu);
    const double slope = c.dr_dx.dot(nu);
    if (!(slope > 1e-12)) return pair;  // the line runs along or away from the surface
    const double step = c.r / slope;
    g += step;
    if (std::abs(step) <= 1e-12 * (1 + std::abs(g))) {
      pair.gap = g;
      pair.nu = nu;
      return pair;
    }
  }
  return pair;
}

Vec3 unit_axis(const Vec3& axis) {
  if (!(axis.norm() > 0)) throw std::invalid_argument("linear contact: the contact axis must be a non-zero vector");
  return axis.normalized();
}

// Where a neighbour point moved: u_l(X_p) = sum_b N_b (y_b - Y_b), embedded (r, 0, z) in the
// axisymmetric case; N the neighbour element's shape functions at X_p.
template <class Face>
Vec3 neighbour_displacement(const AxialPair& p, const NeighbourSurface& reference, const NeighbourSurface& current,
                            Eigen::Matrix<double, Face::nodes, 1>* N) {
  if constexpr (Face::dim == 2) *N = LinearEdge::values(LinearEdge::Point(p.at.xi(0)));
  else *N = BilinearQuad::values(p.at.xi);
  const std::array<int, 4>& nodes = reference.element_nodes(p.at.element);
  const std::vector<double>& Y = reference.coordinates();
  const std::vector<double>& y = current.coordinates();
  Vec3 u = Vec3::Zero();
  for (int b = 0; b < Face::nodes; ++b) {
    const int k = Face::dim * nodes[b];
    const Vec3 ub = Face::dim == 2 ? Vec3(y[k] - Y[k], 0, y[k + 1] - Y[k + 1])
                                   : Vec3(y[k] - Y[k], y[k + 1] - Y[k + 1], y[k + 2] - Y[k + 2]);
    u += (*N)(b) * ub;
  }
  return u;
}

// Component c of node b's dofs as an embedded vector index: (r, z) -> 0, 2.
template <class Face>
constexpr int embedded(int c) {
  return Face::dim == 2 ? 2 * c : c;
}

// One quadrature point: g_vec = T(g) (nu . A_ref) nu, f_c += w N^T g_vec; with Linearise::yes
// d g_vec / d x_e = T' (nu . A_ref) nu nu^T dx. Returns T (unset: the point is beyond the cut).
template <class Face>
bool add_point(const FacePoint<Face>& P, const Vec3& x, double w, const AxialPair& pair, double gap,
               const model::InteractionLaw& law, Linearise linearise, FaceContact<Face>& out, PointSink* points,
               model::LawValue* T) {
  if (!(gap < law.cutoff)) return false;
  *T = model::surface_traction(law, gap);
  const double nA = pair.nu.dot(P.A);
  const Vec3 g = T->value * nA * pair.nu;
  out.force.noalias() += w * P.dx.transpose() * g;
  out.total_force -= w * g;
  out.normal_force -= w * T->value * nA;
  ++out.active_points;
  if (points) points->add({x, gap, T->value, pair.nu, -w * nA});
  if (linearise == Linearise::yes) {
    const Eigen::Matrix<double, 1, Face::ndof> dg_dx = pair.nu.transpose() * P.dx;
    out.tangent.noalias() += (w * T->derivative * nA) * (P.dx.transpose() * pair.nu) * dg_dx;
  }
  return true;
}

}  // namespace

AxialPair pair_along_axis(const Vec3& X, const model::RigidObstacle& obstacle, const Vec3& axis) {
  return axial_root(X, unit_axis(axis), [&](const Vec3& y) { return obstacle.closest(y); });
}

AxialPair pair_along_axis(const Vec3& X, const NeighbourSurface& reference, const Vec3& axis) {
  AxialPair pair = axial_root(X, unit_axis(axis), [&](const Vec3& y) { return reference.project(y).closest; });
  if (std::isfinite(pair.gap)) pair.at = reference.project(X - pair.gap * pair.nu);
  return pair;
}

template <class Face>
std::vector<AxialPair> pair_face(const typename Face::Nodes& X, const NeighbourSurface& reference, const Vec3& axis,
                                 int n_gauss) {
  std::vector<AxialPair> pairs;
  for_each_point<Face>(X, n_gauss, [&](const FacePoint<Face>& P, double) {
    pairs.push_back(pair_along_axis(P.x, reference, axis));
  });
  return pairs;
}

template <class Face>
FaceContact<Face> linear_face_contact(const typename Face::Nodes& X, const typename Face::Nodes& x,
                                      const model::InteractionLaw& law, const model::RigidObstacle& obstacle,
                                      const Vec3& axis, int n_gauss, Linearise linearise, PointSink* points) {
  FaceContact<Face> out;
  const typename Face::Nodes u = x - X;
  for_each_point<Face>(X, n_gauss, [&](const FacePoint<Face>& P, double w) {
    const AxialPair pair = pair_along_axis(P.x, obstacle, axis);
    if (!std::isfinite(pair.gap)) return;
    const Vec3 uk = P.dx * Eigen::Map<const Eigen::Matrix<double, Face::ndof, 1>>(u.data());
    model::LawValue T;
    add_point(P, P.x + uk, w, pair, pair.gap + pair.nu.dot(uk), law, linearise, out, points, &T);
  });
  return out;
}

template <class Face>
FaceContact<Face> linear_face_contact(const typename Face::Nodes& X, const typename Face::Nodes& x,
                                      const model::InteractionLaw& law, const std::vector<AxialPair>& pairs,
                                      const NeighbourSurface& reference, const NeighbourSurface& current, int n_gauss,
                                      Linearise linearise, FaceCouplingSink<Face>* coupling, PointSink* points) {
  if (reference.kind() != Face::neighbour_kind || current.kind() != Face::neighbour_kind)
    throw std::invalid_argument("linear_face_contact: the neighbour surface kind must match the face");
  FaceContact<Face> out;
  // The linear theory has no densities' factor: the buffer's force terms stay zero.
  CouplingBuffer<Face::ndof, Face> buffer(coupling, reference);
  const typename Face::Nodes u = x - X;
  std::size_t q = 0;
  for_each_point<Face>(X, n_gauss, [&](const FacePoint<Face>& P, double w) {
    const AxialPair& pair = pairs.at(q++);
    if (!std::isfinite(pair.gap)) return;
    Eigen::Matrix<double, Face::nodes, 1> N;
    const Vec3 ul = neighbour_displacement<Face>(pair, reference, current, &N);
    const Vec3 uk = P.dx * Eigen::Map<const Eigen::Matrix<double, Face::ndof, 1>>(u.data());
    model::LawValue T;
    if (!add_point(P, P.x + uk, w, pair, pair.gap + pair.nu.dot(uk - ul), law, linearise, out, points, &T)) return;
    if (linearise == Linearise::no || !coupling) return;
    // d g_vec / d y_b = -T' (nu . A_ref) nu nu^T N_b: the neighbour's displacement closes the gap.
    auto& block = buffer.block(pair.at);
    const Eigen::Matrix<double, Face::ndof, 1> rows = (w * T.derivative * pair.nu.dot(P.A)) * (P.dx.transpose() * pair.nu);
    for (int b = 0; b < Face::nodes; ++b)
      for (int c = 0; c < Face::dim; ++c) block.col(Face::dim * b + c) -= rows * (N(b) * pair.nu(embedded<Face>(c)));
  });
  if (coupling) buffer.flush();
  return out;
}

template std::vector<AxialPair> pair_face<QuadFace>(const QuadFace::Nodes&, const NeighbourSurface&, const Vec3&, int);
template std::vector<AxialPair> pair_face<AxisymEdge>(const AxisymEdge::Nodes&, const NeighbourSurface&, const Vec3&,
                                                      int);
template FaceContact<QuadFace> linear_face_contact<QuadFace>(const QuadFace::Nodes&, const QuadFace::Nodes&,
                                                             const model::InteractionLaw&, const model::RigidObstacle&,
                                                             const Vec3&, int, Linearise, PointSink*);
template FaceContact<AxisymEdge> linear_face_contact<AxisymEdge>(const AxisymEdge::Nodes&, const AxisymEdge::Nodes&,
                                                                 const model::InteractionLaw&,
                                                                 const model::RigidObstacle&, const Vec3&, int,
                                                                 Linearise, PointSink*);
template FaceContact<AxisymEdge3> linear_face_contact<AxisymEdge3>(const AxisymEdge3::Nodes&, const AxisymEdge3::Nodes&,
                                                                   const model::InteractionLaw&,
                                                                   const model::RigidObstacle&, const Vec3&, int,
                                                                   Linearise, PointSink*);
template FaceContact<QuadFace> linear_face_contact<QuadFace>(const QuadFace::Nodes&, const QuadFace::Nodes&,
                                                             const model::InteractionLaw&,
                                                             const std::vector<AxialPair>&, const NeighbourSurface&,
                                                             const NeighbourSurface&, int, Linearise,
                                                             FaceCouplingSink<QuadFace>*, PointSink*);
template FaceContact<AxisymEdge> linear_face_contact<AxisymEdge>(const AxisymEdge::Nodes&, const AxisymEdge::Nodes&,
                                                                 const model::InteractionLaw&,
                                                                 const std::vector<AxialPair>&,
                                                                 const NeighbourSurface&, const NeighbourSurface&, int,
                                                                 Linearise, FaceCouplingSink<AxisymEdge>*, PointSink*);

}  // namespace cgc::element
