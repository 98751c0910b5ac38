#include "cgc/element/normal_field.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace cgc::element {

namespace {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;
using Row10 = Eigen::Matrix<double, 1, 10>;
using Mat2x10 = Eigen::Matrix<double, 2, 10>;

Vec2 in_plane(const Vec3& v) { return {v(0), v(2)}; }
Vec3 embed(const Vec2& v) { return {v(0), 0.0, v(1)}; }
double cross(const Vec2& u, const Vec2& v) { return u(0) * v(1) - u(1) * v(0); }

// The outward normal of a tangent t (body on the left), as a matrix: rotate_cw(t) = R t.
const Mat2& rotation() {
  static const Mat2 R = (Mat2() << 0, 1, -1, 0).finished();
  return R;
}

// A node's normal: the chord from the node before it to the node after it, rotated outward; on
// the axis the mirrored surface's, along z (constant). dn is d n / d (chord end) = -d n / d
// (chord start).
struct NodeNormal {
  Vec2 n;
  Mat2 dn = Mat2::Zero();
};

NodeNormal node_normal(const Vec2& from, const Vec2& to, bool on_axis) {
  const Vec2 chord = to - from;
  const Vec2 t = rotation() * chord;
  const double L = t.norm();
  NodeNormal nn{t / L};
  if (on_axis) {
    nn.n = Vec2(0.0, nn.n(1) >= 0 ? 1.0 : -1.0);
    return nn;
  }
  nn.dn = (Mat2::Identity() - nn.n * nn.n.transpose()) * rotation() / L;
  return nn;
}

// The segment in the plane with its two node normals. Stencil columns (of the 10 derivative
// columns): x 0-1, a 2-3, b 4-5, p 6-7, q 8-9.
struct PlaneSegment {
  Vec2 a, b;
  NodeNormal na, nb;
};

PlaneSegment plane_segment(const NormalFieldSegment& seg) {
  const Vec2 a = in_plane(seg.a), b = in_plane(seg.b), p = in_plane(seg.p), q = in_plane(seg.q);
  return {a, b, node_normal(p, b, seg.a_on_axis), node_normal(a, q, seg.b_on_axis)};
}

// Roots of c0 + c1 s + c2 s^2 in [0, 1] (to roundoff, then clamped).
int unit_roots(double c0, double c1, double c2, std::array<double, 2>& s) {
  constexpr double tol = 1e-12;
  int n = 0;
  auto keep = [&](double t) {
    if (t >= -tol && t <= 1 + tol) s[n++] = std::clamp(t, 0.0, 1.0);
  };
  const double scale = std::abs(c0) + std::abs(c1) + std::abs(c2);
  if (std::abs(c2) <= 1e-14 * scale) {
    if (c1 != 0) keep(-c0 / c1);
    return n;
  }
  const double disc = c1 * c1 - 4 * c2 * c0;
  if (disc < 0) return n;
  const double k = -0.5 * (c1 + std::copysign(std::sqrt(disc), c1));  // no cancellation
  if (k != 0) keep(c0 / k);
  keep(k / c2);
  return n;
}

}  // namespace

bool normal_field_candidate(const Vec3& x3, const NormalFieldSegment& seg, ProjectionCandidate& c) {
  const PlaneSegment g = plane_segment(seg);
  const Vec2 x = in_plane(x3), w = x - g.a, d = g.b - g.a, m = g.nb.n - g.na.n;
  std::array<double, 2> roots{};
  const int n = unit_roots(cross(w, g.na.n), cross(w, m) - cross(d, g.na.n), -cross(d, m), roots);
  bool found = false;
  for (int i = 0; i < n; ++i) {
    const double s = roots[i];
    const Vec2 y = g.a + s * d, v = x - y, nt = g.na.n + s * m;
    if (!(nt.squaredNorm() > 0)) continue;
    if (found && v.squaredNorm() >= c.dist2) continue;
    found = true;
    c.feature = Feature::face;
    c.a = 0;
    c.b = 1;
    c.s = s;
    c.xi = Eigen::Vector2d(2 * s - 1, 0);
    c.x_p = embed(y);
    c.dist2 = v.squaredNorm();
    c.cos = v.dot(nt) >= 0 ? 1.0 : -1.0;
  }
  return found;
}

// By implicit differentiation of F(s, x, y) = (x - y(s)) x n~(s) = 0; r = (x - y(s)) . n_p has
// dr = n_p . dv, since x - y(s) is parallel to n_p and d n_p is perpendicular to it.
void normal_field_derivatives(const Vec3& x3, const NormalFieldSegment& seg, const ProjectionCandidate& c,
                              SurfaceProjection& p) {
  const PlaneSegment g = plane_segment(seg);
  const double s = c.s;
  const Vec2 x = in_plane(x3), d = g.b - g.a, m = g.nb.n - g.na.n;
  const Vec2 v = x - (g.a + s * d), nt = g.na.n + s * m;
  Mat2x10 V = Mat2x10::Zero(), N = Mat2x10::Zero();  // dv, dn~ at fixed s
  V.block<2, 2>(0, 0) = Mat2::Identity();
  V.block<2, 2>(0, 2) = -(1 - s) * Mat2::Identity();
  V.block<2, 2>(0, 4) = -s * Mat2::Identity();
  N.block<2, 2>(0, 4) += (1 - s) * g.na.dn;  // n_a: the chord p -> b
  N.block<2, 2>(0, 6) -= (1 - s) * g.na.dn;
  N.block<2, 2>(0, 8) += s * g.nb.dn;  // n_b: the chord a -> q
  N.block<2, 2>(0, 2) -= s * g.nb.dn;
  const Eigen::RowVector2d dF_dv(nt(1), -nt(0)), dF_dn(-v(1), v(0));
  const Row10 dF = dF_dv * V + dF_dn * N;
  const double dF_ds = cross(-d, nt) + cross(v, m);
  const Row10 ds = -dF / dF_ds;
  const Mat2x10 dv = V - d * ds, dnt = N + m * ds;
  const double L = nt.norm();
  const Vec2 n = nt / L;
  const Mat2x10 dn = (Mat2::Identity() - n * n.transpose()) * dnt / L;
  const Row10 dr = n.transpose() * dv;

  p.closest.r = v.dot(n);
  p.closest.n_p = embed(n);
  p.closest.dr_dx = embed(dr.head<2>().transpose());
  p.closest.dn_dx.setZero();
  p.dr_dy.setZero();
  p.dn_dy.setZero();
  const int k[2] = {0, 2};
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) p.closest.dn_dx(k[i], k[j]) = dn(i, j);
    p.dn_dy.row(k[i]).head<8>() = dn.row(i).tail<8>();
  }
  p.dr_dy.head<8>() = dr.tail<8>();
  p.s = s;
  p.ds_dx = embed(ds.head<2>().transpose());
  p.ds_dy.setZero();
  p.ds_dy.head<8>() = ds.tail<8>();
}

}  // namespace cgc::element
