#pragma once
// A contact face's quadrature point (E6): its position x, its area vector A (outward,
// cos(alpha) da = -n_p . A dxi) and their derivatives in the face's node dofs, for the face kinds
// of contact.hpp. Shared by the finite-strain kernel (contact.cpp, on the current face)
// and the linear one (linear_contact.cpp, on the reference face).
#include <Eigen/Dense>

#include "cgc/core/math.hpp"
#include "cgc/element/contact.hpp"
#include "cgc/element/quadrature.hpp"
#include "cgc/element/shape.hpp"
#include "cgc/element/shape_q2.hpp"

namespace cgc::element {

namespace face_detail {

inline Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v(2), v(1), v(2), 0, -v(0), -v(1), v(0), 0;
  return m;
}

// A face quadrature point: position, area vector A (cos(alpha) da = -n_p . A dxi) and their
// derivatives in the face's node dofs.
template <class Face>
struct FacePoint {
  Vec3 x, A;
  Eigen::Matrix<double, 3, Face::ndof> dx, dA;
};

inline FacePoint<QuadFace> face_point(const QuadFace::Nodes& xe, double xi, double eta) {
  const BilinearQuad::Point at(xi, eta);
  const BilinearQuad::Values N = BilinearQuad::values(at);
  const BilinearQuad::Gradients dN = BilinearQuad::gradients(at);
  FacePoint<QuadFace> p;
  p.x.setZero();
  Vec3 a1 = Vec3::Zero(), a2 = Vec3::Zero();
  for (int a = 0; a < 4; ++a) {
    p.x += N(a) * xe.col(a);
    a1 += dN(0, a) * xe.col(a);
    a2 += dN(1, a) * xe.col(a);
  }
  p.A = a1.cross(a2);
  const Mat3 S1 = skew(a1), S2 = skew(a2);
  for (int a = 0; a < 4; ++a) {
    p.dx.block<3, 3>(0, 3 * a) = N(a) * Mat3::Identity();
    p.dA.block<3, 3>(0, 3 * a) = -dN(0, a) * S2 + dN(1, a) * S1;  // d(a1 x a2)
  }
  return p;
}

// An axisymmetric edge of any order with the 1D shape functions Shape (nodes in the edge's order):
// x = sum N_a x_a, t = sum dN_a x_a, A = 2 pi r(xi) (t_z, 0, -t_r).
template <class Face, class Shape>
FacePoint<Face> axisym_face_point(const typename Face::Nodes& xe, double xi) {
  const typename Shape::Point at(xi);
  const typename Shape::Values N = Shape::values(at);
  const typename Shape::Gradients dN = Shape::gradients(at);
  Eigen::Vector2d X = Eigen::Vector2d::Zero(), t = Eigen::Vector2d::Zero();
  for (int a = 0; a < Face::nodes; ++a) {
    X += N(a) * xe.col(a);
    t += dN(a) * xe.col(a);
  }
  const Vec3 m(t(1), 0, -t(0));  // outward (t_z, -t_r), embedded
  FacePoint<Face> p;
  p.x = Vec3(X(0), 0, X(1));
  p.A = 2 * pi * X(0) * m;
  p.dx.setZero();
  for (int a = 0; a < Face::nodes; ++a) {
    p.dx(0, 2 * a) = N(a);
    p.dx(2, 2 * a + 1) = N(a);
    p.dA.col(2 * a) = 2 * pi * (N(a) * m + X(0) * dN(a) * Vec3(0, 0, -1));  // via r_x and t_r
    p.dA.col(2 * a + 1) = 2 * pi * X(0) * dN(a) * Vec3(1, 0, 0);          // via t_z
  }
  return p;
}

inline FacePoint<AxisymEdge> face_point(const AxisymEdge::Nodes& xe, double xi) {
  return axisym_face_point<AxisymEdge, LinearEdge>(xe, xi);
}

inline FacePoint<AxisymEdge3> face_point(const AxisymEdge3::Nodes& xe, double xi) {
  return axisym_face_point<AxisymEdge3, QuadraticEdge>(xe, xi);
}

template <class Face, class Visit>
void for_each_point(const typename Face::Nodes& xe, int n_gauss, Visit&& visit) {
  const GaussRule& g = gauss_legendre(n_gauss, max_contact_gauss, "face_contact");
  if constexpr (Face::dim == 3) {
    for (int i = 0; i < n_gauss; ++i)
      for (int j = 0; j < n_gauss; ++j) visit(face_point(xe, g.x[i], g.x[j]), g.w[i] * g.w[j]);
  } else {
    for (int i = 0; i < n_gauss; ++i) visit(face_point(xe, g.x[i]), g.w[i]);
  }
}

}  // namespace face_detail

using face_detail::FacePoint;
using face_detail::face_point;
using face_detail::for_each_point;

}  // namespace cgc::element
