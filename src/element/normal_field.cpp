#include "cgc/element/normal_field.hpp"

#include <algorithm>
#include <array>
#include <cmath>

namespace cgc::element {

namespace {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;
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

// The field's point y(s) of x (v = x - y, n~(s) = nt) as the face candidate c, if c holds none
// yet (found false) or a farther one and n~ does not vanish; whether c holds one now.
bool offer(double s, const Vec2& v, const Vec2& nt, const Vec2& y, bool found, ProjectionCandidate& c) {
  if (!(nt.squaredNorm() > 0) || (found && v.squaredNorm() >= c.dist2)) return found;
  c.feature = Feature::face;
  c.a = 0;
  c.b = 1;
  c.s = s;
  c.xi = Eigen::Vector2d(2 * s - 1, 0);
  c.x_p = embed(y);
  c.dist2 = v.squaredNorm();
  c.cos = v.dot(nt) >= 0 ? 1.0 : -1.0;
  return true;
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
    const Vec2 y = g.a + s * d;
    found = offer(s, x - y, g.na.n + s * m, y, found, c);
  }
  return found;
}

namespace {

// By implicit differentiation of F(s, x, y) = (x - y(s)) x n~(s) = 0 at the root s: given v =
// x - y(s) and n~ with their derivatives at fixed s (V, N: C columns, x's two first, then the
// stencil's nodes) and in s; r = (x - y(s)) . n_p has dr = n_p . dv, since x - y(s) is parallel
// to n_p and d n_p is perpendicular to it.
template <int C>
void field_derivatives(double s, const Vec2& v, const Vec2& nt, const Vec2& dy_ds, const Vec2& dnt_ds,
                       const Eigen::Matrix<double, 2, C>& V, const Eigen::Matrix<double, 2, C>& N,
                       SurfaceProjection& p) {
  using Row = Eigen::Matrix<double, 1, C>;
  using Mat = Eigen::Matrix<double, 2, C>;
  const Eigen::RowVector2d dF_dv(nt(1), -nt(0)), dF_dn(-v(1), v(0));
  const Row dF = dF_dv * V + dF_dn * N;
  const double dF_ds = cross(-dy_ds, nt) + cross(v, dnt_ds);
  const Row ds = -dF / dF_ds;
  const Mat dv = V - dy_ds * ds, dnt = N + dnt_ds * ds;
  const double L = nt.norm();
  const Vec2 n = nt / L;
  const Mat dn = (Mat2::Identity() - n * n.transpose()) * dnt / L;
  const Row dr = n.transpose() * dv;

  constexpr int Y = C - 2;  // the stencil's columns
  p.closest.r = v.dot(n);
  p.closest.n_p = embed(n);
  p.closest.dr_dx = embed(dr.template head<2>().transpose());
  p.closest.dn_dx.setZero();
  p.dr_dy.setZero();
  p.dn_dy.setZero();
  const int k[2] = {0, 2};
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) p.closest.dn_dx(k[i], k[j]) = dn(i, j);
    p.dn_dy.row(k[i]).template head<Y>() = dn.row(i).template tail<Y>();
  }
  p.dr_dy.template head<Y>() = dr.template tail<Y>();
  p.s = s;
  p.ds_dx = embed(ds.template head<2>().transpose());
  p.ds_dy.setZero();
  p.ds_dy.template head<Y>() = ds.template tail<Y>();
}

}  // namespace

void normal_field_derivatives(const Vec3& x3, const NormalFieldSegment& seg, const ProjectionCandidate& c,
                              SurfaceProjection& p) {
  const PlaneSegment g = plane_segment(seg);
  const double s = c.s;
  const Vec2 x = in_plane(x3), d = g.b - g.a, m = g.nb.n - g.na.n;
  Mat2x10 V = Mat2x10::Zero(), N = Mat2x10::Zero();  // dv, dn~ at fixed s
  V.block<2, 2>(0, 0) = Mat2::Identity();
  V.block<2, 2>(0, 2) = -(1 - s) * Mat2::Identity();
  V.block<2, 2>(0, 4) = -s * Mat2::Identity();
  N.block<2, 2>(0, 4) += (1 - s) * g.na.dn;  // n_a: the chord p -> b
  N.block<2, 2>(0, 6) -= (1 - s) * g.na.dn;
  N.block<2, 2>(0, 8) += s * g.nb.dn;  // n_b: the chord a -> q
  N.block<2, 2>(0, 2) -= s * g.nb.dn;
  field_derivatives<10>(s, x - (g.a + s * d), g.na.n + s * m, d, m, V, N, p);
}

