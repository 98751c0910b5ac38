// Maugis-Dugdale oracle for the sphere scene (MODEL.md §3): the load-approach curve over all
// branches, the pull-offs and the jump-in, and the pressure at given contact radii. Lengths in
// the unit of r0, stresses in the unit of E1; CSV columns "_over_R" are scaled by R and E1 R^2.
#include <petscsys.h>

#include <optional>

#include "cgc/core/options.hpp"
#include "cgc/scene/maugis_report.hpp"
#include "cgc/scene/maugis_scene.hpp"

static const char help[] =
    "Maugis-Dugdale oracle: curve P(delta), pull-offs, jump-in, pressures (MODEL.md section 3).\n"
    "Writes DIR/maugis.csv, DIR/pressure.csv, DIR/summary.json.\n\n";

static PetscErrorCode run() {
  MPI_Comm comm = PETSC_COMM_WORLD;
  cgc::scene::MaugisSceneOptions opt;
  PetscFunctionBeginUser;
  PetscCall(cgc::scene::read_maugis_options(comm, &opt));
  PetscCall(cgc::reject_unknown_options(comm));
  if (cgc::help_requested()) PetscFunctionReturn(0);

  std::optional<cgc::scene::MaugisScene> scene;  // (the models have no empty state)
  PetscCall(cgc::guard(comm, [&] { scene.emplace(cgc::scene::maugis_scene(opt)); }));
  PetscCall(cgc::scene::write_maugis_report(comm, *scene));
  PetscFunctionReturn(0);
}

int main(int argc, char** argv) { return cgc::app_main(argc, argv, help, run); }
