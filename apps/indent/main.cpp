// The indent scene (MODEL.md §4): a rigid Vickers pyramid pressed into a thin Neo-Hookean film
// to 0.5 R0 of travel and pulled out again, weak to very strong adhesion.
#include <petscsys.h>
#include <petsctime.h>
#include <sys/resource.h>

#include <algorithm>
#include <cmath>

#include "cgc/assembly/field_sampler.hpp"
#include "cgc/path/checkpoint.hpp"
#include "cgc/io/fields.hpp"
#include "cgc/scene/indent_scene.hpp"
#include "cgc/core/interrupt.hpp"
#include "cgc/core/options.hpp"
#include "cgc/io/output.hpp"

static const char help[] =
    "cgc indent scene: Vickers pyramid into a film bonded to a rigid substrate.\n"
    "Writes curve.csv, minima.csv (the least forces located between states), summary.json,\n"
    "fields.xmf/.h5 (at the turn) and checkpoint.bin to -output_dir;\n"
    "-resume goes on from the checkpoint there.\n\n";

// The film at state x in the indenter's frame: the substrate fixed, the indenter lowered by u.
static PetscErrorCode write_fields(cgc::assembly::Problem& problem, const cgc::scene::IndentSceneOptions& o, const cgc::path::PathPoint& p,
                                   Vec X) {
  Vec x;
  const PetscScalar* a;
  PetscInt n;
  MPI_Comm comm = PETSC_COMM_WORLD;
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(VecGetLocalSize(problem.template_vector(), &n));
  PetscCall(VecGetArrayRead(X, &a));
  PetscCall(VecCreateMPIWithArray(comm, 1, n, PETSC_DECIDE, a, &x));
  // The tip in the mesh's coordinates: (x, y, z), or (r, z) for the cone's round film.
  const bool round = o.indenter == cgc::scene::IndentSceneOptions::Indenter::cone;
  const cgc::Vec3 tip = round ? cgc::Vec3(0, o.gap * o.R0(), 0) : cgc::Vec3(0, 0, o.gap * o.R0());
  const size_t D = round ? 2 : 3;
  cgc::mesh::FieldMesh mesh;
  PetscCall(cgc::assembly::field_mesh(problem, x, p.u, &mesh, &tip));
  PetscCall(VecDestroy(&x));
  PetscCall(VecRestoreArrayRead(X, &a));
  if (rank == 0) {  // z, the last coordinate, into the indenter's frame
    for (size_t i = D - 1; i < mesh.coords.size(); i += D) mesh.coords[i] -= p.u;
    for (size_t i = D - 1; i < mesh.point_fields[0].values.size(); i += D) mesh.point_fields[0].values[i] -= p.u;
  }
  PetscCall(cgc::guard(comm, [&] {
    if (rank == 0) cgc::io::write_xdmf(o.output_dir + "/fields", {{p.u / o.R0(), mesh}});
  }));
  PetscFunctionReturn(0);
}

