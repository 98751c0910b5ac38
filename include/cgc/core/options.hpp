#pragma once
// Bridges between the options database and the plain option structs: C++ validation errors
// become PETSc errors with their message, and options nobody read are reported as unknown.
#include <petscsys.h>

#include <exception>
#include <string>

namespace cgc {

// Runs f (which may throw std::exception); a throw becomes PETSC_ERR_USER_INPUT on comm.
template <class F>
PetscErrorCode guard(MPI_Comm comm, F&& f) {
  PetscFunctionBeginUser;
  std::string what;
  try {
    f();
  } catch (const std::exception& e) {
    what = e.what();
  }
  PetscCheck(what.empty(), comm, PETSC_ERR_USER_INPUT, "%s", what.c_str());
  PetscFunctionReturn(0);
}

// The spelling of DESIGN.md's conventions, -cgc_<name>, beside the apps' own -<name>: every
// -cgc_<name> in the database (command line or options file) becomes -<name>, in place of
// a -<name> given too (an options file's, say). Call it right after PetscInitialize.
PetscErrorCode accept_cgc_prefix();

// Fails naming the first option in the database that no component has read, outside the
// families PETSc reads lazily (snes_, ksp_, pc_, ...). Call it once every component has read
// its options (after SNESSetFromOptions).
PetscErrorCode reject_unknown_options(MPI_Comm comm);
// At the end of a run: a warning for every option nobody read, the PETSc families included.
PetscErrorCode warn_unused_options(MPI_Comm comm);

}  // namespace cgc
