#pragma once
// The faces of a Q1 cell in kernel node order (edges of a quadrilateral, quadrilaterals of a
// hexahedron), each listed so that its normal points out of a positively oriented cell: a 2D
// edge has the body on its left (normal (t_z, -t_r)), a 3D face's a_xi x a_eta points out. That
// is the orientation of CellMesh::contact_faces and the one the contact kernels expect; the
// scene meshes, the Gmsh reader and the assembly's reading of a DMPlex (plex.hpp) all take it
// from here.
#include <algorithm>
#include <array>

#include "cgc/mesh/cell_mesh.hpp"

namespace cgc::mesh {

constexpr int nodes_per_face(int dim) { return dim == 2 ? 2 : 4; }
constexpr int faces_per_cell(int dim) { return dim == 2 ? 4 : 6; }

// Local node indices (kernel order) of face f of a cell, outward; nodes_per_face(dim) count.
const std::array<int, 4>& cell_face(int dim, int f);

// The nodes of face f of `cell` (its nodes in kernel order), outward.
template <class Id>
std::array<Id, 4> outward_face(int dim, const Id* cell, int f) {
  std::array<Id, 4> out{};
  for (int k = 0; k < nodes_per_face(dim); ++k) out[k] = cell[cell_face(dim, f)[k]];
  return out;
}

// The face of `cell` whose nodes are `face` in any order; -1 if it has none.
template <class Id>
int find_face(int dim, const Id* cell, const Id* face) {
  const int n = nodes_per_face(dim);
  std::array<Id, 4> want{};
  std::copy(face, face + n, want.begin());
  std::sort(want.begin(), want.begin() + n);
  for (int f = 0; f < faces_per_cell(dim); ++f) {
    std::array<Id, 4> have = outward_face(dim, cell, f);
    std::sort(have.begin(), have.begin() + n);
    if (std::equal(want.begin(), want.begin() + n, have.begin())) return f;
  }
  return -1;
}

// Reorders `face` (its nodes in cyclic order) outward as `cell` sees it; a quadrilateral keeps
// its first node first, so that its quadrature points keep their order. False if `cell` has no
// such face.
template <class Id>
bool orient_outward(int dim, const Id* cell, Id* face) {
  const int f = find_face(dim, cell, face), n = nodes_per_face(dim);
  if (f < 0) return false;
  std::array<Id, 4> out = outward_face(dim, cell, f);
  if (dim == 3) std::rotate(out.begin(), std::find(out.begin(), out.begin() + n, face[0]), out.begin() + n);
  std::copy(out.begin(), out.begin() + n, face);
  return true;
}

// Adds face f of cell c of `m` to the contact surface of `body`.
void add_contact_face(CellMesh& m, int c, int f, int body);

}  // namespace cgc::mesh