namespace {

// The curved segment in the plane with its node normals; the quadratic Lagrange basis in s at
// the nodes s = 0 (a), 1 (b), 1/2 (m), with its derivative.
struct CurvedPlaneSegment {
  Vec2 a, b, m;
  NodeNormal na, nb, nm;
};

CurvedPlaneSegment plane_segment(const CurvedFieldSegment& seg) {
  const Vec2 a = in_plane(seg.a), b = in_plane(seg.b), m = in_plane(seg.m);
  return {a, b, m, node_normal(in_plane(seg.p), m, seg.a_on_axis), node_normal(m, in_plane(seg.q), seg.b_on_axis),
          node_normal(a, b, false)};
}

struct Basis3 {
  double a, b, m, da, db, dm;
};

Basis3 basis(double s) {
  return {(1 - s) * (1 - 2 * s), s * (2 * s - 1), 4 * s * (1 - s), 4 * s - 3, 4 * s - 1, 4 - 8 * s};
}

// At s: v = x - y(s), n~(s) and their derivatives in s.
struct CurvedPoint {
  Vec2 v, nt, dy, dnt;
};

CurvedPoint curved_point(const CurvedPlaneSegment& g, const Vec2& x, double s) {
  const Basis3 L = basis(s);
  return {x - (L.a * g.a + L.b * g.b + L.m * g.m), L.a * g.na.n + L.b * g.nb.n + L.m * g.nm.n,
          L.da * g.a + L.db * g.b + L.dm * g.m, L.da * g.na.n + L.db * g.nb.n + L.dm * g.nm.n};
}

double field_residual(const CurvedPoint& q) { return cross(q.v, q.nt); }
double field_slope(const CurvedPoint& q) { return cross(-q.dy, q.nt) + cross(q.v, q.dnt); }

// The root of F in the bracket [lo, hi] (F(lo) F(hi) < 0): Newton, bisection where it leaves it.
double bracketed_root(const CurvedPlaneSegment& g, const Vec2& x, double lo, double hi, double f_lo) {
  double s = 0.5 * (lo + hi);
  for (int it = 0; it < 60; ++it) {
    const CurvedPoint q = curved_point(g, x, s);
    const double f = field_residual(q), slope = field_slope(q);
    if (f == 0) return s;
    if ((f < 0) == (f_lo < 0)) {
      lo = s;
      f_lo = f;
    } else {
      hi = s;
    }
    double next = slope != 0 ? s - f / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (std::abs(next - s) <= 1e-15) return next;
    s = next;
  }
  return s;
}

}  // namespace

// The quartic's roots in [0, 1] by sign changes of F at 16 samples (a little beyond the ends, so
// that a root at a shared node is found on both segments to roundoff); the nearest point whose
// n~ is not zero wins. The segments of a surface meshed at about r0 are nearly straight over
// the law's range: F has one root there, which the sampling brackets.
bool normal_field_candidate(const Vec3& x3, const CurvedFieldSegment& seg, ProjectionCandidate& c) {
  constexpr int samples = 16;
  constexpr double beyond = 1e-12;
  const CurvedPlaneSegment g = plane_segment(seg);
  const Vec2 x = in_plane(x3);
  auto at = [&](int i) { return -beyond + (1 + 2 * beyond) * i / samples; };
  bool found = false;
  auto take = [&](double s) {
    s = std::clamp(s, 0.0, 1.0);
    const CurvedPoint q = curved_point(g, x, s);
    found = offer(s, q.v, q.nt, x - q.v, found, c);
  };
  double s0 = at(0), f0 = field_residual(curved_point(g, x, s0));
  if (f0 == 0) take(s0);
  for (int i = 1; i <= samples; ++i) {
    const double s1 = at(i), f1 = field_residual(curved_point(g, x, s1));
    if (f1 == 0) take(s1);
    else if ((f0 < 0) != (f1 < 0) && f0 != 0) take(bracketed_root(g, x, s0, s1, f0));
    s0 = s1;
    f0 = f1;
  }
  return found;
}

void normal_field_derivatives(const Vec3& x3, const CurvedFieldSegment& seg, const ProjectionCandidate& c,
                              SurfaceProjection& p) {
  using Mat2x12 = Eigen::Matrix<double, 2, 12>;
  const CurvedPlaneSegment g = plane_segment(seg);
  const Basis3 L = basis(c.s);
  const CurvedPoint q = curved_point(g, in_plane(x3), c.s);
  // Columns: x 0-1, a 2-3, b 4-5, m 6-7, p 8-9, q 10-11.
  Mat2x12 V = Mat2x12::Zero(), N = Mat2x12::Zero();
  V.block<2, 2>(0, 0) = Mat2::Identity();
  V.block<2, 2>(0, 2) = -L.a * Mat2::Identity();
  V.block<2, 2>(0, 4) = -L.b * Mat2::Identity();
  V.block<2, 2>(0, 6) = -L.m * Mat2::Identity();
  N.block<2, 2>(0, 6) += L.a * g.na.dn;  // n_a: the chord p -> m
  N.block<2, 2>(0, 8) -= L.a * g.na.dn;
  N.block<2, 2>(0, 10) += L.b * g.nb.dn;  // n_b: the chord m -> q
  N.block<2, 2>(0, 6) -= L.b * g.nb.dn;
  N.block<2, 2>(0, 4) += L.m * g.nm.dn;  // n_m: the chord a -> b
  N.block<2, 2>(0, 2) -= L.m * g.nm.dn;
  field_derivatives<12>(c.s, q.v, q.nt, q.dy, q.dnt, V, N, p);
}

}  // namespace cgc::element