// The summary of the traced path (lengths in R0, forces in E R0^2).
static cgc::io::Json summarise(const cgc::scene::IndentSceneOptions& o, const cgc::path::PathFollower& path, double wall) {
  const double R0 = o.R0(), F = o.E * R0 * R0;
  double P_max_travel = NAN, P_attract = 0, P_pulloff = NAN, P_least_unloading = NAN, best = 1e300;
  double u_least_unloading = NAN;
  const char* least_unloading_at = "none";
  long its = 0;
  // The least forces: over the states, the minima located between them (a minimum between
  // states is what the experiment sees, wherever the states fell), and the limit points the
  // jumps left from (a pull-off at a limit point, where P falls to it).
  auto least = [&](const cgc::path::PathPoint& p, const char* at) {
    if (!p.retracting && p.u <= o.gap * R0 + o.path.record_tol) P_attract = std::min(P_attract, p.P);
    if (p.retracting && !(p.P >= P_least_unloading))  // (NaN: none yet)
      P_least_unloading = p.P, u_least_unloading = p.u, least_unloading_at = at;
  };
  for (const cgc::path::PathPoint& p : path.path()) {
    its += p.newton_its;
    if (!p.retracting && std::abs(p.u - o.u_max * R0) < best) best = std::abs(p.u - o.u_max * R0), P_max_travel = p.P;
    least(p, "a state");
  }
  for (const cgc::path::PathPoint& p : path.minima()) its += p.newton_its, least(p, "a minimum located between states");
  for (const cgc::path::Jump& j : path.jumps()) {
    cgc::path::PathPoint limit;
    limit.u = j.u, limit.P = j.P_limit, limit.retracting = j.kind == cgc::path::Jump::Kind::pull_off;
    if (std::isfinite(j.P_limit)) least(limit, "a limit point (extrapolated from the states before it)");
  }
  if (path.completed()) P_pulloff = P_least_unloading;
  // Not reached (the path stopped before the turn): null rather than the nearest state's force;
  // likewise no pull-off without the whole unloading (the least force so far is beside it).
  if (best > o.path.record_tol) P_max_travel = NAN;
  // The experiment's jumps: the jump-in (the first; at the start when the film jumps to the tip
  // at once), the snaps of the contact front, the pull-off.
  std::vector<double> jump_u, jump_from, jump_limit, jump_to;
  long loading_jumps = 0;
  for (const cgc::path::Jump& j : path.jumps()) {
    jump_u.push_back(j.u / R0), jump_from.push_back(j.P_from / F), jump_to.push_back(j.P_to / F);
    jump_limit.push_back(j.P_limit / F);
    loading_jumps += j.kind == cgc::path::Jump::Kind::jump_in;
  }
  const bool jumps_at_once = path.u_started() < 0 ||
                             (!path.path().empty() && path.path().front().landed);
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  PetscMPIInt size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  cgc::io::Json s;
  s.set("indenter", std::string(o.indenter == cgc::scene::IndentSceneOptions::Indenter::cone ? "cone (axisymmetric)" : "pyramid"))
      .set("gamma_w", o.gamma_W)
      .set("elements_per_R0", static_cast<long>(o.mesh.elements_per_R0))
      .set("P_at_u_max_over_ER02", P_max_travel / F)
      .set("most_attractive_before_contact_over_ER02", P_attract / F)
      .set("pulloff_over_ER02", P_pulloff / F)
      .set("least_force_on_unloading_over_ER02", P_least_unloading / F)  // so far, if stopped
      .set("least_force_on_unloading_u_over_R0", u_least_unloading / R0)
      .set("least_force_on_unloading_at", std::string(least_unloading_at))
      .set("minima_located", static_cast<long>(path.minima().size()))
      .set("path_start_u_over_R0", path.u_started() / R0)
      .set("jumps_to_the_tip_at_the_initial_gap", std::string(jumps_at_once ? "yes" : "no"))
      .set("path", std::string(o.path.following == cgc::path::PathOptions::Following::jump ? "jump" : "trace"))
      .set("jumps_on_loading", loading_jumps)
      .set("jumps_on_unloading", static_cast<long>(jump_u.size()) - loading_jumps)
      .set("jump_u_over_R0", jump_u)
      .set("jump_P_from_over_ER02", jump_from)
      .set("jump_P_limit_over_ER02", jump_limit)  // null: not extrapolated
      .set("jump_P_to_over_ER02", jump_to)
      .set("completed", std::string(path.completed() ? "yes" : "no: " + path.diagnosis()))
      .set("wall_seconds", wall)
      .set("newton_iterations", its)
      .set("steps", static_cast<long>(path.path().size()))
      .set("ranks", static_cast<long>(size))
      .set("peak_memory_MB_rank0", ru.ru_maxrss / 1024.0);
  return s;
}

