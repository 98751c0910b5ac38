#include "cgc/mesh/mesh_quality.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace cgc::mesh {

namespace {

using Point = std::array<double, 3>;

Point node(const CellMesh& m, int cell, int local) {
  const int n = m.cells[cell * m.nodes_per_cell() + local];
  Point p{0, 0, 0};
  for (int d = 0; d < m.dim; ++d) p[d] = m.coords[n * m.dim + d];
  return p;
}

Point minus(const Point& a, const Point& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double norm(const Point& a) { return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]); }

// Kernel node order: corner c's neighbour along xi, eta, zeta, and whether c lies on the
// direction's minus side (then the edge to the neighbour points along +direction).
constexpr int quad_neighbour[4][2] = {{1, 3}, {0, 2}, {3, 1}, {2, 0}};
constexpr int hex_neighbour[8][3] = {{1, 3, 4}, {0, 2, 5}, {3, 1, 6}, {2, 0, 7},
                                     {5, 7, 0}, {4, 6, 1}, {7, 5, 2}, {6, 4, 3}};
constexpr bool quad_minus[4][2] = {{true, true}, {false, true}, {false, false}, {true, false}};
constexpr bool hex_minus[8][3] = {{true, true, true},   {false, true, true},   {false, false, true},
                                  {true, false, true},  {true, true, false},   {false, true, false},
                                  {false, false, false}, {true, false, false}};

double corner_scaled_jacobian(const CellMesh& m, int cell, int c) {
  std::array<Point, 3> e{};
  const Point x = node(m, cell, c);
  double lengths = 1;
  for (int d = 0; d < m.dim; ++d) {
    const int other = m.dim == 2 ? quad_neighbour[c][d] : hex_neighbour[c][d];
    const bool minus_side = m.dim == 2 ? quad_minus[c][d] : hex_minus[c][d];
    e[d] = minus_side ? minus(node(m, cell, other), x) : minus(x, node(m, cell, other));
    lengths *= norm(e[d]);
  }
  if (!(lengths > 0)) return -1;  // a collapsed edge: as bad as a fold
  const double det = m.dim == 2 ? e[0][0] * e[1][1] - e[0][1] * e[1][0]
                                : e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                                      e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
                                      e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
  return det / lengths;
}

}  // namespace

CellQuality cell_quality(const CellMesh& m, int cell) {
  const int corners = m.corners_per_cell();  // of the corners only (a Q2 cell: its Q1 frame)
  double longest = 0, shortest = std::numeric_limits<double>::infinity();
  double jacobian = std::numeric_limits<double>::infinity();
  for (int c = 0; c < corners; ++c) {
    jacobian = std::min(jacobian, corner_scaled_jacobian(m, cell, c));
    for (int d = 0; d < m.dim; ++d) {  // each edge once: from its corner on the minus side
      const bool minus_side = m.dim == 2 ? quad_minus[c][d] : hex_minus[c][d];
      if (!minus_side) continue;
      const int other = m.dim == 2 ? quad_neighbour[c][d] : hex_neighbour[c][d];
      const double l = norm(minus(node(m, cell, other), node(m, cell, c)));
      longest = std::max(longest, l);
      shortest = std::min(shortest, l);
    }
  }
  return {shortest > 0 ? longest / shortest : std::numeric_limits<double>::infinity(), jacobian};
}

MeshQuality mesh_quality(const CellMesh& m) {
  MeshQuality q;
  q.min_scaled_jacobian = std::numeric_limits<double>::infinity();
  for (int c = 0; c < m.num_cells(); ++c) {
    const CellQuality cq = cell_quality(m, c);
    if (cq.aspect_ratio > q.max_aspect_ratio) {
      q.max_aspect_ratio = cq.aspect_ratio;
      q.worst_aspect_cell = c;
    }
    if (cq.min_scaled_jacobian < q.min_scaled_jacobian) {
      q.min_scaled_jacobian = cq.min_scaled_jacobian;
      q.worst_jacobian_cell = c;
    }
  }
  return q;
}

}  // namespace cgc::mesh
