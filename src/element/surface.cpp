#include "cgc/element/surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "cgc/element/shape.hpp"

namespace cgc::element {

struct NeighbourSurface::Candidate {
  double dist2 = 0;  // |x - x_p|^2
  double cos = 0;    // (x - x_p) . n_e / |x - x_p|: sign = side, size breaks ties at edges/nodes
  int element = -1;
  Feature feature = Feature::face;
  int a = 0, b = 0;  // local nodes of the edge from a to b, or the node a
  double s = 0;      // edge parameter from a (0) to b (1)
  Eigen::Vector2d xi = Eigen::Vector2d::Zero();
  Vec3 x_p = Vec3::Zero();
};

namespace {

using Vec2 = Eigen::Vector2d;
using Mat2 = Eigen::Matrix2d;
using Quad = std::array<Vec3, 4>;
using Candidate = NeighbourSurface::Candidate;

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

QuadPoint quad_point(const Quad& y, const Vec2& xi) {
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
Vec3 quad_a12(const Quad& y) {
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
bool quad_interior(const Vec3& x, const Quad& y, Vec2& xi) {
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
Candidate quad_boundary(const Vec3& x, const Quad& y) {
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
  const int a = c.a, b = c.b;
  auto corner = [](int node, int d) { return BilinearQuad::corner(node, d); };
  c.xi = Vec2((1 - c.s) * corner(a, 0) + c.s * corner(b, 0), (1 - c.s) * corner(a, 1) + c.s * corner(b, 1));
  c.cos = side_cos<Vec3>(x - c.x_p, quad_unit_normal(quad_point(y, c.xi)));
  return c;
}

Candidate quad_candidate(const Vec3& x, const Quad& y) {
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

Candidate segment_candidate(const Vec2& x, const Vec2& y0, const Vec2& y1) {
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

// Equal distances (to roundoff) happen at shared edges and nodes: there the element seeing x most
// squarely gives the reliable side (at a sharp convex corner the other one may see x behind it).
bool better(const Candidate& c, const Candidate& best) {
  const double tol = 1e-12 * (c.dist2 + best.dist2);
  if (c.dist2 < best.dist2 - tol) return true;
  return c.dist2 <= best.dist2 + tol && std::abs(c.cos) > std::abs(best.cos);
}

// Interior of a quad: x_p = S(xi*), n_p = element normal, xi* by implicit differentiation of
// (x - S) . a_alpha = 0; r = (x - x_p) . n, so dr/dx = n and dr/dy_a = -N_a n.
void quad_face_derivatives(const Vec3& x, const Quad& y, const Vec2& xi, SurfaceProjection& p) {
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
void quad_edge_derivatives(const Vec3& x, const Quad& y, const Candidate& c, double sign,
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
void segment_derivatives(const Vec2& x, const Vec2& y0, const Vec2& y1, const Candidate& c,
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

double box_distance2(const Vec3& x, const Vec3& lo, const Vec3& hi) {
  return (lo - x).cwiseMax(x - hi).cwiseMax(0.0).squaredNorm();
}

}  // namespace

NeighbourSurface::NeighbourSurface(SurfaceKind kind, std::vector<double> coords,
                                   std::vector<int> connectivity, std::vector<int> global_ids)
    : kind_(kind), global_ids_(std::move(global_ids)) {
  const int npe = nodes_per_element();
  const std::size_t dpn = dofs_per_node();
  if (coords.size() % dpn != 0 || coords.empty())
    throw std::invalid_argument("NeighbourSurface: coords must hold " + std::to_string(dpn) +
                                " values per node, got " + std::to_string(coords.size()));
  const int nn = static_cast<int>(coords.size() / dpn);
  if (static_cast<int>(global_ids_.size()) != nn)
    throw std::invalid_argument("NeighbourSurface: global_ids must have one entry per node (" +
                                std::to_string(nn) + "), got " + std::to_string(global_ids_.size()));
  if (connectivity.empty() || connectivity.size() % npe != 0)
    throw std::invalid_argument("NeighbourSurface: connectivity must hold " + std::to_string(npe) +
                                " node indices per element, got " + std::to_string(connectivity.size()));
  for (int v : connectivity)
    if (v < 0 || v >= nn)
      throw std::invalid_argument("NeighbourSurface: connectivity entries must be in [0, " +
                                  std::to_string(nn) + "), got " + std::to_string(v));
  elements_.resize(connectivity.size() / npe);
  for (std::size_t e = 0; e < elements_.size(); ++e)
    for (int a = 0; a < 4; ++a) elements_[e][a] = a < npe ? connectivity[npe * e + a] : -1;
  update(coords);
}

void NeighbourSurface::update(const std::vector<double>& coords) {
  const int dpn = dofs_per_node();
  if (!nodes_.empty() && coords.size() != coords_.size())
    throw std::invalid_argument("NeighbourSurface::update: coords must have " +
                                std::to_string(coords_.size()) + " values, got " +
                                std::to_string(coords.size()));
  coords_ = coords;
  nodes_.resize(coords.size() / dpn);
  for (std::size_t i = 0; i < nodes_.size(); ++i)
    nodes_[i] = dpn == 2 ? Vec3(coords[2 * i], 0.0, coords[2 * i + 1])
                         : Vec3(coords[3 * i], coords[3 * i + 1], coords[3 * i + 2]);
  build_grid();
}

// A uniform grid of cells about one element across; each element is listed once, in the cell of
// its bounding-box centre (the box holds the bilinear patch: its shape functions are
// non-negative), and reaches at most `pad` beyond that cell.
void NeighbourSurface::build_grid() {
  const int ne = n_elements(), npe = nodes_per_element();
  boxes_.resize(ne);
  Vec3 lo = Vec3::Constant(inf), hi = Vec3::Constant(-inf);
  grid_.pad.setZero();
  double mean_size = 0;
  for (int e = 0; e < ne; ++e) {
    Box& b = boxes_[e];
    b.lo = b.hi = nodes_[elements_[e][0]];
    for (int a = 1; a < npe; ++a) {
      b.lo = b.lo.cwiseMin(nodes_[elements_[e][a]]);
      b.hi = b.hi.cwiseMax(nodes_[elements_[e][a]]);
    }
    if (!((b.hi - b.lo).maxCoeff() > 0))
      throw std::invalid_argument("NeighbourSurface: element " + std::to_string(e) + " has all its nodes at one point");
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
    grid_.pad = grid_.pad.cwiseMax(0.5 * (b.hi - b.lo));
    mean_size += (b.hi - b.lo).maxCoeff() / ne;
  }
  const Vec3 ext = hi - lo;
  double h = std::max(mean_size, 1e-12 * ext.maxCoeff());
  if (!(h > 0)) h = 1;
  auto cells = [&](int a) { return ext(a) > 0 ? std::max(1, static_cast<int>(std::ceil(ext(a) / h))) : 1; };
  // A flat or curved surface fills few cells of its box: cap the cell count at a few per element.
  while (static_cast<double>(cells(0)) * cells(1) * cells(2) > 4.0 * ne + 64) h *= 1.25;
  grid_.lo = lo;
  for (int a = 0; a < 3; ++a) {
    grid_.n[a] = cells(a);
    grid_.h(a) = grid_.n[a] > 1 ? ext(a) / grid_.n[a] : std::max(ext(a), 1.0);
  }
  const int ncell = grid_.n[0] * grid_.n[1] * grid_.n[2];
  std::vector<int> cell_of(ne);
  grid_.start.assign(ncell + 1, 0);
  for (int e = 0; e < ne; ++e) {
    cell_of[e] = grid_.cell(0.5 * (boxes_[e].lo + boxes_[e].hi));
    ++grid_.start[cell_of[e] + 1];
  }
  for (int c = 0; c < ncell; ++c) grid_.start[c + 1] += grid_.start[c];
  std::vector<int> fill(grid_.start.begin(), grid_.start.end() - 1);
  grid_.items.resize(ne);
  for (int e = 0; e < ne; ++e) grid_.items[fill[cell_of[e]]++] = e;
}

std::array<int, 3> NeighbourSurface::Grid::index(const Vec3& x) const {
  std::array<int, 3> c{};
  for (int a = 0; a < 3; ++a) c[a] = std::clamp(static_cast<int>(std::floor((x(a) - lo(a)) / h(a))), 0, n[a] - 1);
  return c;
}

int NeighbourSurface::Grid::cell(const Vec3& x) const {
  const std::array<int, 3> c = index(x);
  return (c[0] * n[1] + c[1]) * n[2] + c[2];
}

NeighbourSurface::Candidate NeighbourSurface::candidate(const Vec3& x, int e) const {
  const auto& el = elements_[e];
  Candidate c;
  if (kind_ == SurfaceKind::axisymmetric) {
    c = segment_candidate(in_plane(x), in_plane(nodes_[el[0]]), in_plane(nodes_[el[1]]));
  } else {
    c = quad_candidate(x, Quad{nodes_[el[0]], nodes_[el[1]], nodes_[el[2]], nodes_[el[3]]});
  }
  c.element = e;
  return c;
}

void NeighbourSurface::consider(const Vec3& x, int e, double limit2,
                                std::optional<Candidate>& best) const {
  const double reach2 = std::min(limit2, best ? best->dist2 : inf) * (1 + 4e-12);
  if (box_distance2(x, boxes_[e].lo, boxes_[e].hi) > reach2) return;
  const Candidate c = candidate(x, e);

  if (c.dist2 > limit2) return;
  if (!best || better(c, *best)) best = c;
}

void NeighbourSurface::visit_cell(const Vec3& x, const std::array<int, 3>& ijk, double limit2, int skip,
                                  std::optional<Candidate>& best) const {
  const Vec3 lo = grid_.lo + grid_.h.cwiseProduct(Vec3(ijk[0], ijk[1], ijk[2])) - grid_.pad;
  const double reach2 = std::min(limit2, best ? best->dist2 : inf) * (1 + 4e-12);
  if (box_distance2(x, lo, lo + grid_.h + 2 * grid_.pad) > reach2) return;
  const int cell = (ijk[0] * grid_.n[1] + ijk[1]) * grid_.n[2] + ijk[2];
  for (int q = grid_.start[cell]; q < grid_.start[cell + 1]; ++q)
    if (grid_.items[q] != skip) consider(x, grid_.items[q], limit2, best);
}

// Shells of cells at growing Chebyshev index distance k from the cell of x until a first
// candidate turns up (at once with a hint); then every cell that the ball through that
// candidate, padded by the element extent, touches.
std::optional<NeighbourSurface::Candidate> NeighbourSurface::search(const Vec3& x, double limit, int hint) const {
  std::optional<Candidate> best;
  const double limit2 = limit * limit;
  const Vec3 hi = grid_.lo + grid_.h.cwiseProduct(Vec3(grid_.n[0], grid_.n[1], grid_.n[2]));
  if (box_distance2(x, grid_.lo, hi) > limit2) return best;
  if (hint >= 0 && hint < n_elements()) consider(x, hint, limit2, best);
  const std::array<int, 3> c = grid_.index(x);
  // Shell k reaches along axis a only while the grid extends k cells from c there; its cells
  // then lie at least (k - 1) h_a - pad_a away. No axis left: the grid is exhausted.
  auto shell_bound = [&](int k) {
    double bound = inf;
    for (int a = 0; a < 3; ++a)
      if (c[a] - k >= 0 || c[a] + k < grid_.n[a]) bound = std::min(bound, (k - 1) * grid_.h(a) - grid_.pad(a));
    return bound;
  };
  auto lo_k = [&](int a, int k) { return std::max(0, c[a] - k); };
  auto hi_k = [&](int a, int k) { return std::min(grid_.n[a] - 1, c[a] + k); };
  int k = 0;
  for (; !best; ++k) {
    if (k > 0 && !(shell_bound(k) <= limit)) return best;
    for (int i = lo_k(0, k); i <= hi_k(0, k); ++i)
      for (int j = lo_k(1, k); j <= hi_k(1, k); ++j) {
        if (std::abs(i - c[0]) == k || std::abs(j - c[1]) == k) {
          for (int l = lo_k(2, k); l <= hi_k(2, k); ++l) visit_cell(x, {i, j, l}, limit2, hint, best);
        } else {  // inside the rim only the two caps along z belong to the shell
          if (c[2] - k >= 0) visit_cell(x, {i, j, c[2] - k}, limit2, hint, best);
          if (c[2] + k < grid_.n[2]) visit_cell(x, {i, j, c[2] + k}, limit2, hint, best);
        }
      }
  }
  const double reach = std::sqrt(best->dist2);
  std::array<int, 3> from{}, to{};
  for (int a = 0; a < 3; ++a) {
    Vec3 offset = Vec3::Zero();
    offset(a) = reach + grid_.pad(a);
    from[a] = grid_.index(x - offset)[a];
    to[a] = grid_.index(x + offset)[a];
  }
  for (int i = from[0]; i <= to[0]; ++i)
    for (int j = from[1]; j <= to[1]; ++j)
      for (int l = from[2]; l <= to[2]; ++l)
        if (std::max({std::abs(i - c[0]), std::abs(j - c[1]), std::abs(l - c[2])}) >= k)  // not yet seen
          visit_cell(x, {i, j, l}, limit2, hint, best);
  return best;
}

SurfaceProjection NeighbourSurface::finish(const Vec3& x, const Candidate& c) const {
  SurfaceProjection p;
  const auto& el = elements_[c.element];
  p.element = c.element;
  p.feature = c.feature;
  p.xi = c.xi;
  p.x_p = c.x_p;
  p.n_dofs = nodes_per_element() * dofs_per_node();
  for (int a = 0; a < nodes_per_element(); ++a) p.node_ids[a] = global_ids_[el[a]];
  const double sign = c.cos >= 0 ? 1.0 : -1.0;
  p.closest.dn_dx.setZero();
  if (kind_ == SurfaceKind::axisymmetric) {
    segment_derivatives(in_plane(x), in_plane(nodes_[el[0]]), in_plane(nodes_[el[1]]), c, sign, p);
    return p;
  }
  const Quad y{nodes_[el[0]], nodes_[el[1]], nodes_[el[2]], nodes_[el[3]]};
  if (c.feature == Feature::face) quad_face_derivatives(x, y, c.xi, p);
  else quad_edge_derivatives(x, y, c, sign, p);
  return p;
}

SurfaceProjection NeighbourSurface::project(const Vec3& x, int hint) const {
  return finish(x, *search(x, inf, hint));
}

std::optional<SurfaceProjection> NeighbourSurface::project_within(const Vec3& x, double max_distance, int hint) const {
  const std::optional<Candidate> c = search(x, max_distance, hint);
  if (!c) return std::nullopt;
  return finish(x, *c);
}

SurfaceProjection NeighbourSurface::project_brute_force(const Vec3& x) const {
  Candidate best = candidate(x, 0);
  for (int e = 1; e < n_elements(); ++e) {
    const Candidate c = candidate(x, e);
    if (better(c, best)) best = c;
  }
  return finish(x, best);
}

}  // namespace cgc::element
