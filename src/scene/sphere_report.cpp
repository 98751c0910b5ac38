#include "cgc/scene/sphere_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "cgc/assembly/field_sampler.hpp"
#include "cgc/core/options.hpp"

namespace cgc::scene {

namespace {
double gap() { return model::equilibrium_gap(model::InteractionLaw{}); }

std::string format_e(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6e", v);
  return text;
}
}  // namespace

MaugisByContactRadius maugis_by_contact_radius(const model::maugis::Model& model, double a_max) {
  MaugisByContactRadius m;
  const int n = 4000;
  for (int k = 1; k <= n; ++k) {
    const double a = a_max * k / n;
    const model::maugis::ContactState s = model.at_contact_radius(a);
    if (s.r_s <= 0 || (!m.r_s.empty() && s.r_s <= m.r_s.back())) continue;
    m.r_s.push_back(s.r_s);
    m.P.push_back(s.P);
    m.u.push_back(s.delta - gap());
  }
  return m;
}

bool MaugisByContactRadius::interpolate(double r, double* P_out, double* u_out) const {
  if (r_s.size() < 2 || r < r_s.front() || r > r_s.back()) return false;
  const size_t k = std::min<size_t>(std::upper_bound(r_s.begin(), r_s.end(), r) - r_s.begin(), r_s.size() - 1);
  const double t = (r - r_s[k - 1]) / (r_s[k] - r_s[k - 1]);
  *P_out = P[k - 1] + t * (P[k] - P[k - 1]);
  *u_out = u[k - 1] + t * (u[k] - u[k - 1]);
  return true;
}

MaugisComparison compare_with_maugis(const std::vector<path::PathPoint>& path, const std::vector<path::Jump>& jumps,
                                     const model::maugis::Model& model, double R, const std::vector<path::PathPoint>& minima) {
  MaugisComparison c;
  const MaugisByContactRadius m = maugis_by_contact_radius(model, 0.6 * R);
  const double Pc = std::abs(model.load_control_pulloff().P);
  c.pulloff_load = std::numeric_limits<double>::infinity();
  for (const path::PathPoint& p : minima) c.pulloff_load = std::min(c.pulloff_load, p.P);
  for (const path::PathPoint& p : path) {
    c.pulloff_load = std::min(c.pulloff_load, p.P);
    double PM, uM;
    if (p.retracting || p.a < 0.05 * R || p.a > 0.2 * R || !m.interpolate(p.a, &PM, &uM)) continue;
    c.P_error_max = std::max(c.P_error_max, std::abs(p.P - PM) / Pc);
    c.u_error_max = std::max(c.u_error_max, std::abs(p.u - uM) / R);
    ++c.compared_states;
  }
  if (!std::isfinite(c.pulloff_load)) c.pulloff_load = std::numeric_limits<double>::quiet_NaN();  // no state
  for (const path::Jump& j : jumps) {
    if (j.kind == path::Jump::Kind::pull_off && !c.has_pulloff_displacement) {
      c.pulloff_displacement = std::isfinite(j.P_limit) ? j.P_limit : j.P_from;  // at the limit point if known
      c.has_pulloff_displacement = true;
    }
    if (j.kind == path::Jump::Kind::jump_in && !c.has_jumpin) {
      c.jumpin_u = j.u;
      c.has_jumpin = true;
    }
  }
  return c;
}

SphereReport::SphereReport(MPI_Comm comm, const SphereSceneOptions& opt, const model::maugis::Model& model)
    : comm_(comm), opt_(opt), model_(model), dir_(opt.output_dir + "/"), targets_(sphere_path_options(opt, model).record),
      paired_(targets_.size()) {}

PetscErrorCode SphereReport::open() {
  PetscFunctionBeginUser;
  PetscCall(io::make_directory(comm_, opt_.output_dir));
  PetscCall(curve_.open(comm_, dir_ + "curve.csv", "u_over_R0,P_over_ER02,a_over_R0,branch,newton_its,seconds"));
  PetscCall(states_.open(comm_, dir_ + "states.csv", "state,r_over_R0,p_over_E,p_maugis_over_E"));
  PetscCall(write_maugis_curve());
  PetscFunctionReturn(0);
}

// Maugis' curve over all branches, in the CGC approach u = delta - 15^(-1/6) r0.
PetscErrorCode SphereReport::write_maugis_curve() {
  const double R = opt_.R(), E = opt_.sphere.E;
  PetscFunctionBeginUser;
  const model::maugis::ContactState edge = model_.dimensional(model::maugis::contact_edge(model_.lambda()));
  std::vector<std::string> rows{io::csv_values({(edge.delta - gap()) / R, edge.P / (E * R * R), 0.0, 0.0})};
  for (int k = 1; k <= 600; ++k) {
    const double a = 0.5 * R * std::pow(k / 600.0, 1.5);
    const model::maugis::ContactState s = model_.at_contact_radius(a);
    rows.push_back(io::csv_values({(s.delta - gap()) / R, s.P / (E * R * R), s.a / R, s.r_s / R}));
  }
  PetscCall(io::write_csv(comm_, dir_ + "maugis.csv", "u_over_R0,P_over_ER02,a_over_R0,rs_over_R0", rows));
  PetscFunctionReturn(0);
}

PetscErrorCode SphereReport::point(const path::PathPoint& p) {
  const double R = opt_.R(), E = opt_.sphere.E;
  PetscFunctionBeginUser;
  PetscCall(curve_.row(io::csv_values({p.u / R, p.P / (E * R * R), p.a / R}) + "," + p.branch() + "," +
                       std::to_string(p.newton_its) + "," + io::csv_values({p.seconds})));
  PetscFunctionReturn(0);
}

// The traction along the sphere's surface beside Maugis' pressure of the paired state.
PetscErrorCode SphereReport::state(assembly::Problem& problem, const path::RecordTarget& target, const path::PathPoint& p, Vec x) {
  const double R = opt_.R(), E = opt_.sphere.E;
  std::vector<assembly::PressureSample> samples;
  PetscFunctionBeginUser;
  PetscCheck(target.id >= 0 && target.id < static_cast<int>(opt_.record_a.size()), comm_, PETSC_ERR_ARG_OUTOFRANGE,
             "SphereReport::state: no record_a for the target %s", target.label.c_str());
  const double a = opt_.record_a[target.id], a_maugis = a * R;
  // x is the bordered state [x; u]: the problem reads only its x part (same layout, shorter).
  Vec xv;
  const PetscScalar* arr;
  PetscInt n;
  PetscCall(VecGetLocalSize(problem.template_vector(), &n));
  PetscCall(VecGetArrayRead(x, &arr));
  PetscCall(VecCreateMPIWithArray(comm_, 1, n, PETSC_DECIDE, arr, &xv));
  PetscCall(problem.pressure_profile(xv, p.u, sphere_body, &samples));
  mesh::FieldMesh fields;
  PetscCall(assembly::field_mesh(problem, xv, p.u, &fields));
  fields_.emplace_back(a_maugis / R, std::move(fields));
  PetscCall(VecDestroy(&xv));
  PetscCall(VecRestoreArrayRead(x, &arr));
  const model::maugis::ContactState ms = model_.at_contact_radius(a_maugis);
  for (const assembly::PressureSample& s : samples) {
    if (s.radius > 0.6 * R) break;
    PetscCall(states_.row(std::to_string(a) + "," +
                          io::csv_values({s.radius / R, s.traction / E, model_.pressure(ms, s.radius) / E})));
  }
  paired_[target.id] = p;
  PetscFunctionReturn(0);
}

namespace {
// The state at step k of the path (or interpolated in the step to it) with its part.
PairedState with_part(const std::vector<path::PathPoint>& path, const path::PathPoint& p) {
  const std::vector<path::PathPoint> before(path.begin(), path.begin() + std::min<size_t>(p.step + 1, path.size()));
  return PairedState{p, path::approach_parts(before).last()};
}
}  // namespace

// Per target: the state recorded (or why none), and the state at Maugis' approach u on the
// same branch, interpolated between the traced states.
io::Json SphereReport::states_json(const std::vector<path::PathPoint>& path) const {
  const PairingUnits U{opt_.R(), opt_.sphere.E * opt_.R() * opt_.R(), gap()};
  io::Json j;
  for (size_t k = 0; k < targets_.size(); ++k) {
    const path::RecordTarget& t = targets_[k];
    const double a = opt_.record_a[t.id] * opt_.R();
    std::optional<PairedState> paired, at_u;
    if (paired_[k]) paired = with_part(path, *paired_[k]);
    if (const auto p = path::crossing_on_part(path, at_maugis_u(t, model_, a, U.gap))) at_u = with_part(path, *p);
    j.set(t.label, pairing_json(t, model_, a, paired, at_u, path, U));
  }
  return j;
}

PetscErrorCode SphereReport::finish(assembly::Problem& problem, const path::PathFollower& path, double wall_seconds) {
  const double R = opt_.R(), E = opt_.sphere.E, F = E * R * R;
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm_, &size));
  const MaugisComparison c = compare_with_maugis(path.path(), path.jumps(), model_, R, path.minima());
  const model::maugis::ContactState pl = model_.load_control_pulloff(), pd = model_.displacement_control_pulloff();
  const auto jump = model_.jump_in();
  long its = 0;
  for (const path::PathPoint& p : path.path()) its += p.newton_its;
  model::InteractionLaw law;
  law.w0 = opt_.w0();
  io::Json pulloff, maugis, errors, cost;
  pulloff.set("load_control", c.pulloff_load / F).set("displacement_control", c.has_pulloff_displacement ? c.pulloff_displacement / F : NAN);
  maugis.set("pulloff_load_control_P_over_ER02", pl.P / F)
      .set("pulloff_displacement_control_P_over_ER02", pd.P / F)
      .set("jumpin_u_over_R0", (jump.first.delta - gap()) / R);
  errors.set("P_of_a_max_over_Pc", c.P_error_max)
      .set("u_of_a_max_over_R0", c.u_error_max)
      .set("compared_states", static_cast<long>(c.compared_states))
      .set("pulloff_load_control_relative", (c.pulloff_load - pl.P) / std::abs(pl.P))
      .set("pulloff_displacement_control_relative",
           c.has_pulloff_displacement ? (c.pulloff_displacement - pd.P) / std::abs(pd.P) : NAN)
      .set("jumpin_u_over_R0", c.has_jumpin ? (c.jumpin_u - (jump.first.delta - gap())) / R : NAN);
  io::Json summary;
  summary.set("pulloff_P_over_ER02", pulloff)
      .set("jumpin_u_over_R0", c.has_jumpin ? c.jumpin_u / R : NAN)
      .set("lambda", opt_.lambda)
      .set("lambda_implied", model::maugis::implied_lambda(law, R, model_.E_star()))
      .set("maugis", maugis)
      .set("errors_vs_maugis", errors)
      .set("states", states_json(path.path()))
      .set("approach_limit_points", static_cast<long>(path::approach_parts(path.path()).limit_points()))
      .set("path", std::string(following_name(chosen_path(opt_.path, opt_.numbers.gamma_W).following)))
      .set("completed", std::string(path.completed() ? "yes" : "no: " + path.diagnosis()))
      .set("wall_seconds", wall_seconds)
      .set("newton_iterations", its)
      .set("steps", static_cast<long>(path.path().size()))
      .set("dofs", static_cast<long>(problem.global_dofs()))
      .set("ranks", static_cast<long>(size));
  PetscCall(io::write_text(comm_, dir_ + "summary.json", summary.str() + "\n"));
  PetscMPIInt rank;
  PetscCallMPI(MPI_Comm_rank(comm_, &rank));
  // Recorded in path order; ParaView wants the state values increasing.
  std::sort(fields_.begin(), fields_.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (!fields_.empty()) PetscCall(guard(comm_, [&] { io::write_xdmf(comm_, dir_ + "fields", fields_); }));
  const std::string least = std::isnan(c.pulloff_load) ? std::string("no state, so no pull-off")
                                                       : "pull-off P/(E R0^2) = " + format_e(c.pulloff_load / F);
  PetscCall(PetscPrintf(comm_, "sphere: %s; %s (Maugis %.6e), %ld Newton iterations, %.1f s\n",
                        path.completed() ? "completed" : path.diagnosis().c_str(), least.c_str(), pl.P / F, its,
                        wall_seconds));
  PetscCall(report_pairing(path.path()));
  if (!path.completed()) PetscCall(advise_projection(path.diagnosis()));
  PetscFunctionReturn(0);
}

