#pragma once
// A Q1 axisymmetric mesh raised to second order (CellMesh::order = 2): each edge gets a middle
// node, each cell a centre node, in shape_q2.hpp's order. Every edge is straight except the
// contact faces', whose middle node `surface` may move onto the body's true surface (the sphere
// instead of its chords: the Q2 geometry is then curved there, as the quadratic displacement
// is); a cell's centre node is then placed by transfinite (Gordon-Hall) blending of its sides,
// which keeps a straight-sided cell's centre at its bilinear centre.
//
// Dirichlet conditions of a new node: a middle node holds a component where both ends of its
// edge hold it with the same Constraint (an edge with both ends on a straight constrained
// boundary lies on it); a centre node where all four middle nodes do (never, for a cell with a
// free side).
#include <array>
#include <functional>

#include "cgc/mesh/cell_mesh.hpp"

namespace cgc::mesh {

// Maps a point on a chord of a contact face of `body`, (r, z), to that body's surface.
using SurfaceMap = std::function<std::array<double, 2>(int body, const std::array<double, 2>&)>;

// Throws std::invalid_argument unless q1 is a 2D mesh of order 1.
CellMesh elevate_to_q2(const CellMesh& q1, const SurfaceMap& surface = nullptr);

}  // namespace cgc::mesh
