// The sphere scene (MODEL.md §3): two Neo-Hookean bodies (or a sphere on a rigid flat) brought
// into adhesive contact and pulled apart under displacement control, beside Maugis-Dugdale.
#include <petscsys.h>
#include <petsctime.h>

#include "cgc/interrupt.hpp"
#include "cgc/options.hpp"
#include "cgc/output.hpp"
#include "cgc/sphere_report.hpp"
#include "cgc/sphere_scene.hpp"

static const char help[] =
    "cgc sphere scene: adhesive contact of a sphere and a half-space against Maugis-Dugdale.\n"
    "Writes curve.csv, maugis.csv, states.csv, summary.json to -output_dir.\n\n";

static PetscErrorCode run() {
  PetscLogDouble t0, t1;
  MPI_Comm comm = PETSC_COMM_WORLD;
  PetscFunctionBeginUser;
  PetscCall(PetscTime(&t0));
  cgc::SphereSceneOptions opt;
  PetscCall(cgc::read_sphere_options(comm, &opt));
  PetscCall(cgc::make_directory(comm, opt.output_dir));

  cgc::CellMesh mesh;
  PetscCall(cgc::guard(comm, [&] { mesh = cgc::sphere_mesh(opt); }));
  std::unique_ptr<cgc::Problem> problem;
  PetscCall(cgc::make_problem(comm, mesh, cgc::partitioner_from_name(opt.partitioner), cgc::sphere_problem_spec(opt), &problem));

  const cgc::maugis::Model model = cgc::sphere_maugis(opt);
  cgc::PathFollower path(*problem, cgc::sphere_path_options(opt, model));
  PetscCall(path.setup());
  PetscCall(cgc::reject_unknown_options(comm));  // (after the solvers have read theirs)
  // Opened once the options are accepted: a mistyped one leaves an earlier run's results as
  // they were.
  cgc::SphereReport report(comm, opt, model);
  PetscCall(report.open());

  PetscCall(path.run([&](const cgc::PathPoint& p) { return report.point(p); },
                     [&](const cgc::RecordTarget& t, const cgc::PathPoint& p, Vec x) {
                       return report.state(*problem, t, p, x);
                     }));
  PetscCall(PetscTime(&t1));
  PetscCall(report.finish(*problem, path, t1 - t0));
  PetscCall(cgc::warn_unused_options(comm));
  PetscFunctionReturn(0);
}

int main(int argc, char** argv) {
  PetscCall(PetscInitialize(&argc, &argv, nullptr, help));
  PetscCall(cgc::accept_cgc_prefix());
  cgc::catch_stop_signals();
  PetscCall(run());
  PetscCall(PetscFinalize());
  return 0;
}
