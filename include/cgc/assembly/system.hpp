#pragma once
// The equilibrium equations R(x, u) = 0 of a discretised scene, as the path controller sees
// them: x the free displacement dofs (the DM's global vector layout), u the prescribed
// displacement (the path parameter). Problem implements it; tests can implement small ones.
#include <petscmat.h>
#include <petscvec.h>

namespace cgc::assembly {

// What a converged state reports: total force P (positive compressive) and contact radius a
// (where the normal traction changes sign; 0 when nothing is repulsive).
struct Observation {
  double P = 0;
  double a = 0;
};

class EquilibriumSystem {
public:
  virtual ~EquilibriumSystem() = default;
  virtual MPI_Comm comm() const = 0;
  // A vector of the x layout (for duplicating).
  virtual Vec template_vector() const = 0;
  // An initial guess at u, e.g. the driven body translated rigidly by u.
  virtual PetscErrorCode initial_guess(double u, Vec x) = 0;
  // r = R(x, u). Returns a nonzero `*domain_error` for a state the model cannot represent
  // (inverted element, penetration beyond the law's range) on this rank's part: the caller
  // tells every rank (cgc/path/bordered.hpp), and SNES cuts the step.
  virtual PetscErrorCode residual(Vec x, double u, Vec r, bool* domain_error) = 0;
  // Adds dR/dx into J (rows and columns in the x numbering) and dR/du into column `col_u`.
  virtual PetscErrorCode jacobian(Vec x, double u, Mat J, PetscInt col_u, bool* domain_error) = 0;
  // Inserts (zeros) the nonzero pattern of the Jacobian at (x, u) into a MATPREALLOCATOR.
  virtual PetscErrorCode pattern(Vec x, double u, Mat prealloc, PetscInt col_u) = 0;
  // Diagonal weights of the path metric on x (zero where a dof does not count).
  virtual PetscErrorCode metric_weights(Vec w) = 0;
  virtual PetscErrorCode observe(Vec x, double u, Observation* obs) = 0;
  // The modes an algebraic multigrid should keep on its coarse levels (for elasticity the rigid
  // motions of the free dofs), orthonormal, in the x layout; none (nullptr) by default.
  virtual PetscErrorCode near_nullspace(MatNullSpace* space) {
    *space = nullptr;
    return 0;
  }
};

}  // namespace cgc::assembly
