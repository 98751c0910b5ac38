#pragma once
// A user's geometry from a Gmsh .msh file (formats 2.2 and 4.1): quadrilaterals in the (r, z)
// plane for the axisymmetric model (x = r, y = z), hexahedra in 3D. Physical groups of the file
// become cgc's bodies, contact surfaces and Dirichlet conditions through a GmshMapping, and the
// result is the same distributed DMPlex with the same labels as create_plex (plex.hpp) gives.
//
// Groups are read from cells (surfaces in 2D, volumes in 3D) and from boundary faces (curves
// in 2D, surfaces in 3D); point groups are not read. Rules, all checked:
//   every cell in exactly one mapped cell group (an unmapped cell group is an error);
//   every group of the mapping present in the file;
//   face groups in neither contact_of_surface_group nor constraint_of_group: a warning;
//   contact faces on the boundary; all cells of one type, first order.
#include <petscdm.h>

#include <array>
#include <map>
#include <string>

#include "cgc/mesh/cell_mesh.hpp"
#include "cgc/mesh/plex.hpp"

namespace cgc::io {

struct GmshMapping {
  std::map<int, int> body_of_volume_group;       // physical group of cells -> body id (>= 1)
  std::map<int, int> contact_of_surface_group;   // physical group of faces -> body id of the surface
  // Physical group of faces -> per-component constraint of all their vertices. Where groups
  // meet, a component constrained by one and free in the other is constrained; two different
  // constraints of one component are an error.
  std::map<int, std::array<mesh::Constraint, 3>> constraint_of_group;
};

// The mapping from the values of the options
//   -gmsh_bodies  G:B[,G:B...]          cell group G is body B
//   -gmsh_contact G:B[,G:B...]          face group G is on the contact surface of body B
//   -gmsh_bc      G:C/C[/C][,G:C/C...]  face group G, one constraint per displacement component
//                                       (r/z or x/y/z): free, fixed, driven_plus, driven_minus;
//                                       missing trailing components are free
// G and B positive integers, each G at most once per option; an empty string maps nothing.
// Throws std::invalid_argument naming the option and the bad entry.
GmshMapping parse_gmsh_mapping(const std::string& bodies, const std::string& contact, const std::string& bc);

struct GmshOptions {
  std::string file;  // -gmsh_file
  GmshMapping map;   // -gmsh_bodies, -gmsh_contact, -gmsh_bc
};

// Reads -gmsh_file and the mapping options from the PETSc options database.
PetscErrorCode read_gmsh_options(MPI_Comm comm, GmshOptions* opt);

// Not collective: the calling rank reads `file` (PETSc's Gmsh reader) and translates its groups
// by `map` into a CellMesh (cells in kernel order, contact faces outward-oriented). Errors name
// the file; unmapped face groups get a warning on stdout.
PetscErrorCode read_gmsh_cell_mesh(const std::string& file, const GmshMapping& map, mesh::CellMesh* mesh);

// Collective. Rank 0 reads `file` (PETSc's Gmsh reader) and translates its groups by `map`;
// every error (file missing or unreadable, a rule above broken) fails on all ranks with a
// message naming the file. Cells are reoriented where the file has them clockwise (2D) or
// with negative volume (3D). On return `dm` is distributed with `partitioner` like create_plex.
PetscErrorCode create_plex_from_gmsh(MPI_Comm comm, const std::string& file, const GmshMapping& map,
                                     mesh::Partitioner partitioner, DM* dm);

}  // namespace cgc::io
