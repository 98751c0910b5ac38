#pragma once
// A mesh as plain arrays (no PETSc): node coordinates, cells in the element kernels' node order,
// the body of each cell, boundary faces of the contact surfaces and per-node Dirichlet
// conditions. plex.hpp turns a CellMesh into a distributed DMPlex; the scenes (scene_mesh.hpp)
// and the Gmsh reader (io/gmsh.hpp) make them.
#include <array>
#include <vector>

namespace cgc::mesh {

// Dirichlet condition of one displacement component at a node.
enum class Constraint : int {
  free = 0,
  fixed = 1,        // u_c = 0
  driven_plus = 2,  // u_c = +u, u the path parameter (prescribed displacement)
  driven_minus = 3  // u_c = -u
};

struct CellMesh {
  int dim = 2;                       // 2: axisymmetric (r, z); 3: (x, y, z)
  // 1: Q1 cells (quadrilaterals, hexahedra); 2: 9-node Q2 quadrilaterals (2D only), nodes in
  // shape_q2.hpp's order (corners, mid-sides of edges 0-1, 1-2, 2-3, 3-0, centre) and 3-node
  // contact faces (end, end, middle). elevate.hpp makes them from Q1 meshes.
  int order = 1;
  std::vector<double> coords;        // dim values per node
  std::vector<int> cells;            // nodes_per_cell() node ids per cell, kernel order
  std::vector<int> cell_body;        // body id (1, 2, ...) per cell
  std::vector<int> contact_faces;    // nodes_per_face() node ids per face, outward-oriented
  std::vector<int> face_body;        // body id per contact face
  std::vector<std::array<mesh::Constraint, 3>> constraints;  // per node, per component

  int corners_per_cell() const { return dim == 2 ? 4 : 8; }
  int nodes_per_cell() const { return dim == 2 ? (order == 2 ? 9 : 4) : 8; }
  int nodes_per_face() const { return dim == 2 ? (order == 2 ? 3 : 2) : 4; }
  int num_nodes() const { return static_cast<int>(coords.size()) / dim; }
  int num_cells() const { return static_cast<int>(cell_body.size()); }
  int num_faces() const { return static_cast<int>(face_body.size()); }
};

}  // namespace cgc::mesh
