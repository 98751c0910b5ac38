#pragma once
// The metric of the path (cgc/path/follower.hpp): diagonal weights W (the system's on x, 1 on
// u) on the deformation, a change of state less the rigid motion of the driven body that its
// change of u implies (G, the system's initial guess per unit u), so that a body translating far
// from contact counts through u alone and the local deformation at contact is not diluted.
#include <petscvec.h>

#include "cgc/assembly/system.hpp"
#include "cgc/core/owned.hpp"
#include "cgc/path/layout.hpp"

namespace cgc::path {

class Metric {
public:
  // Collective.
  PetscErrorCode setup(const BorderedLayout& layout, assembly::EquilibriumSystem& system);
  Vec weights() const { return W_; }
  Vec rigid_motion() const { return G_; }  // per unit u; 0 at u
  // out = d - d_N G.
  PetscErrorCode deformation(Vec d, Vec out) const;
  // The W-weighted product of the deformations of a and b, and the norm it makes. (Not const:
  // they work in the metric's own two vectors.)
  PetscErrorCode dot(Vec a, Vec b, double* out);
  PetscErrorCode norm(Vec d, double* out);
  // Entry i of d's deformation, on every rank.
  PetscErrorCode deformation_entry(Vec d, PetscInt i, double* value);
  // The entry of t's deformation that changes fastest among those with a weight (u included),
  // and G there.
  PetscErrorCode fastest_entry(Vec t, PetscInt* index, double* g);
  // Zeroes d off the contact surface (where the weights are 0).
  PetscErrorCode keep_on_surface(Vec d) const;

private:
  PetscErrorCode set_weights(assembly::EquilibriumSystem& system);
  PetscErrorCode set_rigid_motion(assembly::EquilibriumSystem& system);

  BorderedLayout layout_;
  OwnedVec W_, G_;
  OwnedVec da_, db_;  // the deformations of dot's arguments
};

}  // namespace cgc::path
