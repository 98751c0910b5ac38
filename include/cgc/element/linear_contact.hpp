#pragma once
// The contact term of the linear theory (-kinematics small), the one Maugis, JKR, DMT and the
// half-space oracle assume: the bodies meet along one fixed axis d (the scene's load direction).
// A point X of body k's reference surface is paired with the point X_p of the neighbour's
// reference surface on the line through X along d; the fixed normal nu = +-d points from the
// neighbour towards body k; the gap is the reference gap plus the jump of the displacements
// along nu,
//     g = (X - X_p) . nu + (u_k(X) - u_l(X_p)) . nu,
// the traction T(g) (E4) acts along nu, and it is integrated over the reference surface
// projected on the plane normal to d: f_c = int N^T T(g) (nu . A_ref) nu dxi.
// The pairing and the geometry never change, so the tangent is T'(g) times constant matrices;
// the densities are the reference ones (J = 1 in the linear theory).
#include <array>
#include <limits>
#include <vector>

#include "cgc/element/contact.hpp"

namespace cgc::element {

// One point's partner along the axis: its reference gap, the fixed normal and (deformable
// neighbour) where it lies on the neighbour's reference surface.
struct AxialPair {
  double gap = std::numeric_limits<double>::infinity();  // infinite: no partner on the axis
  Vec3 nu = Vec3::Zero();
  SurfaceProjection at;  // element, xi, node ids of X_p
};

// The partner of X on a rigid obstacle (at its current position) along `axis`.
AxialPair pair_along_axis(const Vec3& X, const model::RigidObstacle& obstacle, const Vec3& axis);
// The partner of X on a neighbour's reference surface along `axis`.
AxialPair pair_along_axis(const Vec3& X, const NeighbourSurface& reference, const Vec3& axis);
// The partners of every quadrature point of the reference face X (the order of face_contact's).
template <class Face>
std::vector<AxialPair> pair_face(const typename Face::Nodes& X, const NeighbourSurface& reference, const Vec3& axis,
                                 int n_gauss);

// Linear contact of face (reference X, current x) against a rigid obstacle.
template <class Face>
FaceContact<Face> linear_face_contact(const typename Face::Nodes& X, const typename Face::Nodes& x,
                                      const model::InteractionLaw& law, const model::RigidObstacle& obstacle,
                                      const Vec3& axis, int n_gauss, Linearise linearise, PointSink* points = nullptr);

// Instantiated for QuadFace and AxisymEdge; the second-order AxisymEdge3 has this rigid-obstacle
// overload only (contact.hpp).
extern template FaceContact<AxisymEdge3> linear_face_contact<AxisymEdge3>(const AxisymEdge3::Nodes&,
                                                                          const AxisymEdge3::Nodes&,
                                                                          const model::InteractionLaw&,
                                                                          const model::RigidObstacle&, const Vec3&,
                                                                          int, Linearise, PointSink*);

// Linear contact of face (reference X, current x) against a deformable neighbour: `pairs` from
// pair_face on `reference`, `current` the same surface at the current positions.
template <class Face>
FaceContact<Face> linear_face_contact(const typename Face::Nodes& X, const typename Face::Nodes& x,
                                      const model::InteractionLaw& law, const std::vector<AxialPair>& pairs,
                                      const NeighbourSurface& reference, const NeighbourSurface& current, int n_gauss,
                                      Linearise linearise, FaceCouplingSink<Face>* coupling = nullptr,
                                      PointSink* points = nullptr);

}  // namespace cgc::element
