#pragma once
// Stopping a long run by hand without losing it: after catch_stop_signals(), SIGUSR1 (which
// mpirun forwards to every rank), SIGTERM or SIGINT sent to the ranks asks the path follower to
// stop after the state it is working on, and the run then ends like one that did not complete:
// curve, summary (completed: "no: stopped by a signal") and last converged state kept.
#include <mpi.h>
#include <petscsys.h>

namespace cgc {

void catch_stop_signals();
// Forgets a signal already received: the next path in the same process (a test, a sweep) runs.
void forget_stop_request();

// Collective: true on every rank once any rank has been signalled (ranks stop together, at the
// same point of the path, so that no collective operation is left waiting).
PetscErrorCode stop_requested(MPI_Comm comm, bool* stop);

}  // namespace cgc
