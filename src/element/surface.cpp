#include "cgc/element/surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "cgc/element/dilatation.hpp"

namespace cgc::element {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();

// How near a better candidate must lie (squared): the limit, or the best so far, with a margin
// for the roundoff of the box tests.
double reach2(double limit2, const std::optional<ProjectionCandidate>& best) {
  return std::min(limit2, best ? best->dist2 : inf) * (1 + 4e-12);
}

}  // namespace

NeighbourSurface::NeighbourSurface(SurfaceKind kind, std::vector<double> coords,
                                   std::vector<int> connectivity, std::vector<int> global_ids, int order)
    : kind_(kind), order_(order), global_ids_(std::move(global_ids)) {
  if (order != 1 && !(order == 2 && kind == SurfaceKind::axisymmetric))
    throw std::invalid_argument("NeighbourSurface: order must be 1, or 2 for an axisymmetric surface, got " +
                                std::to_string(order));
  if (order == 2) projection_ = NeighbourProjection::normal_field;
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
  if (kind_ == SurfaceKind::axisymmetric) link_segments();
}

// Each segment's predecessor ends at its node 0 and its successor starts at its node 1 (the
// body on the left of both).
void NeighbourSurface::link_segments() {
  std::vector<int> starting(n_nodes(), -1), ending(n_nodes(), -1);
  for (int e = 0; e < n_elements(); ++e) {
    starting[elements_[e][0]] = e;
    ending[elements_[e][1]] = e;
  }
  adjacent_.resize(elements_.size());
  on_axis_.assign(elements_.size(), {false, false});
  for (int e = 0; e < n_elements(); ++e) {
    adjacent_[e] = {ending[elements_[e][0]], starting[elements_[e][1]]};
    // An end on the axis (r = 0 to roundoff of the segment's length) stays there: its u_r is held.
    const Vec3 &a = nodes_[elements_[e][0]], &b = nodes_[elements_[e][1]];
    const double tol = 1e-9 * (b - a).norm();
    on_axis_[e] = {adjacent_[e][0] < 0 && std::abs(a(0)) <= tol, adjacent_[e][1] < 0 && std::abs(b(0)) <= tol};
  }
}

void NeighbourSurface::set_projection(NeighbourProjection projection) {
  if (projection == NeighbourProjection::normal_field && kind_ != SurfaceKind::axisymmetric)
    throw std::invalid_argument("NeighbourSurface: the normal-field projection is for axisymmetric surfaces only");
  if (projection == NeighbourProjection::closest_point && order_ == 2)
    throw std::invalid_argument("NeighbourSurface: a surface of order 2 projects along the normal field only "
                                "(the closest point on curved segments is not built)");
  projection_ = projection;
}

// The nodes next to a and b along the chain of nodes: a straight segment's neighbours' far ends,
// a curved one's neighbours' middles (normal_field.hpp); at an end of the surface a (b) itself.
std::array<int, 5> NeighbourSurface::stencil(int e) const {
  const auto& el = elements_[e];
  const auto& [before, after] = adjacent_[e];
  const int next_to = order_ == 2 ? 2 : 0, next_from = order_ == 2 ? 2 : 1;
  const int p = before >= 0 ? elements_[before][next_to] : el[0], q = after >= 0 ? elements_[after][next_from] : el[1];
  if (order_ == 2) return {el[0], el[1], el[2], p, q};
  return {el[0], el[1], p, q, -1};
}

NormalFieldSegment NeighbourSurface::field_segment(int e) const {
  const std::array<int, 5> k = stencil(e);
  return {nodes_[k[0]], nodes_[k[1]], nodes_[k[2]], nodes_[k[3]], on_axis_[e][0], on_axis_[e][1]};
}

CurvedFieldSegment NeighbourSurface::curved_segment(int e) const {
  const std::array<int, 5> k = stencil(e);
  return {nodes_[k[0]], nodes_[k[1]], nodes_[k[2]], nodes_[k[3]], nodes_[k[4]], on_axis_[e][0], on_axis_[e][1]};
}

// Off the normal field (beyond a surface's end) a curved segment offers the closest point on its
// chords a-m and m-b: only where no element's field reaches, so never in the law's range of a
// contact (the surfaces' ends lie far from it).
NeighbourSurface::Candidate NeighbourSurface::chord_candidate(const Vec3& x, int e) const {
  const auto& el = elements_[e];
  Candidate c = segment_candidate(x, nodes_[el[0]], nodes_[el[2]]);
  c.chord = 0;
  Candidate d = segment_candidate(x, nodes_[el[2]], nodes_[el[1]]);
  d.chord = 1;
  if (better(d, c)) c = d;
  c.off_field = true;
  return c;
}

