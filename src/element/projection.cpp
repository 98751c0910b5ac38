#include "cgc/element/projection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "cgc/element/shape.hpp"

namespace cgc::element {

namespace {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;
using Candidate = ProjectionCandidate;

constexpr double inf = std::numeric_limits<double>::infinity();

Vec2 in_plane(const Vec3& v) { return {v(0), v(2)}; }
Vec3 embed(const Vec2& v) { return {v(0), 0.0, v(1)}; }
// Outward normal direction of an axisymmetric segment with tangent t (body on the left).
Vec2 rotate_cw(const Vec2& t) { return {t(1), -t(0)}; }

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v(2), v(1), v(2), 0, -v(0), -v(1), v(0), 0;
  return m;
}

// The bilinear patch S(xi) = sum N_a y_a and its tangents a_xi, a_eta at one point.
struct QuadPoint {
  BilinearQuad::Values N;
  BilinearQuad::Gradients dN;  // rows dN_a/dxi, dN_a/deta
  Vec3 S, a1, a2;
};

QuadPoint quad_point(const QuadNodes& y, const Vec2& xi) {
  QuadPoint q;
  q.N = BilinearQuad::values(xi);
  q.dN = BilinearQuad::gradients(xi);
  q.S.setZero();
  q.a1.setZero();
  q.a2.setZero();
  for (int a = 0; a < 4; ++a) {
    q.S += q.N(a) * y[a];
    q.a1 += q.dN(0, a) * y[a];
    q.a2 += q.dN(1, a) * y[a];
  }
  return q;
}

// The constant mixed derivative a_xi,eta of a bilinear patch (a_xi,xi = a_eta,eta = 0).
Vec3 quad_a12(const QuadNodes& y) {
  Vec3 a12 = Vec3::Zero();
  for (int a = 0; a < 4; ++a) a12 += BilinearQuad::twist(a) * y[a];
  return a12;
}

// Hessian of |x - S(xi)|^2 / 2 in xi, with d = x - S.
Mat2 projection_hessian(const QuadPoint& q, const Vec3& d, const Vec3& a12) {
  const double off = q.a1.dot(q.a2) - d.dot(a12);
  Mat2 H;
  H << q.a1.squaredNorm(), off, off, q.a2.squaredNorm();
  return H;
}

// Local Newton for (x - S(xi)) . a_alpha = 0; true if it converges to a minimum inside [-1,1]^2.
bool quad_interior(const Vec3& x, const QuadNodes& y, Vec2& xi) {
  const Vec3 a12 = quad_a12(y);
  xi.setZero();
  bool last = false;  // one more step after the tolerance: quadratic convergence then hits roundoff
  for (int it = 0; it < 30; ++it) {
    const QuadPoint q = quad_point(y, xi);
    const Vec3 d = x - q.S;
    const Mat2 H = projection_hessian(q, d, a12);
    if (!(H(0, 0) > 0 && H.determinant() > 0)) return false;
    const Vec2 step = H.inverse() * Vec2(d.dot(q.a1), d.dot(q.a2));
    xi += step;
    if (xi.cwiseAbs().maxCoeff() > 4) return false;  // far outside: the boundary holds the minimum
    if (last) return xi.cwiseAbs().maxCoeff() <= 1;
    last = step.cwiseAbs().maxCoeff() < 1e-10;
  }
  return false;
}

Vec3 quad_unit_normal(const QuadPoint& q) { return q.a1.cross(q.a2).normalized(); }

template <class Vec>
double side_cos(const Vec& d, const Vec& n) {
  const double rho = d.norm();
  return rho > 0 ? d.dot(n) / rho : 0.0;
}

// Closest point on the boundary of a quad: its four straight edges and its nodes.
Candidate quad_boundary(const Vec3& x, const QuadNodes& y) {
  Candidate c;
  c.dist2 = inf;
  for (int a = 0; a < 4; ++a) {
    const int b = (a + 1) % 4;
    const Vec3 e = y[b] - y[a];
    const double s = std::clamp((x - y[a]).dot(e) / e.squaredNorm(), 0.0, 1.0);
    const Vec3 p = y[a] + s * e;
    const double d2 = (x - p).squaredNorm();
    if (d2 < c.dist2) {
      c.dist2 = d2;
      c.x_p = p;
      c.s = s;
      c.a = a;
      c.b = b;
    }
  }
  if (c.s == 0 || c.s == 1) {
    c.feature = Feature::node;
    c.a = c.b = (c.s == 1) ? c.b : c.a;
    c.s = 0;
  } else {
    c.feature = Feature::edge;
  }
  c.xi = (1 - c.s) * BilinearQuad::node(c.a) + c.s * BilinearQuad::node(c.b);
  c.cos = side_cos<Vec3>(x - c.x_p, quad_unit_normal(quad_point(y, c.xi)));
  return c;
}

Candidate closest_on_segment(const Vec2& x, const Vec2& y0, const Vec2& y1) {
  const Vec2 t = y1 - y0;
  const double s = std::clamp((x - y0).dot(t) / t.squaredNorm(), 0.0, 1.0);
  const Vec2 p = y0 + s * t, d = x - p;
  const Vec2 n = rotate_cw(t).normalized();
  Candidate c;
  c.dist2 = d.squaredNorm();
  c.x_p = embed(p);
  c.xi = Vec2(2 * s - 1, 0);
  if (s > 0 && s < 1) {
    c.feature = Feature::face;
    c.s = s;
    c.cos = d.dot(n) >= 0 ? 1.0 : -1.0;
  } else {
    c.feature = Feature::node;
    c.a = c.b = (s == 1.0) ? 1 : 0;
    c.cos = side_cos(d, n);
  }
  return c;
}

// Interior of a quad: x_p = S(xi*), n_p = element normal, xi* by implicit differentiation of
// (x - S) . a_alpha = 0; r = (x - x_p) . n, so dr/dx = n and dr/dy_a = -N_a n.
void quad_face_derivatives(const Vec3& x, const QuadNodes& y, const Vec2& xi, SurfaceProjection& p) {
  const QuadPoint q = quad_point(y, xi);
  const Vec3 a12 = quad_a12(y), d = x - q.S, at = q.a1.cross(q.a2);
  const double J = at.norm();
  const Vec3 n = at / J;
  const Mat2 Hinv = projection_hessian(q, d, a12).inverse();
  p.closest.r = d.dot(n);
  p.closest.n_p = n;
  p.closest.dr_dx = n;
  const Mat3 P = (Mat3::Identity() - n * n.transpose()) / J;
  const Mat3 A1 = skew(q.a1), A2 = skew(q.a2);
  // d(a_xi x a_eta) = -[a_eta] d a_xi + [a_xi] d a_eta, with d a_xi = a12 d eta + ..., d a_eta = a12 d xi + ...
  const Vec3 u_xi = A1 * a12, u_eta = -A2 * a12;
  Eigen::Matrix<double, 2, 3> g;
  g.row(0) = q.a1.transpose();
  g.row(1) = q.a2.transpose();
  const Eigen::Matrix<double, 2, 3> dxi_dx = Hinv * g;
  p.closest.dn_dx = P * (u_xi * dxi_dx.row(0) + u_eta * dxi_dx.row(1));
  for (int a = 0; a < 4; ++a) {
    g.row(0) = -q.N(a) * q.a1.transpose() + q.dN(0, a) * d.transpose();
    g.row(1) = -q.N(a) * q.a2.transpose() + q.dN(1, a) * d.transpose();
    const Eigen::Matrix<double, 2, 3> dxi_dy = Hinv * g;
    p.dn_dy.block<3, 3>(0, 3 * a) =
        P * (u_xi * dxi_dy.row(0) + u_eta * dxi_dy.row(1) - A2 * q.dN(0, a) + A1 * q.dN(1, a));
    p.dr_dy.segment<3>(3 * a) = -q.N(a) * n.transpose();
  }
}

// Edge or node of a quad: x_p = (1 - s) y_a + s y_b (node: s = 0), n_p = (x - x_p)/r with
// r = sign |x - x_p|; dn_p = (I - n n^T)(dx - dx_p)/r and dr = n . (dx - dx_p).
void quad_edge_derivatives(const Vec3& x, const QuadNodes& y, const Candidate& c, double sign,
                           SurfaceProjection& p) {
  const Vec3 d = x - c.x_p;
  const double r = sign * d.norm();
  if (r == 0) {  // x on the edge itself: n_p is the element normal, its derivative undefined
    p.closest.r = 0;
    p.closest.n_p = p.closest.dr_dx = quad_unit_normal(quad_point(y, c.xi));
    return;
  }
  const Vec3 n = d / r;
  const Mat3 Pn = (Mat3::Identity() - n * n.transpose()) / r;
  p.closest.r = r;
  p.closest.n_p = n;
  p.closest.dr_dx = n;
  if (c.feature == Feature::node) {
    p.closest.dn_dx = Pn;
    p.dn_dy.block<3, 3>(0, 3 * c.a) = -Pn;
    p.dr_dy.segment<3>(3 * c.a) = -n.transpose();
    return;
  }
  const Vec3 e = y[c.b] - y[c.a];
  const double ee = e.squaredNorm();
  const Vec3 e2 = e / ee, qv = (x - y[c.a] - 2 * c.s * e) / ee;  // ds = e2.(dx - dy_a) + qv.(dy_b - dy_a)
  p.closest.dn_dx = Pn * (Mat3::Identity() - e * e2.transpose());
  p.dn_dy.block<3, 3>(0, 3 * c.a) = -Pn * ((1 - c.s) * Mat3::Identity() - e * (e2 + qv).transpose());
  p.dn_dy.block<3, 3>(0, 3 * c.b) = -Pn * (c.s * Mat3::Identity() + e * qv.transpose());
  p.dr_dy.segment<3>(3 * c.a) = -(1 - c.s) * n.transpose();
  p.dr_dy.segment<3>(3 * c.b) = -c.s * n.transpose();
}

// Copies 2D (r, z) derivatives into the (r, 0, z) embedding of SurfaceProjection.
void embed_segment(double r, const Vec2& n, const Mat2& dn_dx, const Eigen::Matrix<double, 1, 4>& dr_dy,
                   const Eigen::Matrix<double, 2, 4>& dn_dy, SurfaceProjection& p) {
  p.closest.r = r;
  p.closest.n_p = embed(n);
  p.closest.dr_dx = embed(n);
  p.closest.dn_dx.setZero();
  const int k[2] = {0, 2};
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) p.closest.dn_dx(k[i], k[j]) = dn_dx(i, j);
    p.dn_dy.row(k[i]).head<4>() = dn_dy.row(i);
  }
  p.dr_dy.head<4>() = dr_dy;
}

