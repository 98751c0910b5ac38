// The indent scene (MODEL.md §4): a rigid Vickers pyramid pressed into a thin Neo-Hookean film
// to 0.5 R0 of travel and pulled out again, weak to very strong adhesion.
#include <petscsys.h>
#include <petsctime.h>

#include "cgc/core/interrupt.hpp"
#include "cgc/core/options.hpp"
#include "cgc/scene/checkpointed_run.hpp"
#include "cgc/scene/indent_report.hpp"
#include "cgc/scene/indent_scene.hpp"

static const char help[] =
    "cgc indent scene: Vickers pyramid into a film bonded to a rigid substrate.\n"
    "Writes curve.csv, minima.csv (the least forces located between states), summary.json,\n"
    "fields.xmf/.h5 (at the turn) and checkpoint.bin to -output_dir;\n"
    "-resume goes on from the checkpoint there.\n\n";

static PetscErrorCode run() {
  MPI_Comm comm = PETSC_COMM_WORLD;
  PetscLogDouble started;
  PetscFunctionBeginUser;
  PetscCall(PetscTime(&started));
  cgc::catch_stop_signals();
  cgc::scene::IndentSceneOptions opt;
  PetscCall(cgc::scene::read_indent_options(comm, &opt));

  std::unique_ptr<cgc::assembly::Problem> problem;
  PetscCall(cgc::scene::make_indent_problem(comm, opt, &problem));  // mesh and problem spec

  cgc::path::PathFollower path(*problem, cgc::scene::indent_path_options(opt));
  PetscCall(path.setup());
  PetscCall(cgc::reject_unknown_options(comm));  // (after the solvers have read theirs)
  if (cgc::help_requested()) PetscFunctionReturn(0);

  cgc::scene::CheckpointedRun pieces(*problem, opt.output_dir, cgc::scene::indent_scene_name(opt),
                                     opt.checkpoint_interval, started);
  if (opt.resume) PetscCall(pieces.resume(path));
  cgc::scene::IndentReport report(comm, opt);
  PetscCall(report.open(pieces));
  PetscCall(path.run([&](const cgc::path::PathPoint& p) { return report.point(p); },
                     [&](const cgc::path::RecordTarget& t, const cgc::path::PathPoint& p, Vec x) {
                       return report.state(*problem, t, p, x);
                     },
                     [&] { return pieces.settled(path); }));
  PetscCall(pieces.save(path));
  PetscCall(report.finish(*problem, path, pieces));
  PetscCall(cgc::warn_unused_options(comm));
  PetscFunctionReturn(0);
}

int main(int argc, char** argv) { return cgc::app_main(argc, argv, help, run); }
