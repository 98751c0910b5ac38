#pragma once
// Bridges between the options database and the plain option structs: the check of a user's
// value (need), choices by name (read_choice), C++ validation errors as PETSc errors, options
// nobody read reported as unknown, and the apps' main, where a user's mistake ends the run with
// one line instead of PETSc's error report.
#include <petscsys.h>

#include <exception>
#include <string>
#include <vector>

namespace cgc {

// The check of a value a user gave: throws std::invalid_argument(message) unless ok. The
// message names the option and its allowed range ("-nu must be in (-1, 0.5)"); the second form
// appends the value given (", got 0.5").
void need(bool ok, const std::string& message);
void need(bool ok, const std::string& message, double value);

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

// Runs read(PetscOptionsObject) (a callable returning PetscErrorCode; name its parameter
// PetscOptionsObject for PETSc's option macros) inside a PetscOptionsBegin/End block on comm,
// and closes the block when read fails too: a PetscCall inside the block itself would return
// past PetscOptionsEnd and leave the block's strings allocated.
template <class F>
PetscErrorCode options_block(MPI_Comm comm, const char* title, F&& read) {
  PetscErrorCode failed = 0;
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, nullptr, title, "");
  failed = read(PetscOptionsObject);
  PetscOptionsEnd();
  PetscCall(failed);
  PetscFunctionReturn(0);
}

// One of a few named values of an option, e.g. {"small", Kinematics::small}.
template <class T>
struct Choice {
  const char* name;
  T value;
};

// Reads the option `name` as the index of one of `names` (PetscOptionsEList: -help lists them);
// *index holds the default. Inside a PetscOptionsBegin/End block. A name not among them fails
// naming the option and the choices ("-indenter must be pyramid or cone, got sphere").
PetscErrorCode read_choice_index(PetscOptionItems* PetscOptionsObject, const char* name, const char* help,
                                 const std::vector<const char*>& names, PetscInt* index);

// The same with the choices' values: *value holds the default and receives the choice.
template <class T>
PetscErrorCode read_choice(PetscOptionItems* PetscOptionsObject, const char* name, const char* help,
                           const std::vector<Choice<T>>& choices, T* value) {
  std::vector<const char*> names;
  PetscInt index = 0;
  PetscFunctionBeginUser;
  for (size_t i = 0; i < choices.size(); ++i) {
    names.push_back(choices[i].name);
    if (choices[i].value == *value) index = static_cast<PetscInt>(i);
  }
  PetscCall(read_choice_index(PetscOptionsObject, name, help, names, &index));
  *value = choices[index].value;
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
// Fails naming the first option in the database whose value (or an entry of its list) is a
// number that is not finite: NaN always, infinity but for the options where it has a meaning
// (-E, -E1, -E2: rigid; -cutoff: none; -checkpoint_interval: only at the end). app_main calls
// it before the run.
PetscErrorCode reject_non_finite_numbers(MPI_Comm comm);
// At the end of a run: a warning for every option nobody read, the PETSc families included.
PetscErrorCode warn_unused_options(MPI_Comm comm);

// -help was given: the app stops once its components have listed their options.
bool help_requested();

// An app's main: PetscInitialize with `help`, accept_cgc_prefix, run, PetscFinalize; returns
// the exit status. A user's mistake (PETSC_ERR_USER_INPUT from a check, or any error PETSc
// raises reading the options: a value that is no number, an unreadable options file) prints
// its message as one line ("indent: -nu must be in (-1, 0.5), got 0.5") on the first rank that
// raised it and exits with 1; every other error keeps PETSc's full report and aborts as
// PetscCall in main does.
int app_main(int argc, char** argv, const char* help, PetscErrorCode (*run)());

}  // namespace cgc