// Axisymmetric segment: interior (n_p = rotated tangent, independent of x) or end node.
void segment_derivatives_2d(const Vec2& x, const Vec2& y0, const Vec2& y1, const Candidate& c,
                            double sign, SurfaceProjection& p) {
  Eigen::Matrix<double, 1, 4> dr_dy = Eigen::Matrix<double, 1, 4>::Zero();
  Eigen::Matrix<double, 2, 4> dn_dy = Eigen::Matrix<double, 2, 4>::Zero();
  if (c.feature == Feature::face) {
    const Vec2 t = y1 - y0;
    const double L = t.norm();
    const Vec2 n = rotate_cw(t) / L, th = t / L;
    Mat2 R;
    R << 0, 1, -1, 0;
    const Mat2 dn_dt = R * (Mat2::Identity() - th * th.transpose()) / L;
    dn_dy.leftCols<2>() = -dn_dt;
    dn_dy.rightCols<2>() = dn_dt;
    dr_dy << -(1 - c.s) * n.transpose(), -c.s * n.transpose();
    embed_segment((x - y0).dot(n), n, Mat2::Zero(), dr_dy, dn_dy, p);
    return;
  }
  const Vec2 d = x - in_plane(c.x_p);
  const double r = sign * d.norm();
  if (r == 0) {  // x on the node itself: n_p is the segment normal, its derivative undefined
    const Vec2 n = rotate_cw(y1 - y0).normalized();
    embed_segment(0, n, Mat2::Zero(), dr_dy, dn_dy, p);
    return;
  }
  const Vec2 n = d / r;
  const Mat2 Pn = (Mat2::Identity() - n * n.transpose()) / r;
  dn_dy.middleCols<2>(2 * c.a) = -Pn;
  dr_dy.segment<2>(2 * c.a) = -n.transpose();
  embed_segment(r, n, Pn, dr_dy, dn_dy, p);
}

