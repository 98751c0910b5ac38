#include "cgc/assembly/log_events.hpp"

namespace cgc::assembly {

PetscErrorCode log_events(const LogEvents** events) {
  static LogEvents registered;
  static bool done = false;
  PetscFunctionBeginUser;
  if (!done) {
    PetscClassId id;
    PetscCall(PetscClassIdRegister("cgc assembly", &id));
    PetscCall(PetscLogEventRegister("cgc residual", id, &registered.residual));
    PetscCall(PetscLogEventRegister("cgc Jacobian", id, &registered.jacobian));
    PetscCall(PetscLogEventRegister("cgc contact srch", id, &registered.contact_search));
    PetscCall(PetscLogEventRegister("cgc output", id, &registered.output));
    done = true;
  }
  *events = &registered;
  PetscFunctionReturn(0);
}

}  // namespace cgc::assembly