// The stops of two bodies at finite strain that the closest point's jumps behind concave nodes
// cause (docs/theory.md, "Projection along the normal field") name their remedy.
PetscErrorCode SphereReport::advise_projection(const std::string& diagnosis) const {
  PetscFunctionBeginUser;
  const bool jumps_in_residual =
      diagnosis.find("no stable state found") != std::string::npos || diagnosis.find("does not shrink with the step") != std::string::npos;
  if (!opt_.rigid_flat && opt_.kinematics == element::Kinematics::finite &&
      opt_.projection == element::NeighbourProjection::closest_point && jumps_in_residual)
    PetscCall(PetscPrintf(comm_, "sphere: two bodies at finite strain: behind the concave nodes of a snapped surface the "
                                 "closest point's residual jumps; -projection normal_field keeps it continuous\n"));
  PetscFunctionReturn(0);
}

// The targets not paired, and a warning where the parts of the approach may be misjudged.
PetscErrorCode SphereReport::report_pairing(const std::vector<path::PathPoint>& path) const {
  const PairingUnits U{opt_.R(), opt_.sphere.E * opt_.R() * opt_.R(), gap()};
  std::vector<bool> paired;
  for (const auto& p : paired_) paired.push_back(p.has_value());
  PetscFunctionBeginUser;
  PetscCall(print_unpaired(comm_, "sphere", targets_, paired, path, U));
  const int limits = path::approach_parts(path).limit_points();
  if (limits > 2)
    PetscCall(PetscPrintf(comm_, "sphere: WARNING: the approach passes %d limit points of u, more than the S-curve's two (the surface snapping node by node: refine -h); the contact branch is taken from the second on\n",
                          limits));
  PetscFunctionReturn(0);
}

}  // namespace cgc::scene