// The side of the element x lies on: +1 outside (along its outward normal), -1 inside.
double side(const Candidate& c) { return c.cos >= 0 ? 1.0 : -1.0; }

}  // namespace

Candidate quad_candidate(const Vec3& x, const QuadNodes& y) {
  Vec2 xi;
  if (!quad_interior(x, y, xi)) return quad_boundary(x, y);
  const QuadPoint q = quad_point(y, xi);
  Candidate c;
  c.feature = Feature::face;
  c.xi = xi;
  c.x_p = q.S;
  c.dist2 = (x - q.S).squaredNorm();
  c.cos = (x - q.S).dot(quad_unit_normal(q)) >= 0 ? 1.0 : -1.0;
  return c;
}

Candidate segment_candidate(const Vec3& x, const Vec3& y0, const Vec3& y1) {
  return closest_on_segment(in_plane(x), in_plane(y0), in_plane(y1));
}

// Equal distances (to roundoff) happen at shared edges and nodes: there the element seeing x most
// squarely gives the reliable side (at a sharp convex corner the other one may see x behind it).
bool better(const Candidate& c, const Candidate& best) {
  if (c.off_field != best.off_field) return best.off_field;
  const double tol = 1e-12 * (c.dist2 + best.dist2);
  if (c.dist2 < best.dist2 - tol) return true;
  return c.dist2 <= best.dist2 + tol && std::abs(c.cos) > std::abs(best.cos);
}

void quad_derivatives(const Vec3& x, const QuadNodes& y, const Candidate& c, SurfaceProjection& p) {
  p.closest.dn_dx.setZero();
  if (c.feature == Feature::face) quad_face_derivatives(x, y, c.xi, p);
  else quad_edge_derivatives(x, y, c, side(c), p);
}

void segment_derivatives(const Vec3& x, const Vec3& y0, const Vec3& y1, const Candidate& c,
                         SurfaceProjection& p) {
  segment_derivatives_2d(in_plane(x), in_plane(y0), in_plane(y1), c, side(c), p);
}

}  // namespace cgc::element