// The chord's derivatives (its nodes y0, y1 in columns 0-3) moved to the stencil's columns
// (a 0-1, b 2-3, m 4-5).
void NeighbourSurface::chord_derivatives(const Vec3& x, const Candidate& c, SurfaceProjection& p) const {
  const auto& el = elements_[c.element];
  const int from = c.chord == 0 ? el[0] : el[2], to = c.chord == 0 ? el[2] : el[1];
  segment_derivatives(x, nodes_[from], nodes_[to], c, p);
  const int col0 = c.chord == 0 ? 0 : 4, col1 = c.chord == 0 ? 4 : 2;
  const Eigen::Matrix<double, 1, 4> dr = p.dr_dy.head<4>();
  const Eigen::Matrix<double, 3, 4> dn = p.dn_dy.leftCols<4>();
  p.dr_dy.setZero();
  p.dn_dy.setZero();
  p.dr_dy.segment<2>(col0) = dr.head<2>();
  p.dr_dy.segment<2>(col1) = dr.tail<2>();
  p.dn_dy.middleCols<2>(col0) = dn.leftCols<2>();
  p.dn_dy.middleCols<2>(col1) = dn.rightCols<2>();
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
  fit_boxes();
  measure_cells();
}

void NeighbourSurface::set_cells(std::vector<int> cells, std::vector<double> reference_volumes, int nodes_per_cell) {
  const bool known = kind_ == SurfaceKind::axisymmetric ? nodes_per_cell == 4 || nodes_per_cell == 9 : nodes_per_cell == 8;
  if (!known)
    throw std::invalid_argument("NeighbourSurface::set_cells: cells of " + std::to_string(nodes_per_cell) +
                                " nodes do not fit this surface's kind (axisymmetric: 4 or 9, quad3d: 8)");
  const std::size_t npc = nodes_per_cell;
  if (cells.size() != npc * elements_.size() || reference_volumes.size() != elements_.size())
    throw std::invalid_argument("NeighbourSurface::set_cells: one cell of " + std::to_string(npc) +
                                " nodes and one volume per element (" + std::to_string(elements_.size()) + ")");
  for (int v : cells)
    if (v < 0 || v >= n_nodes())
      throw std::invalid_argument("NeighbourSurface::set_cells: node indices must be in [0, " +
                                  std::to_string(n_nodes()) + "), got " + std::to_string(v));
  for (double V : reference_volumes)
    if (!(V > 0)) throw std::invalid_argument("NeighbourSurface::set_cells: reference volumes must be > 0");
  nodes_per_cell_ = nodes_per_cell;
  cell_nodes_ = std::move(cells);
  cell_volumes_ = std::move(reference_volumes);
  cells_.resize(elements_.size());
  measure_cells();
}

void NeighbourSurface::measure_cells() {
  const int npc = nodes_per_cell(), dpn = dofs_per_node();
  for (std::size_t e = 0; e < cells_.size(); ++e) {
    const int* node = &cell_nodes_[npc * e];
    NeighbourCell& c = cells_[e];
    for (int a = 0; a < npc; ++a) c.node_ids[a] = global_ids_[node[a]];
    if (npc == 9) {
      AxisymQ2Coords x;
      for (int a = 0; a < npc; ++a) x.col(a) << coords_[dpn * node[a]], coords_[dpn * node[a] + 1];
      const Dilatation<18> d = mean_dilatation(cell_volumes_[e], x);
      c.J = d.J;
      c.gradient.head<18>() = d.gradient;
    } else if (kind_ == SurfaceKind::axisymmetric) {
      AxisymCoords x;
      for (int a = 0; a < npc; ++a) x.col(a) << coords_[dpn * node[a]], coords_[dpn * node[a] + 1];
      const Dilatation<8> d = mean_dilatation(cell_volumes_[e], x);
      c.J = d.J;
      c.gradient.head<8>() = d.gradient;
    } else {
      HexCoords x;
      for (int a = 0; a < npc; ++a) x.col(a) = nodes_[node[a]];
      const Dilatation<24> d = mean_dilatation(cell_volumes_[e], x);
      c.J = d.J;
      c.gradient = d.gradient;
    }
  }
}

// Each element's box (it holds the bilinear patch: the shape functions are non-negative; a
// curved segment: its ends and its Bezier control point), and the tree over them: built at the
// first call, refitted after.
void NeighbourSurface::fit_boxes() {
  const int ne = n_elements(), npe = nodes_per_element();
  boxes_.resize(ne);
  for (int e = 0; e < ne; ++e) {
    Box& b = boxes_[e];
    b.lo = b.hi = nodes_[elements_[e][0]];
    for (int a = 1; a < npe; ++a) {
      b.lo = b.lo.cwiseMin(nodes_[elements_[e][a]]);
      b.hi = b.hi.cwiseMax(nodes_[elements_[e][a]]);
    }
    if (order_ == 2) {
      const auto& el = elements_[e];
      const Vec3 control = 2 * nodes_[el[2]] - 0.5 * (nodes_[el[0]] + nodes_[el[1]]);
      b.lo = b.lo.cwiseMin(control);
      b.hi = b.hi.cwiseMax(control);
    }
    if (!((b.hi - b.lo).maxCoeff() > 0))
      throw std::invalid_argument("NeighbourSurface: element " + std::to_string(e) + " has all its nodes at one point");
  }
  if (tree_.items() == boxes_.size())
    tree_.refit(boxes_);
  else
    tree_.build(boxes_);
}

