#pragma once
// A Problem's state sampled for output as a mesh::FieldMesh (io/fields.hpp writes it for
// ParaView): the whole mesh gathered on rank 0 in global vertex numbering.
#include <petscvec.h>

#include "cgc/assembly/problem.hpp"
#include "cgc/core/math.hpp"
#include "cgc/mesh/field_mesh.hpp"

namespace cgc::assembly {

// Collective. The whole mesh at (x, u) on rank 0 (empty elsewhere, but for out->dim): current
// coordinates; point fields displacement and contact_traction (the nodal contact force per
// tributary area); cell fields cauchy_stress (9, row-major; axisymmetric order r, z, theta),
// sigma_z, body and, if `radial_centre` is given, sigma_r (radial from that point, e.g. a tip).
PetscErrorCode field_mesh(Problem& problem, Vec x, double u, mesh::FieldMesh* out, const Vec3* radial_centre = nullptr);

}  // namespace cgc::assembly
