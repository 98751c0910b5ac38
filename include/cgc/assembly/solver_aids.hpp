#pragma once
// What the path follower's solvers need from the discretisation besides R and its Jacobian:
// the weights of the path metric and the near-nullspace for algebraic multigrid.
#include <petscdm.h>

#include <vector>

#include "cgc/assembly/dof_map.hpp"

namespace cgc::assembly {

// w = 1/n on the n free dofs of the local `vertices` (e.g. the contact surfaces' nodes, repeats
// allowed) counted over all ranks, 0 elsewhere. An error if there are none.
PetscErrorCode contact_metric_weights(DM dm, const DofMap& dofs, const std::vector<PetscInt>& vertices, Vec w);

// The rigid translations and rotations of the reference positions restricted to the free dofs,
// orthonormal in the x layout: not exact null vectors (the constraints see to that), but the
// smooth, nearly rigid part of an elastic solution multigrid's coarse spaces must represent.
PetscErrorCode rigid_body_modes(DM dm, const DofMap& dofs, MatNullSpace* space);

}  // namespace cgc::assembly
