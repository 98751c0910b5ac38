#include "cgc/core/interrupt.hpp"

#include <csignal>

namespace cgc {

namespace {
volatile std::sig_atomic_t signalled = 0;
extern "C" void note_signal(int) { signalled = 1; }
}  // namespace

// Installed after PetscInitialize, so these replace PETSc's own handler (which would abort).
void catch_stop_signals() {
  for (int s : {SIGUSR1, SIGTERM, SIGINT}) std::signal(s, note_signal);
}

void forget_stop_request() { signalled = 0; }

PetscErrorCode stop_requested(MPI_Comm comm, bool* stop) {
  int mine = signalled ? 1 : 0, any = 0;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_MAX, comm));
  *stop = any != 0;
  PetscFunctionReturn(0);
}

}  // namespace cgc
