#include "cgc/core/options.hpp"

#include <cstring>
#include <string>
#include <vector>

namespace cgc {

namespace {
// Option families that PETSc reads lazily (KSP/PC at the first solve, viewers at the end):
// they cannot be checked before the run, PETSc reports them when unused.
bool petsc_family(const char* name) {
  static const char* prefixes[] = {"snes_", "ksp_", "pc_", "mat_", "vec_", "dm_", "petscpartitioner_", "log",
                                   "options_", "info", "malloc", "help", "viewer_", "draw", "on_error",
                                   "fp_trap", "objects", "check_pointer", "mpi", "sf_", "is_", "ts_",
                                   "petsc", "history", "memory", "no_signal", "start_in", "stop_for", "fieldsplit_",
                                   "mg_"};
  for (const char* p : prefixes)
    if (std::strncmp(name, p, std::strlen(p)) == 0) return true;
  return false;
}
}  // namespace

PetscErrorCode accept_cgc_prefix() {
  struct Renamed {
    std::string from, to, value;
    bool flag;  // given without a value
  };
  std::vector<Renamed> renamed;
  PetscInt n;
  char **names, **values;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(nullptr, &n, &names, &values));  // (nothing is read yet: all of them)
  for (PetscInt i = 0; i < n; ++i)
    if (std::strncmp(names[i], "cgc_", 4) == 0 && names[i][4] != '\0')
      renamed.push_back({std::string("-") + names[i], std::string("-") + (names[i] + 4), values[i] ? values[i] : "",
                         values[i] == nullptr});
  PetscCall(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  for (const Renamed& r : renamed) {
    PetscCall(PetscOptionsSetValue(nullptr, r.to.c_str(), r.flag ? nullptr : r.value.c_str()));
    PetscCall(PetscOptionsClearValue(nullptr, r.from.c_str()));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode reject_unknown_options(MPI_Comm comm) {
  PetscInt n;
  char **names, **values;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(nullptr, &n, &names, &values));
  std::string unknown;
  for (PetscInt i = 0; i < n && unknown.empty(); ++i)
    if (!petsc_family(names[i])) unknown = names[i];
  PetscCall(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  PetscCheck(unknown.empty(), comm, PETSC_ERR_USER_INPUT,
             "unknown option -%s (run with -help for the list of options)", unknown.c_str());
  PetscFunctionReturn(0);
}

PetscErrorCode warn_unused_options(MPI_Comm comm) {
  PetscInt n;
  char **names, **values;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(nullptr, &n, &names, &values));
  for (PetscInt i = 0; i < n; ++i)
    if (std::strncmp(names[i], "log", 3) && std::strcmp(names[i], "options_left"))
      PetscCall(PetscPrintf(comm, "warning: option -%s was never used (misspelled?)\n", names[i]));
  PetscCall(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  PetscFunctionReturn(0);
}

}  // namespace cgc
