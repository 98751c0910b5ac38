#include "cgc/element/contact.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>

#include "cgc/element/face_point.hpp"

namespace cgc::element {

namespace {

// The law at r with the densities' factor 1/(J_k J_l) (MODEL.md §1).
model::LawValue with_densities(const model::LawValue& T, double factor) {
  return {factor * T.value, factor * T.derivative};
}

// One quadrature point of E6: f_c += w N^T g, g = T(r) (n_p . A) n_p = -t_k cos(alpha) da / (w dxi).
// Returns the point's share of f_c.
template <class Face>
typename FaceContact<Face>::Vector add_force(const FacePoint<Face>& p, double w, const model::Closest& c,
                                             const model::LawValue& T, FaceContact<Face>& out, PointSink* points) {
  const double nA = c.n_p.dot(p.A);
  const Vec3 g = T.value * nA * c.n_p;
  const typename FaceContact<Face>::Vector share = w * p.dx.transpose() * g;
  out.force += share;
  out.total_force -= w * g;
  out.normal_force -= w * T.value * nA;
  ++out.active_points;
  if (points) points->add({p.x, c.r, T.value, c.n_p, -w * nA});
  return share;
}

// dg/dx_e = [T' nA n dr_dx^T + T n (A^T dn_dx) + T nA dn_dx] dx/dx_e + T n n^T dA/dx_e.
template <class Face>
void add_tangent(const FacePoint<Face>& p, double w, const model::Closest& c, const model::LawValue& T,
                 FaceContact<Face>& out) {
  const Vec3& n = c.n_p;
  const double nA = n.dot(p.A);
  const Mat3 M = T.derivative * nA * n * c.dr_dx.transpose() +
                 T.value * n * (c.dn_dx.transpose() * p.A).transpose() + T.value * nA * c.dn_dx;
  const Eigen::Matrix<double, 3, Face::ndof> dg = M * p.dx + (T.value * n) * (n.transpose() * p.dA);
  out.tangent.noalias() += w * p.dx.transpose() * dg;
}

// dg/dy = T' nA n dr_dy + T n (A^T dn_dy) + T nA dn_dy, y: the dofs of the projection's stencil.
template <class Face>
void add_coupling(const FacePoint<Face>& p, double w, const SurfaceProjection& s, const model::LawValue& T,
                  Eigen::Matrix<double, Face::ndof, Face::neighbour_ndof>& block) {
  const Vec3& n = s.closest.n_p;
  const double nA = n.dot(p.A);
  const auto dr_dy = s.dr_dy.template leftCols<Face::neighbour_ndof>();
  const auto dn_dy = s.dn_dy.template leftCols<Face::neighbour_ndof>();
  const Eigen::Matrix<double, 3, Face::neighbour_ndof> dg =
      (T.derivative * nA * n) * dr_dy + (T.value * n) * (p.A.transpose() * dn_dy) + T.value * nA * dn_dy;
  block.noalias() += w * p.dx.transpose() * dg;
}

// J_k is one value for the whole face: f_c = f_0 / J_k, so d f_c / d x_cell = -f_c dJ_k^T / J_k.
template <class Face>
void add_own_density_tangent(const FaceCellDilatation<Face>& own, FaceContact<Face>& out) {
  out.cell_tangent.noalias() = (-1 / own.J) * out.force * own.gradient.transpose();
}

// J_k varies along the face: each point's share f_point carries 1 / J_k(point), so
// d f_point / d x_cell = -f_point dJ_k(point)^T / J_k(point).
void add_own_density_tangent(const FaceContact<AxisymEdge3>::Vector& share, double J,
                             const AxisymQ2Vector& dJ, FaceContact<AxisymEdge3>& out) {
  out.cell_tangent.noalias() += (-1 / J) * share * dJ.transpose();
}

}  // namespace

FaceContact<AxisymEdge3> face_contact(const AxisymEdge3::Nodes& X, const AxisymEdge3::Nodes& x,
                                      const ProjectedDilatation& own, const model::InteractionLaw& law,
                                      const model::RigidObstacle& obstacle, int n_gauss, Linearise linearise,
                                      PointSink* points) {
  FaceContact<AxisymEdge3> out;
  const GaussRule& g = gauss_legendre(n_gauss, max_contact_gauss, "face_contact");
  for (int i = 0; i < n_gauss; ++i) {
    const FacePoint<AxisymEdge3> p = face_point(x, g.x[i]);
    const model::Closest c = obstacle.closest(p.x);
    if (c.r >= law.cutoff) continue;  // the law is exactly zero there
    const Eigen::Vector2d X_point = X * QuadraticEdge::values(QuadraticEdge::Point(g.x[i]));
    const double J = own.at(X_point);  // J_l = 1: the obstacle does not deform
    const model::LawValue T = with_densities(model::surface_traction(law, c.r), density_factor(J));
    const auto share = add_force(p, g.w[i], c, T, out, points);
    if (linearise == Linearise::no) continue;
    add_tangent(p, g.w[i], c, T, out);
    add_own_density_tangent(share, J, own.gradient_at(X_point), out);
  }
  return out;
}

template <class Face>
FaceContact<Face> face_contact(const typename Face::Nodes& x, const FaceCellDilatation<Face>& own,
                               const model::InteractionLaw& law, const model::RigidObstacle& obstacle, int n_gauss,
                               Linearise linearise, PointSink* points) {
  FaceContact<Face> out;
  const double density = density_factor(own.J);  // J_l = 1: the obstacle does not deform
  for_each_point<Face>(x, n_gauss, [&](const FacePoint<Face>& p, double w) {
    const model::Closest c = obstacle.closest(p.x);
    if (c.r >= law.cutoff) return;  // the law is exactly zero there
    const model::LawValue T = with_densities(model::surface_traction(law, c.r), density);
    add_force(p, w, c, T, out, points);
    if (linearise == Linearise::yes) add_tangent(p, w, c, T, out);
  });
  if (linearise == Linearise::yes) add_own_density_tangent(own, out);
  return out;
}

namespace {

void require_kind(const NeighbourSurface& neighbour, SurfaceKind kind) {
  if (neighbour.kind() != kind)
    throw std::invalid_argument("face_contact: the neighbour surface kind must match the face "
                                "(quad3d for QuadFace, axisymmetric for AxisymEdge and AxisymEdge3)");
}

// One quadrature point against the neighbour, the face's own density factor 1/J_k there given:
// its share of f_c with the tangent through r, n_p and J_l and the coupling blocks (into buffer,
// if given); nothing beyond the cut-off. hint: the element of the last projection (neighbouring
// points mostly project onto the same one).
template <class Face>
std::optional<typename FaceContact<Face>::Vector> neighbour_point(
    const FacePoint<Face>& p, double w, double own_density, const model::InteractionLaw& law,
    const NeighbourSurface& neighbour, Linearise linearise, CouplingBuffer<Face::ndof, Face>* buffer, int& hint,
    FaceContact<Face>& out, PointSink* points) {
  // With a cut-off the search stops at it: points beyond cost one near-empty grid look-up.
  const std::optional<SurfaceProjection> s = std::isfinite(law.cutoff)
                                                 ? neighbour.project_within(p.x, law.cutoff, hint)
                                                 : neighbour.project(p.x, hint);
  if (!s || s->closest.r >= law.cutoff) return std::nullopt;
  hint = s->element;
  const NeighbourDensity J_l = neighbour.density_at(*s);
  const double density = own_density * density_factor(J_l.J);
  const model::LawValue T = with_densities(model::surface_traction(law, s->closest.r), density);
  const auto share = add_force(p, w, s->closest, T, out, points);
  if (linearise == Linearise::no) return share;
  add_tangent(p, w, s->closest, T, out);
  // J_l along the normal field varies with the projection point: d share / dx through it.
  if (!J_l.dJ_dx.isZero()) out.tangent.noalias() -= (share / J_l.J) * (J_l.dJ_dx.transpose() * p.dx);
  if (!buffer) return share;
  add_coupling(p, w, *s, T, buffer->block(*s));
  buffer->add_density(*s, J_l, share);
  return share;
}

}  // namespace

template <class Face>
FaceContact<Face> face_contact(const typename Face::Nodes& x, const FaceCellDilatation<Face>& own,
                               const model::InteractionLaw& law, const NeighbourSurface& neighbour, int n_gauss,
                               Linearise linearise, FaceCouplingSink<Face>* coupling, PointSink* points) {
  require_kind(neighbour, Face::neighbour_kind);
  if (neighbour.order() != (Face::nodes == 3 ? 2 : 1))
    throw std::invalid_argument("face_contact: the neighbour surface's order must match the face's");
  FaceContact<Face> out;
  CouplingBuffer<Face::ndof, Face> buffer(coupling, neighbour);
  const double own_density = density_factor(own.J);
  int hint = -1;
  for_each_point<Face>(x, n_gauss, [&](const FacePoint<Face>& p, double w) {
    neighbour_point(p, w, own_density, law, neighbour, linearise, coupling ? &buffer : nullptr, hint, out, points);
  });
  if (linearise == Linearise::yes) add_own_density_tangent(own, out);
  if (coupling) buffer.flush();
  return out;
}

FaceContact<AxisymEdge3> face_contact(const AxisymEdge3::Nodes& X, const AxisymEdge3::Nodes& x,
                                      const ProjectedDilatation& own, const model::InteractionLaw& law,
                                      const NeighbourSurface& neighbour, int n_gauss, Linearise linearise,
                                      FaceCouplingSink<AxisymEdge3>* coupling, PointSink* points) {
  require_kind(neighbour, AxisymEdge3::neighbour_kind);
  if (neighbour.order() != 2)
    throw std::invalid_argument("face_contact: a 3-node face meets a neighbour surface of order 2");
  FaceContact<AxisymEdge3> out;
  CouplingBuffer<AxisymEdge3::ndof, AxisymEdge3> buffer(coupling, neighbour);
  const GaussRule& g = gauss_legendre(n_gauss, max_contact_gauss, "face_contact");
  int hint = -1;
  for (int i = 0; i < n_gauss; ++i) {
    const FacePoint<AxisymEdge3> p = face_point(x, g.x[i]);
    const Eigen::Vector2d X_point = X * QuadraticEdge::values(QuadraticEdge::Point(g.x[i]));
    const double J = own.at(X_point);
    const auto share = neighbour_point(p, g.w[i], density_factor(J), law, neighbour, linearise,
                                       coupling ? &buffer : nullptr, hint, out, points);
    if (share && linearise == Linearise::yes) add_own_density_tangent(*share, J, own.gradient_at(X_point), out);
  }
  if (coupling) buffer.flush();
  return out;
}

template FaceContact<QuadFace> face_contact<QuadFace>(const QuadFace::Nodes&, const FaceCellDilatation<QuadFace>&,
                                                      const model::InteractionLaw&, const model::RigidObstacle&, int,
                                                      Linearise, PointSink*);
template FaceContact<AxisymEdge> face_contact<AxisymEdge>(const AxisymEdge::Nodes&, const FaceCellDilatation<AxisymEdge>&,
                                                          const model::InteractionLaw&, const model::RigidObstacle&,
                                                          int, Linearise, PointSink*);
template FaceContact<AxisymEdge3> face_contact<AxisymEdge3>(const AxisymEdge3::Nodes&,
                                                            const FaceCellDilatation<AxisymEdge3>&,
                                                            const model::InteractionLaw&, const model::RigidObstacle&,
                                                            int, Linearise, PointSink*);
template FaceContact<QuadFace> face_contact<QuadFace>(const QuadFace::Nodes&, const FaceCellDilatation<QuadFace>&,
                                                      const model::InteractionLaw&, const NeighbourSurface&, int,
                                                      Linearise, FaceCouplingSink<QuadFace>*, PointSink*);
template FaceContact<AxisymEdge> face_contact<AxisymEdge>(const AxisymEdge::Nodes&, const FaceCellDilatation<AxisymEdge>&,
                                                          const model::InteractionLaw&, const NeighbourSurface&, int,
                                                          Linearise, FaceCouplingSink<AxisymEdge>*, PointSink*);
template FaceContact<AxisymEdge3> face_contact<AxisymEdge3>(const AxisymEdge3::Nodes&,
                                                            const FaceCellDilatation<AxisymEdge3>&,
                                                            const model::InteractionLaw&, const NeighbourSurface&, int,
                                                            Linearise, FaceCouplingSink<AxisymEdge3>*, PointSink*);

}  // namespace cgc::element
