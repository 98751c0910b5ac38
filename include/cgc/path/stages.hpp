#pragma once
// The log stages of path following, so that -log_view says where a run's time goes: the steps
// (the Newton solves of states), the relaxations of jumps, and the border solves (tangents).
#include <petsclog.h>

namespace cgc::path {

struct LogStages {
  PetscLogStage step = 0, relax = 0, tangent = 0;
};

// Registered once per process, however many followers it makes.
inline PetscErrorCode log_stages(LogStages* stages) {
  static LogStages ids;
  static bool registered = false;
  PetscFunctionBeginUser;
  if (!registered) {
    PetscCall(PetscLogStageRegister("cgc path step", &ids.step));
    PetscCall(PetscLogStageRegister("cgc jump relax", &ids.relax));
    PetscCall(PetscLogStageRegister("cgc tangent", &ids.tangent));
    registered = true;
  }
  *stages = ids;
  PetscFunctionReturn(0);
}

}  // namespace cgc::path
