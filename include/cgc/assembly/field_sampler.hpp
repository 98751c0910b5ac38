#pragma once
// A Problem's state sampled for output as a mesh::FieldMesh (io/fields.hpp writes it for
// ParaView): each rank's piece of the mesh, nodes and cells in the global numbering, for the
// collective writer (io::write_xdmf on the problem's communicator). No rank holds more than its
// piece.
#include <petscvec.h>

#include "cgc/assembly/problem.hpp"
#include "cgc/core/math.hpp"
#include "cgc/mesh/field_mesh.hpp"

namespace cgc::assembly {

// Collective. This rank's piece at (x, u): its owned vertices (the global vertex numbering's
// consecutive ids from the sum of the lower ranks' counts) and its cells; current coordinates;
// point fields displacement and contact_traction (the nodal contact force per tributary area); cell fields cauchy_stress (9, row-major; axisymmetric order r, z, theta),
// sigma_z, body and, if `radial_centre` is given, sigma_r (radial from that point, e.g. a tip).
PetscErrorCode field_mesh(Problem& problem, Vec x, double u, mesh::FieldMesh* out, const Vec3* radial_centre = nullptr);

}  // namespace cgc::assembly
