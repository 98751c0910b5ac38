#include "cgc/options.hpp"

#include <cstring>

namespace cgc {

PetscErrorCode reject_unknown_options(MPI_Comm comm) {
  PetscInt n;
  char **names, **values;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(nullptr, &n, &names, &values));
  std::string unknown;
  for (PetscInt i = 0; i < n && unknown.empty(); ++i)
    // Options that only steer PETSc's own reporting are read at finalize.
    if (std::strncmp(names[i], "log", 3) && std::strcmp(names[i], "options_left") &&
        std::strncmp(names[i], "malloc", 6) && std::strcmp(names[i], "help"))
      unknown = names[i];
  PetscCall(PetscOptionsLeftRestore(nullptr, &n, &names, &values));
  PetscCheck(unknown.empty(), comm, PETSC_ERR_USER_INPUT,
             "unknown option -%s (run with -help for the list of options)", unknown.c_str());
  PetscFunctionReturn(0);
}

}  // namespace cgc
