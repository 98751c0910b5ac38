#include "cgc/scene/indent_report.hpp"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>

#include "cgc/core/options.hpp"
#include "cgc/assembly/field_sampler.hpp"
#include "cgc/io/fields.hpp"

namespace cgc::scene {

namespace {
const char* const columns = "u_over_R0,P_over_ER02,branch,newton_its,seconds";

// The least forces (in r0 and E r0^2): over the states, the minima located between them (a
// minimum between states is what the experiment sees, wherever the states fell), and the limit
// points the jumps left from (a pull-off at a limit point, where P falls to it).
struct LeastForces {
  double P_max_travel = NAN, P_attract = 0, P_least_unloading = NAN, u_least_unloading = NAN;
  const char* least_unloading_at = "none";
  long newton_its = 0;
};

LeastForces least_forces(const IndentSceneOptions& o, const path::PathFollower& path) {
  const double R0 = o.R0();
  LeastForces f;
  double best = 1e300;
  auto least = [&](const path::PathPoint& p, const char* at) {
    if (!p.retracting && p.u <= o.gap * R0 + o.path.record_tol) f.P_attract = std::min(f.P_attract, p.P);
    if (p.retracting && !(p.P >= f.P_least_unloading))  // (NaN: none yet)
      f.P_least_unloading = p.P, f.u_least_unloading = p.u, f.least_unloading_at = at;
  };
  for (const path::PathPoint& p : path.path()) {
    f.newton_its += p.newton_its;
    if (!p.retracting && std::abs(p.u - o.u_max * R0) < best) best = std::abs(p.u - o.u_max * R0), f.P_max_travel = p.P;
    least(p, "a state");
  }
  for (const path::PathPoint& p : path.minima()) f.newton_its += p.newton_its, least(p, "a minimum located between states");
  for (const path::Jump& j : path.jumps()) {
    path::PathPoint limit;
    limit.u = j.u, limit.P = j.P_limit, limit.retracting = j.kind == path::Jump::Kind::pull_off;
    if (std::isfinite(j.P_limit)) least(limit, "a limit point (extrapolated from the states before it)");
  }
  // Not reached (the path stopped before the turn): null rather than the nearest state's force.
  if (best > o.path.record_tol) f.P_max_travel = NAN;
  return f;
}

// The experiment's jumps (in R0, E R0^2): the jump-in (the first; at the start when the film
// jumps to the tip at once), the snaps of the contact front, the pull-off.
struct Jumps {
  std::vector<double> u, from, limit, to;
  long on_loading = 0;
};

Jumps jumps_of(const path::PathFollower& path, double R0, double F) {
  Jumps s;
  for (const path::Jump& j : path.jumps()) {
    s.u.push_back(j.u / R0), s.from.push_back(j.P_from / F), s.to.push_back(j.P_to / F);
    s.limit.push_back(j.P_limit / F);
    s.on_loading += j.kind == path::Jump::Kind::jump_in;
  }
  return s;
}
}  // namespace

io::Json indent_summary(MPI_Comm comm, const IndentSceneOptions& o, const path::PathFollower& path, double wall) {
  const double R0 = o.R0(), F = o.film.E * R0 * R0;
  const LeastForces f = least_forces(o, path);
  // No pull-off without the whole unloading (the least force so far is beside it).
  const double P_pulloff = path.completed() ? f.P_least_unloading : NAN;
  const Jumps jumps = jumps_of(path, R0, F);
  const bool jumps_at_once = path.u_started() < 0 || (!path.path().empty() && path.path().front().landed);
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  int size = 1;
  MPI_Comm_size(comm, &size);
  io::Json s;
  s.set("indenter", std::string(o.indenter == IndentSceneOptions::Indenter::cone ? "cone (axisymmetric)" : "pyramid"))
      .set("gamma_w", o.numbers.gamma_W)
      .set("elements_per_R0", static_cast<long>(o.mesh.elements_per_R0))
      .set("segment_over_R0", o.mesh.width)
      .set("far_side", std::string(far_side_name(o.mesh.far_side)))
      .set("P_at_u_max_over_ER02", f.P_max_travel / F)
      .set("most_attractive_before_contact_over_ER02", f.P_attract / F)
      .set("pulloff_over_ER02", P_pulloff / F)
      .set("least_force_on_unloading_over_ER02", f.P_least_unloading / F)  // so far, if stopped
      .set("least_force_on_unloading_u_over_R0", f.u_least_unloading / R0)
      .set("least_force_on_unloading_at", std::string(f.least_unloading_at))
      .set("minima_located", static_cast<long>(path.minima().size()))
      .set("path_start_u_over_R0", path.u_started() / R0)
      .set("jumps_to_the_tip_at_the_initial_gap", std::string(jumps_at_once ? "yes" : "no"))
      .set("path", std::string(following_name(chosen_path(o.path, o.numbers.gamma_W).following)))
      .set("jumps_on_loading", jumps.on_loading)
      .set("jumps_on_unloading", static_cast<long>(jumps.u.size()) - jumps.on_loading)
      .set("jump_u_over_R0", jumps.u)
      .set("jump_P_from_over_ER02", jumps.from)
      .set("jump_P_limit_over_ER02", jumps.limit)  // null: not extrapolated
      .set("jump_P_to_over_ER02", jumps.to)
      .set("completed", std::string(path.completed() ? "yes" : "no: " + path.diagnosis()))
      .set("wall_seconds", wall)
      .set("newton_iterations", f.newton_its)
      .set("steps", static_cast<long>(path.path().size()))
      .set("ranks", static_cast<long>(size))
      .set("peak_memory_MB_rank0", ru.ru_maxrss / 1024.0);
  return s;
}

IndentReport::IndentReport(MPI_Comm comm, const IndentSceneOptions& opt) : comm_(comm), opt_(opt) {}

std::string IndentReport::row(const path::PathPoint& p) const {
  const double R0 = opt_.R0(), F = opt_.film.E * R0 * R0;
  return io::csv_values({p.u / R0, p.P / F}) + "," + p.branch() + "," + std::to_string(p.newton_its) + "," +
         io::csv_values({p.seconds});
}

PetscErrorCode IndentReport::open(const CheckpointedRun& run) {
  const path::SavedRun& before = run.before();
  PetscFunctionBeginUser;
  if (run.resumed())
    PetscCall(PetscPrintf(comm_, "indent: resuming after state %d at u = %g R0 (%.1f s in %ld run(s) so far)\n",
                          static_cast<int>(before.path.path.size()) - 1, before.path.u / opt_.R0(),
                          before.wall_seconds, before.runs));
  PetscCall(io::make_directory(comm_, opt_.output_dir));
  std::vector<std::string> rows;  // (the file a killed run left is replaced at once)
  for (const path::PathPoint& p : before.path.path) rows.push_back(row(p));
  PetscCall(curve_.open(comm_, opt_.output_dir + "/curve.csv", columns, rows));
  {
    // (The mesh again, as the problem has it only distributed: a fraction of a second.)
    const mesh::CellMesh m = indent_mesh(opt_);
    quality_ = mesh::mesh_quality(m);
    PetscCall(PetscPrintf(comm_, "mesh: %d cells, %d nodes; largest aspect ratio %.3g, smallest scaled Jacobian %.3g\n",
                          m.num_cells(), m.num_nodes(), quality_.max_aspect_ratio, quality_.min_scaled_jacobian));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode IndentReport::point(const path::PathPoint& p) {
  PetscFunctionBeginUser;
  PetscCall(curve_.row(row(p)));
  PetscFunctionReturn(0);
}

PetscErrorCode IndentReport::state(assembly::Problem& problem, const path::RecordTarget& target,
                                   const path::PathPoint& p, Vec X) {
  PetscFunctionBeginUser;
  if (target.id == indent_record_u_max) PetscCall(write_fields(problem, p, X));
  PetscFunctionReturn(0);
}

// The film at state X in the indenter's frame: the substrate fixed, the indenter lowered by u.
PetscErrorCode IndentReport::write_fields(assembly::Problem& problem, const path::PathPoint& p, Vec X) {
  Vec x;
  const PetscScalar* a;
  PetscInt n;
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  // X is the bordered state [x; u]: the problem reads only its x part (same layout, shorter).
  PetscCall(VecGetLocalSize(problem.template_vector(), &n));
  PetscCall(VecGetArrayRead(X, &a));
  PetscCall(VecCreateMPIWithArray(comm_, 1, n, PETSC_DECIDE, a, &x));
  // The tip in the mesh's coordinates: (x, y, z), or (r, z) for the cone's round film.
  const bool round = opt_.indenter == IndentSceneOptions::Indenter::cone;
  const Vec3 tip = round ? Vec3(0, opt_.gap * opt_.R0(), 0) : Vec3(0, 0, opt_.gap * opt_.R0());
  const size_t D = round ? 2 : 3;
  mesh::FieldMesh mesh;
  PetscCall(assembly::field_mesh(problem, x, p.u, &mesh, &tip));
  PetscCall(VecDestroy(&x));
  PetscCall(VecRestoreArrayRead(X, &a));
  {  // z, the last coordinate, into the indenter's frame
    for (size_t i = D - 1; i < mesh.coords.size(); i += D) mesh.coords[i] -= p.u;
    for (size_t i = D - 1; i < mesh.point_fields[0].values.size(); i += D) mesh.point_fields[0].values[i] -= p.u;
  }
  PetscCall(guard(comm_, [&] { io::write_xdmf(comm_, opt_.output_dir + "/fields", {{p.u / opt_.R0(), mesh}}); }));
  PetscFunctionReturn(0);
}

PetscErrorCode IndentReport::finish(const assembly::Problem& problem, const path::PathFollower& path,
                                    const CheckpointedRun& run) {
  std::vector<std::string> minima;  // the least forces located between states (PathOptions::minimum_du)
  double piece, whole;
  PetscFunctionBeginUser;
  for (const path::PathPoint& p : path.minima()) minima.push_back(row(p));
  PetscCall(io::write_csv(comm_, opt_.output_dir + "/minima.csv", columns, minima));
  PetscCall(run.seconds(&piece, &whole));
  io::Json summary = indent_summary(comm_, opt_, path, whole);
  summary.set("runs", run.runs());
  summary.set("dofs", static_cast<long>(problem.global_dofs()));
  if (opt_.mesh.refine_h > 0)
    summary.set("refine_h", opt_.mesh.refine_h).set("refine_radius_over_R0", opt_.mesh.refine_radius).set("refine_depth_over_R0", opt_.mesh.refine_depth);
  summary.set("mesh_max_aspect_ratio", quality_.max_aspect_ratio).set("mesh_min_scaled_jacobian", quality_.min_scaled_jacobian);
  PetscCall(io::write_text(comm_, opt_.output_dir + "/summary.json", summary.str() + "\n"));
  PetscCall(PetscPrintf(comm_, "indent: %s, %d states, %.1f s\n", path.completed() ? "completed" : path.diagnosis().c_str(),
                        static_cast<int>(path.path().size()), piece));
  PetscFunctionReturn(0);
}

}  // namespace cgc::scene
