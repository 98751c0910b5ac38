// The half-space oracle of the sphere scene (MODEL.md §3, issue 20): the linear-elastic
// half-space theory with cgc's own law (E4), through the whole S-curve; the same options as
// apps/sphere for the geometry, law and bodies, plus -rings and -profile. Lengths in R0, forces
// in E R0^2 in the output files.
#include <petscsys.h>

#include <optional>

#include "cgc/core/options.hpp"
#include "cgc/scene/halfspace_report.hpp"
#include "cgc/scene/halfspace_scene.hpp"

static const char help[] =
    "Half-space oracle of the sphere scene: P(u) through both limit points, pull-offs, jump-in, pressures.\n"
    "Takes apps/sphere's options (its finite-element ones have no effect) plus -rings and -profile.\n"
    "Writes DIR/curve.csv, DIR/pressure.csv, DIR/summary.json.\n\n";

static PetscErrorCode run() {
  MPI_Comm comm = PETSC_COMM_WORLD;
  cgc::scene::HalfSpaceSceneOptions opt;
  PetscFunctionBeginUser;
  PetscCall(cgc::scene::read_halfspace_options(comm, &opt));
  PetscCall(cgc::reject_unknown_options(comm));
  if (cgc::help_requested()) PetscFunctionReturn(0);

  std::optional<cgc::scene::HalfSpaceScene> scene;  // (the system has no empty state)
  cgc::scene::HalfSpaceResults results;
  PetscCall(cgc::guard(comm, [&] {
    scene.emplace(cgc::scene::halfspace_scene(opt));
    results = cgc::scene::run_halfspace(*scene);
  }));
  PetscCall(cgc::scene::write_halfspace_report(comm, *scene, results));
  PetscFunctionReturn(0);
}

int main(int argc, char** argv) { return cgc::app_main(argc, argv, help, run); }
