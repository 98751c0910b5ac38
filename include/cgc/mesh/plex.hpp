#pragma once
// A CellMesh as a distributed DMPlex with the labels the assembly reads:
//   "body"       cells, value = body id;
//   "contact"    faces of the contact surfaces (edges in 2D, quads in 3D), value = body id;
//   "bc_0".."bc_2" the points carrying nodes, value = the Constraint of that displacement component.
// and reads its cells and contact faces back in the kernels' node order, in local node numbers
// (NodeNumbering).
//
// Order 2 (CellMesh::order, 2D): the DMPlex is the mesh of the corners; a mid-side node is carried
// by its edge, a centre node by its cell. Their reference positions (the plex's coordinates are
// the vertices' only; a mid-side node on a curved contact face is off its chord) travel with the
// distribution as a point field composed on the DM (node_positions reads them).
#include <petscdmplex.h>

#include <array>
#include <string>
#include <vector>

#include "cgc/mesh/cell_mesh.hpp"

namespace cgc::mesh {

// How the serial mesh is cut across ranks.
enum class Partitioner { metis, ptscotch, simple };


// Collective. `mesh` is read on rank 0 only (other ranks may pass an empty one). On return `dm`
// is distributed with `partitioner`, its coordinates and labels in place.
PetscErrorCode create_plex(MPI_Comm comm, const CellMesh& mesh, Partitioner partitioner, DM* dm);

// The local nodes: vertex v is node v - vStart; at order 2 edge e follows as nv + (e - eStart)
// and cell c as nv + ne + (c - cStart).
struct NodeNumbering {
  int order = 1;
  PetscInt vStart = 0, vEnd = 0, eStart = 0, eEnd = 0, cStart = 0, cEnd = 0;
  PetscInt vertices() const { return vEnd - vStart; }
  PetscInt count() const { return order == 2 ? vertices() + (eEnd - eStart) + (cEnd - cStart) : vertices(); }
  PetscInt node(PetscInt p) const;   // -1 for a point without a node
  PetscInt point(PetscInt n) const;
};
PetscErrorCode node_numbering(DM dm, NodeNumbering* out);

// The reference position of every local node (dim values each, node-major).
PetscErrorCode node_positions(DM dm, std::vector<double>* out);

// For every point of the local chart: true where this rank owns it (not a leaf of the point SF).
PetscErrorCode owned_points(DM dm, std::vector<char>* owned);

// Kernel node order from a cell's closure vertices and back (the hexahedron differs: PETSc
// lists the bottom face the other way round).
int closure_to_kernel(int dim, int closure_index);

// The points of label `name` with `value`, none where the label or the value is absent.
PetscErrorCode stratum_points(DM dm, const char* name, PetscInt value, std::vector<PetscInt>* points);

// The vertices in the closure of point p, in closure order, as local vertex numbers.
PetscErrorCode closure_vertices(DM dm, PetscInt p, std::vector<PetscInt>* vertices);

struct PlexCell {
  int body;                       // label "body"
  std::array<PetscInt, 9> nodes;  // local node numbers in kernel order (quadrilaterals: 4, Q2: 9), -1 after
};

// The local cells, cell c - cStart at index c - cStart; an error unless all are quadrilaterals
// (2D) or hexahedra (3D) with a body. Order 2: corners, mid-sides, centre (shape_q2.hpp).
PetscErrorCode kernel_cells(DM dm, std::vector<PlexCell>* cells);

// The local faces labelled contact = `body`, their nodes outward (faces.hpp) as their cell
// in `cells` (from kernel_cells) sees it (order 2: then the middle node), and (if face_cells)
// the index of that cell in `cells`; an error for a face inside the mesh.
PetscErrorCode contact_faces(DM dm, int body, const std::vector<PlexCell>& cells,
                             std::vector<std::array<PetscInt, 4>>* faces, std::vector<int>* face_cells = nullptr);

}  // namespace cgc::mesh
