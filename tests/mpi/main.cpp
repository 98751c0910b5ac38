// MPI test runner: PETSc lives for the whole Catch2 session; every rank runs every test in the
// same declared order, so collective calls inside the tests match up across ranks.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <petscsys.h>

int main(int argc, char** argv) {
  if (PetscInitialize(&argc, &argv, nullptr, nullptr)) return 1;
  Catch::Session session;
  session.configData().runOrder = Catch::RunTests::InDeclarationOrder;
  int failed = session.run(argc, argv);
  int failed_anywhere = 0;
  MPI_Allreduce(&failed, &failed_anywhere, 1, MPI_INT, MPI_MAX, PETSC_COMM_WORLD);
  if (PetscFinalize()) return 1;
  return failed_anywhere ? 1 : 0;
}
