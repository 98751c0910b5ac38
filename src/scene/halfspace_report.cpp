#include "cgc/scene/halfspace_report.hpp"

#include <cmath>
#include <string>

#include "cgc/core/options.hpp"
#include "cgc/io/output.hpp"
#include "cgc/scene/maugis_pairing.hpp"
#include "cgc/scene/sphere_report.hpp"

namespace cgc::scene {

namespace {
namespace hs = model::halfspace;
namespace mg = model::maugis;

struct Units {
  double R, F;  // R0 (in r0) and E R0^2
};
Units units(const HalfSpaceScene& s) { return {s.opt.sphere.R(), s.opt.sphere.sphere.E * s.opt.sphere.R() * s.opt.sphere.R()}; }

const char* branch(const hs::PathState& st) { return st.stable() ? "approach" : "approach-unstable"; }

io::Json state_json(const HalfSpaceScene& s, const hs::PathState& st) {
  const Units U = units(s);
  return io::Json().set("u_over_R0", st.u / U.R).set("P_over_ER02", st.P / U.F).set("a_over_R0", st.a / U.R).set("branch", std::string(branch(st)));
}

// A limit point of u with the state the experiment lands on (absent keys: no such state).
io::Json jump_json(const HalfSpaceScene& s, const std::optional<hs::PathState>& from, const std::optional<hs::PathState>& to) {
  io::Json j;
  if (!from) return j.set("exists", std::string("no: the curve has no limit point of u"));
  j = state_json(s, *from);
  if (to) j.set("lands", state_json(s, *to));
  return j;
}

// The traced path as the sphere scene's path points (approach states all: the oracle's path
// has no retraction).
std::vector<path::PathPoint> path_points(const HalfSpaceResults& r) {
  std::vector<path::PathPoint> points;
  for (const hs::PathState& st : r.trace.states) {
    path::PathPoint p;
    p.step = static_cast<int>(points.size());
    p.u = st.u, p.P = st.P, p.a = st.a, p.stable = st.stable();
    points.push_back(p);
  }
  return points;
}

// ... and its jumps, for its comparison with Maugis.
MaugisComparison compare(const HalfSpaceScene& s, const HalfSpaceResults& r) {
  const std::vector<path::PathPoint> points = path_points(r);
  std::vector<path::Jump> jumps;
  const auto add = [&](path::Jump::Kind kind, const std::optional<hs::PathState>& from) {
    if (!from) return;
    path::Jump j;
    j.kind = kind, j.u = from->u, j.P_from = from->P, j.a_from = from->a, j.P_limit = from->P;
    jumps.push_back(j);
  };
  add(path::Jump::Kind::jump_in, r.jump_in);
  add(path::Jump::Kind::pull_off, r.pulloff);
  path::PathPoint least;
  least.u = r.load_pulloff.u, least.P = r.load_pulloff.P, least.a = r.load_pulloff.a;
  return compare_with_maugis(points, jumps, s.maugis, s.opt.sphere.R(), {least});
}

io::Json maugis_json(const HalfSpaceScene& s, const mg::Model& m) {
  const Units U = units(s);
  const double gap = model::equilibrium_gap(s.system.law());
  const mg::ContactState pl = m.load_control_pulloff(), pd = m.displacement_control_pulloff();
  double P = NAN, u = NAN;
  maugis_by_contact_radius(m, 0.6 * U.R).interpolate(s.a_report, &P, &u);
  return io::Json()
      .set("lambda", m.lambda())
      .set("sigma0", m.sigma0())
      .set("pulloff_load_control_P_over_ER02", pl.P / U.F)
      .set("pulloff_displacement_control_P_over_ER02", pd.P / U.F)
      .set("pulloff_displacement_control_u_over_R0", (pd.delta - gap) / U.R)
      .set("jumpin_u_over_R0", (m.jump_in().first.delta - gap) / U.R)
      .set("P_at_rs_report_over_ER02", P / U.F);
}

// As the sphere scene reports its errors against Maugis (SphereReport::finish).
io::Json differences_json(const HalfSpaceScene& s, const MaugisComparison& c) {
  const mg::ContactState pl = s.maugis.load_control_pulloff(), pd = s.maugis.displacement_control_pulloff();
  const double gap = model::equilibrium_gap(s.system.law()), R = s.opt.sphere.R();
  return io::Json()
      .set("pulloff_load_control_relative", (c.pulloff_load - pl.P) / std::abs(pl.P))
      .set("pulloff_displacement_control_relative",
           c.has_pulloff_displacement ? (c.pulloff_displacement - pd.P) / std::abs(pd.P) : NAN)
      .set("jumpin_u_over_R0", c.has_jumpin ? (c.jumpin_u - (s.maugis.jump_in().first.delta - gap)) / R : NAN)
      .set("P_of_a_max_over_Pc", c.P_error_max)
      .set("u_of_a_max_over_R0", c.u_error_max)
      .set("compared_states", static_cast<long>(c.compared_states));
}

PairingUnits pairing_units(const HalfSpaceScene& s) {
  const Units U = units(s);
  return {U.R, U.F, model::equilibrium_gap(s.system.law())};
}

std::optional<PairedState> paired(const std::optional<HalfSpaceResults::OnPart>& on) {
  if (!on) return std::nullopt;
  path::PathPoint p;
  p.u = on->state.u, p.P = on->state.P, p.a = on->state.a, p.stable = on->state.stable();
  return PairedState{p, on->part};
}

// The states paired with Maugis' as the sphere scene pairs them, Maugis' beside.
io::Json recorded_json(const HalfSpaceScene& s, const HalfSpaceResults& r) {
  const std::vector<path::PathPoint> points = path_points(r);
  io::Json j;
  for (size_t i = 0; i < s.record.size(); ++i) {
    const double a = s.opt.sphere.record_a[s.record[i].id] * s.opt.sphere.R();
    j.set(s.record[i].label, pairing_json(s.record[i], s.maugis, a, paired(r.recorded[i]), paired(r.at_maugis_u[i]), points,
                                          pairing_units(s)));
  }
  return j;
}

io::Json summary_json(const HalfSpaceScene& s, const HalfSpaceResults& r) {
  const Units U = units(s);
  const hs::HalfSpace& sys = s.system;
  const hs::PathState& least = r.load_pulloff;
  io::Json j;
  j.set("profile", std::string(hs::to_string(sys.profile().shape))).set("rings", static_cast<long>(sys.size()));
  j.set("fine_radius_over_R0", s.opt.sphere.mesh.fine_extent).set("outer_radius_over_R0", sys.rings().edge.back() / U.R);
  j.set("R0_over_r0", U.R).set("E_star", sys.E_star()).set("w0", sys.law().w0).set("dgamma", model::work_of_adhesion(sys.law()));
  j.set("tabor", hs::tabor_parameter(sys.law(), U.R, sys.E_star())).set("lambda", s.maugis.lambda()).set("lambda_implied", s.implied.lambda());
  j.set("limit_points", static_cast<long>(r.limit_points));
  j.set("pulloff_load_control", state_json(s, least));
  j.set("pulloff_displacement_control", jump_json(s, r.pulloff, r.pulloff_lands));
  j.set("jump_in", jump_json(s, r.jump_in, r.jump_in_lands));
  j.set("a_report_over_R0", s.a_report / U.R).set("at_a_report", r.at_a_report ? state_json(s, *r.at_a_report) : io::Json().set("exists", std::string("no")));
  j.set("states", recorded_json(s, r));
  j.set("maugis", maugis_json(s, s.maugis)).set("maugis_implied", maugis_json(s, s.implied));
  j.set("differences_vs_maugis", differences_json(s, compare(s, r)));
  // How much of the pull-off the attraction far out carries, and what the rings leave out.
  j.set("pulloff_load_beyond_2a_share", least.a > 0 ? sys.load_beyond(least.h, 2 * least.a) / least.P : NAN);
  j.set("truncated_load_at_pulloff_share", hs::truncated_load(sys, least.u) / least.P);
  j.set("completed", std::string(r.trace.completed ? "yes" : "no: " + r.trace.diagnosis));
  j.set("steps", static_cast<long>(r.trace.states.size())).set("newton_iterations", static_cast<long>(r.trace.newton_iterations));
  return j.set("wall_seconds", r.wall_seconds);
}

PetscErrorCode write_curve(MPI_Comm comm, const HalfSpaceScene& s, const HalfSpaceResults& r, const std::string& file) {
  const Units U = units(s);
  io::CsvFile csv;
  PetscFunctionBeginUser;
  PetscCall(csv.open(comm, file, "u_over_R0,P_over_ER02,a_over_R0,branch,newton_its"));
  for (const hs::PathState& st : r.trace.states)
    PetscCall(csv.row(io::csv_values({st.u / U.R, st.P / U.F, st.a / U.R}) + "," + branch(st) + "," + std::to_string(st.newton_its)));
  PetscFunctionReturn(0);
}

// Per recorded state (first column: its Maugis contact radius, as the sphere scene's states.csv).
PetscErrorCode write_pressure(MPI_Comm comm, const HalfSpaceScene& s, const HalfSpaceResults& r, const std::string& file) {
  const Units U = units(s);
  const double E = s.opt.sphere.sphere.E;
  const hs::Rings& rings = s.system.rings();
  io::CsvFile csv;
  PetscFunctionBeginUser;
  PetscCall(csv.open(comm, file, "state,r_over_R0,p_over_E,gap_over_r0,p_maugis_over_E"));
  for (size_t k = 0; k < s.record.size(); ++k) {
    if (!r.recorded[k]) continue;
    const double a = s.opt.sphere.record_a[s.record[k].id];
    const mg::ContactState ms = s.maugis.at_contact_radius(a * U.R);
    const Eigen::VectorXd& h = r.recorded[k]->state.h;
    const Eigen::VectorXd p = s.system.traction(h);
    for (int i = 0; i < s.system.size(); ++i)
      PetscCall(csv.row(std::to_string(a) + "," +
                        io::csv_values({rings.centre[i] / U.R, p(i) / E, h(i), s.maugis.pressure(ms, rings.centre[i]) / E})));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode print_summary(MPI_Comm comm, const HalfSpaceScene& s, const HalfSpaceResults& r) {
  const Units U = units(s);
  const double gap = model::equilibrium_gap(s.system.law());
  const hs::PathState& least = r.load_pulloff;
  mg::ContactState pl{}, pd{}, jump{};
  PetscFunctionBeginUser;
  PetscCall(guard(comm, [&] {
    pl = s.maugis.load_control_pulloff();
    pd = s.maugis.displacement_control_pulloff();
    jump = s.maugis.jump_in().first;
  }));
  PetscCall(PetscPrintf(comm, "halfspace: %s profile, %d rings, E* = %g, Tabor %.4g (lambda implied %.4g); %zu states, %d Newton iterations, %.2f s%s\n",
                        hs::to_string(s.system.profile().shape), s.system.size(), s.system.E_star(),
                        hs::tabor_parameter(s.system.law(), U.R, s.system.E_star()), s.implied.lambda(), r.trace.states.size(),
                        r.trace.newton_iterations, r.wall_seconds, r.trace.completed ? "" : (" NOT COMPLETED: " + r.trace.diagnosis).c_str()));
  PetscCall(PetscPrintf(comm, "  pull-off, load control:         P/(E R0^2) = %.6e at u/R0 = %.6f, a/R0 = %.4f (Maugis, lambda %g: %.6e)\n",
                        least.P / U.F, least.u / U.R, least.a / U.R, s.maugis.lambda(), pl.P / U.F));
  if (r.pulloff)
    PetscCall(PetscPrintf(comm, "  pull-off, displacement control: P/(E R0^2) = %.6e at u/R0 = %.6f, a/R0 = %.4f (Maugis: %.6e at u/R0 = %.6f)\n",
                          r.pulloff->P / U.F, r.pulloff->u / U.R, r.pulloff->a / U.R, pd.P / U.F, (pd.delta - gap) / U.R));
  if (r.jump_in)
    PetscCall(PetscPrintf(comm, "  jump-in:                        u/R0 = %.6f, P/(E R0^2) = %.6e (Maugis: u/R0 = %.6f)\n", r.jump_in->u / U.R,
                          r.jump_in->P / U.F, (jump.delta - gap) / U.R));
  if (r.limit_points > 2)
    PetscCall(PetscPrintf(comm, "  WARNING: %d limit points of u, more than the S-curve's two: the rings are too coarse for the contact edge (raise -rings)\n",
                          r.limit_points));
  if (r.at_a_report)
    PetscCall(PetscPrintf(comm, "  at a = %.2f R0:                 P/(E R0^2) = %.6e, u/R0 = %.6f\n", s.a_report / U.R, r.at_a_report->P / U.F,
                          r.at_a_report->u / U.R));
  std::vector<bool> found;
  for (const auto& st : r.recorded) found.push_back(st.has_value());
  PetscCall(print_unpaired(comm, "halfspace", s.record, found, path_points(r), pairing_units(s)));
  PetscFunctionReturn(0);
}
}  // namespace

PetscErrorCode write_halfspace_report(MPI_Comm comm, const HalfSpaceScene& s, const HalfSpaceResults& r) {
  const std::string dir = s.opt.sphere.output_dir + "/";
  io::Json summary;
  PetscFunctionBeginUser;
  PetscCall(io::make_directory(comm, s.opt.sphere.output_dir));
  PetscCall(write_curve(comm, s, r, dir + "curve.csv"));
  PetscCall(write_pressure(comm, s, r, dir + "pressure.csv"));
  PetscCall(guard(comm, [&] { summary = summary_json(s, r); }));
  PetscCall(io::write_text(comm, dir + "summary.json", summary.str() + "\n"));
  PetscCall(print_summary(comm, s, r));
  PetscFunctionReturn(0);
}

}  // namespace cgc::scene