NeighbourSurface::Candidate NeighbourSurface::candidate(const Vec3& x, int e) const {
  const auto& el = elements_[e];
  Candidate c;
  if (kind_ == SurfaceKind::axisymmetric && order_ == 2) {  // along the field (set_projection)
    if (!normal_field_candidate(x, curved_segment(e), c)) c = chord_candidate(x, e);
  } else if (kind_ == SurfaceKind::axisymmetric) {
    if (projection_ == NeighbourProjection::normal_field && normal_field_candidate(x, field_segment(e), c)) {
      c.element = e;
      return c;
    }
    c = segment_candidate(x, nodes_[el[0]], nodes_[el[1]]);
    c.off_field = projection_ == NeighbourProjection::normal_field;
  } else {
    c = quad_candidate(x, QuadNodes{nodes_[el[0]], nodes_[el[1]], nodes_[el[2]], nodes_[el[3]]});
  }
  c.element = e;
  return c;
}

void NeighbourSurface::consider(const Vec3& x, int e, double limit2,
                                std::optional<Candidate>& best) const {
  if (box_distance2(x, boxes_[e]) > reach2(limit2, best)) return;
  const Candidate c = candidate(x, e);
  if (c.dist2 > limit2) return;
  if (!best || better(c, *best)) best = c;
}

// The hint first (a near element shrinks the reach at once), then the tree's boxes within the
// reach, nearer first.
std::optional<NeighbourSurface::Candidate> NeighbourSurface::search(const Vec3& x, double limit, int hint) const {
  std::optional<Candidate> best;
  const double limit2 = limit * limit;
  if (hint >= 0 && hint < n_elements()) consider(x, hint, limit2, best);
  tree_.search(
      x, [&] { return reach2(limit2, best); },
      [&](int e) {
        if (e != hint) consider(x, e, limit2, best);
      });
  return best;
}

SurfaceProjection NeighbourSurface::finish(const Vec3& x, const Candidate& c) const {
  SurfaceProjection p;
  const auto& el = elements_[c.element];
  p.element = c.element;
  p.feature = c.feature;
  p.xi = c.xi;
  p.x_p = c.x_p;
  if (kind_ == SurfaceKind::quad3d) {
    p.n_dofs = 12;
    for (int a = 0; a < 4; ++a) p.node_ids[a] = global_ids_[el[a]];
    quad_derivatives(x, QuadNodes{nodes_[el[0]], nodes_[el[1]], nodes_[el[2]], nodes_[el[3]]}, c, p);
    return p;
  }
  const std::array<int, 5> k = stencil(c.element);
  p.along_field = projection_ == NeighbourProjection::normal_field && !c.off_field;
  if (order_ == 2) {
    p.n_dofs = 10;
    for (int a = 0; a < 5; ++a) p.node_ids[a] = global_ids_[k[a]];
    if (p.along_field)
      normal_field_derivatives(x, curved_segment(c.element), c, p);
    else
      chord_derivatives(x, c, p);
    return p;
  }
  p.n_dofs = 8;
  for (int a = 0; a < 4; ++a) p.node_ids[a] = global_ids_[k[a]];
  if (p.along_field)
    normal_field_derivatives(x, field_segment(c.element), c, p);
  else
    segment_derivatives(x, nodes_[el[0]], nodes_[el[1]], c, p);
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

NeighbourDensity NeighbourSurface::density_at(const SurfaceProjection& s) const {
  NeighbourDensity d;
  if (cells_.empty()) return d;
  const int e = s.element;
  d.cells = {-1, e, -1};
  d.weights = {0, 1, 0};
  d.J = cells_[e].J;
  if (!s.along_field) return d;
  const auto [before, after] = adjacent_[e];
  const double Ja = before >= 0 ? 0.5 * (cells_[before].J + d.J) : d.J;
  const double Jb = after >= 0 ? 0.5 * (d.J + cells_[after].J) : d.J;
  const double wa = before >= 0 ? 0.5 : 1.0, wb = after >= 0 ? 0.5 : 1.0;
  d.cells = {before, e, after};
  d.weights = {before >= 0 ? (1 - s.s) * 0.5 : 0.0, (1 - s.s) * wa + s.s * wb, after >= 0 ? s.s * 0.5 : 0.0};
  d.J = (1 - s.s) * Ja + s.s * Jb;
  d.dJ_dx = (Jb - Ja) * s.ds_dx;
  d.dJ_dy = (Jb - Ja) * s.ds_dy;
  return d;
}

}  // namespace cgc::element
