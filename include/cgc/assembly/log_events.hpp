#pragma once
// The assembly's PETSc log events, so that -log_view shows where the time of the path
// follower's stages goes: residual and Jacobian evaluations, the contact search (gathering a
// neighbour surface and refitting its search tree) and the output sampling.
#include <petsclog.h>

namespace cgc::assembly {

struct LogEvents {
  PetscLogEvent residual, jacobian, contact_search, output;
};

// Registers the events on the first call (one class "cgc assembly" for all of them).
PetscErrorCode log_events(const LogEvents** events);

}  // namespace cgc::assembly
