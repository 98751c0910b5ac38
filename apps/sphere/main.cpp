// The sphere scene (MODEL.md §3): two Neo-Hookean bodies (or a sphere on a rigid flat) brought
// into adhesive contact and pulled apart under displacement control, beside Maugis-Dugdale.
#include <petscsys.h>
#include <petsctime.h>

#include "cgc/core/interrupt.hpp"
#include "cgc/core/options.hpp"
#include "cgc/scene/sphere_report.hpp"
#include "cgc/scene/sphere_scene.hpp"

static const char help[] =
    "cgc sphere scene: adhesive contact of a sphere and a half-space against Maugis-Dugdale.\n"
    "Writes curve.csv, maugis.csv, states.csv, summary.json to -output_dir.\n\n";

static PetscErrorCode run() {
  MPI_Comm comm = PETSC_COMM_WORLD;
  PetscLogDouble t0, t1;
  PetscFunctionBeginUser;
  PetscCall(PetscTime(&t0));
  cgc::catch_stop_signals();
  cgc::scene::SphereSceneOptions opt;
  PetscCall(cgc::scene::read_sphere_options(comm, &opt));

  std::unique_ptr<cgc::assembly::Problem> problem;
  PetscCall(cgc::scene::make_sphere_problem(comm, opt, &problem));  // mesh and problem spec
  const cgc::model::maugis::Model model = cgc::scene::sphere_maugis(opt);

  cgc::path::PathFollower path(*problem, cgc::scene::sphere_path_options(opt, model));
  PetscCall(path.setup());
  PetscCall(cgc::reject_unknown_options(comm));  // (after the solvers have read theirs)
  if (cgc::help_requested()) PetscFunctionReturn(0);

  // Opened once the options are accepted: a mistyped one leaves an earlier run's results as
  // they were.
  cgc::scene::SphereReport report(comm, opt, model);
  PetscCall(report.open());
  PetscCall(path.run([&](const cgc::path::PathPoint& p) { return report.point(p); },
                     [&](const cgc::path::RecordTarget& t, const cgc::path::PathPoint& p, Vec x) {
                       return report.state(*problem, t, p, x);
                     }));
  PetscCall(PetscTime(&t1));
  PetscCall(report.finish(*problem, path, t1 - t0));
  PetscCall(cgc::warn_unused_options(comm));
  PetscFunctionReturn(0);
}

int main(int argc, char** argv) { return cgc::app_main(argc, argv, help, run); }