static PetscErrorCode run() {
  PetscLogDouble t0, t1;
  MPI_Comm comm = PETSC_COMM_WORLD;
  PetscFunctionBeginUser;
  PetscCall(PetscTime(&t0));
  cgc::scene::IndentSceneOptions opt;
  PetscCall(cgc::scene::read_indent_options(comm, &opt));
  PetscCall(cgc::io::make_directory(comm, opt.output_dir));

  cgc::mesh::CellMesh mesh;
  PetscCall(cgc::guard(comm, [&] { mesh = cgc::scene::indent_mesh(opt); }));
  std::unique_ptr<cgc::assembly::Problem> problem;
  PetscCall(cgc::assembly::make_problem(comm, mesh, cgc::mesh::partitioner_from_name(opt.partitioner), cgc::scene::indent_problem_spec(opt), &problem));

  cgc::path::PathFollower path(*problem, cgc::scene::indent_path_options(opt));
  PetscCall(path.setup());
  PetscCall(cgc::reject_unknown_options(comm));
  // The runs before this one, if it resumes one (none: runs 0).
  const std::string checkpoint_file = opt.output_dir + "/checkpoint.bin";
  cgc::path::SavedRun before;
  before.scene = cgc::scene::indent_scene_name(opt);
  before.runs = 0;
  if (opt.resume) {
    PetscCall(cgc::path::read_checkpoint(checkpoint_file, before.scene, *problem, &before));
    PetscCheck(!before.path.completed, comm, PETSC_ERR_USER_INPUT,
               "-resume: the run in %s has completed; nothing to go on with", opt.output_dir.c_str());
    PetscCall(path.resume(before.path));
    PetscCall(PetscPrintf(comm, "indent: resuming after state %d at u = %g R0 (%.1f s in %ld run(s) so far)\n",
                          static_cast<int>(before.path.path.size()) - 1, before.path.u / opt.R0(),
                          before.wall_seconds, before.runs));
  }
  const char* columns = "u_over_R0,P_over_ER02,branch,newton_its,seconds";
  cgc::io::CsvFile curve;
  PetscCall(curve.open(comm, opt.output_dir + "/curve.csv", columns));
  const double R0 = opt.R0(), F = opt.E * R0 * R0;
  auto line = [&](const cgc::path::PathPoint& p) {
    return cgc::io::csv_values({p.u / R0, p.P / F}) + "," + p.branch() + "," + std::to_string(p.newton_its) + "," +
           cgc::io::csv_values({p.seconds});
  };
  auto row = [&](const cgc::path::PathPoint& p) { return curve.row(line(p)); };
  for (const cgc::path::PathPoint& p : before.path.path) PetscCall(row(p));
  PetscLogDouble saved_at = t0;
  auto save = [&]() -> PetscErrorCode {
    PetscFunctionBeginUser;
    cgc::path::SavedRun now;
    now.scene = before.scene;
    PetscCall(PetscTime(&saved_at));
    now.wall_seconds = before.wall_seconds + (saved_at - t0);
    now.runs = before.runs + 1;
    PetscCall(path.checkpoint(&now.path));
    PetscCall(cgc::path::write_checkpoint(checkpoint_file, *problem, now));
    PetscFunctionReturn(0);
  };
  PetscCall(path.run(
      row,
      [&](const cgc::path::RecordTarget& t, const cgc::path::PathPoint& p, Vec X) {
        return t.id == cgc::scene::indent_record_u_max ? write_fields(*problem, opt, p, X) : 0;
      },
      [&]() -> PetscErrorCode {
        PetscLogDouble now;
        PetscCall(PetscTime(&now));
        return now - saved_at >= opt.checkpoint_interval ? save() : 0;
      }));
  PetscCall(save());
  cgc::io::CsvFile minima;  // the least forces located between states (PathOptions::minimum_du)
  PetscCall(minima.open(comm, opt.output_dir + "/minima.csv", columns));
  for (const cgc::path::PathPoint& p : path.minima()) PetscCall(minima.row(line(p)));
  PetscCall(PetscTime(&t1));
  cgc::io::Json summary = summarise(opt, path, before.wall_seconds + (t1 - t0));
  summary.set("runs", before.runs + 1);
  summary.set("dofs", static_cast<long>(problem->global_dofs()));
  PetscCall(cgc::io::write_text(comm, opt.output_dir + "/summary.json", summary.str() + "\n"));
  PetscCall(PetscPrintf(comm, "indent: %s, %d states, %.1f s\n", path.completed() ? "completed" : path.diagnosis().c_str(),
                        static_cast<int>(path.path().size()), t1 - t0));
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
