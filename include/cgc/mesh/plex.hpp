#pragma once
// A CellMesh as a distributed DMPlex with the labels the assembly reads:
//   "body"       cells, value = body id;
//   "contact"    faces of the contact surfaces (edges in 2D, quads in 3D), value = body id;
//   "bc_0".."bc_2" vertices, value = the Constraint of that displacement component.
#include <petscdmplex.h>

#include <string>
#include <vector>

#include "cgc/scene/scene_mesh.hpp"

namespace cgc::mesh {

// How the serial mesh is cut across ranks.
enum class Partitioner { metis, ptscotch, simple };

Partitioner partitioner_from_name(const std::string& name);  // throws, naming the choices

// Collective. `mesh` is read on rank 0 only (other ranks may pass an empty one). On return `dm`
// is distributed with `partitioner`, its coordinates and labels in place.
PetscErrorCode create_plex(MPI_Comm comm, const CellMesh& mesh, Partitioner partitioner, DM* dm);

// For every point of the local chart: true where this rank owns it (not a leaf of the point SF).
PetscErrorCode owned_points(DM dm, std::vector<char>* owned);

// Kernel node order from a cell's closure vertices and back (the hexahedron differs: PETSc
// lists the bottom face the other way round).
int closure_to_kernel(int dim, int closure_index);

}  // namespace cgc::mesh
