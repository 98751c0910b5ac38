#pragma once
// A CellMesh as a distributed DMPlex with the labels the assembly reads:
//   "body"       cells, value = body id;
//   "contact"    faces of the contact surfaces (edges in 2D, quads in 3D), value = body id;
//   "bc_0".."bc_2" vertices, value = the Constraint of that displacement component.
// and reads its cells and contact faces back in the kernels' node order, in local numbering
// (vertex v - vStart of the depth-0 stratum).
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
  std::array<PetscInt, 8> nodes;  // local vertex numbers in kernel order (quadrilaterals: 4)
};

// The local cells, cell c - cStart at index c - cStart; an error unless all are quadrilaterals
// (2D) or hexahedra (3D) with a body.
PetscErrorCode kernel_cells(DM dm, std::vector<PlexCell>* cells);

// The local faces labelled contact = `body`, their vertices outward (faces.hpp) as their cell
// in `cells` (from kernel_cells) sees it, and (if face_cells) the index of that cell in `cells`;
// an error for a face inside the mesh.
PetscErrorCode contact_faces(DM dm, int body, const std::vector<PlexCell>& cells,
                             std::vector<std::array<PetscInt, 4>>* faces, std::vector<int>* face_cells = nullptr);

}  // namespace cgc::mesh
