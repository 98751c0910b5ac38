#include "cgc/scene/maugis_report.hpp"

#include <algorithm>
#include <cmath>

#include "cgc/core/options.hpp"
#include "cgc/io/output.hpp"

namespace cgc::scene {

namespace {
namespace mg = model::maugis;

std::vector<mg::State> curve_states(const MaugisScene& s) {
  double A_max = s.opt.A_max;
  for (double a : s.opt.a_list) A_max = std::max(A_max, 1.05 * a * s.opt.R / s.model.length_scale());
  return mg::sample_curve(s.model.lambda(), A_max, int(s.opt.n_samples));
}

PetscErrorCode write_curve(MPI_Comm comm, const MaugisScene& s, const std::string& file) {
  const double R = s.opt.R, gap = model::equilibrium_gap(s.law), F = s.opt.body1.E * R * R;
  std::vector<mg::State> curve;
  std::vector<std::string> rows;
  PetscFunctionBeginUser;
  PetscCall(guard(comm, [&] { curve = curve_states(s); }));
  for (const mg::State& st : curve) {
    mg::ContactState c{};
    PetscCall(guard(comm, [&] { c = s.model.dimensional(st); }));
    rows.push_back(io::csv_values({st.A, st.m, st.Pbar, st.Dbar, c.a / R, c.c / R, c.r_s / R, c.P, c.delta, c.delta - gap,
                                   c.P / F, c.delta / R, (c.delta - gap) / R}));
  }
  PetscCall(io::write_csv(comm, file, "A,m,Pbar,Dbar,a_over_R,c_over_R,rs_over_R,P,delta,u,P_over_ER2,delta_over_R,u_over_R", rows));
  PetscFunctionReturn(0);
}

// Uniform radii over [0, 1.5 c] plus the three radii where p changes character.
std::vector<double> profile_radii(const mg::ContactState& c, PetscInt n) {
  std::vector<double> radii{c.r_s, c.a, c.c};
  for (PetscInt i = 0; i < n; ++i) radii.push_back(1.5 * c.c * double(i) / double(n - 1));
  std::sort(radii.begin(), radii.end());
  radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
  return radii;
}

PetscErrorCode write_pressure(MPI_Comm comm, const MaugisScene& s, const std::string& file) {
  const double R = s.opt.R, E = s.opt.body1.E;
  std::vector<std::string> rows;
  PetscFunctionBeginUser;
  for (double a_R : s.opt.a_list) {
    mg::ContactState c{};
    PetscCall(guard(comm, [&] { c = s.model.at_contact_radius(a_R * R); }));
    for (double r : profile_radii(c, s.opt.n_r)) {
      const double p = s.model.pressure(c, r);
      rows.push_back(io::csv_values({a_R, c.c / R, c.r_s / R, c.P / (E * R * R), r / R, p, p / E}));
    }
  }
  PetscCall(io::write_csv(comm, file, "a_over_R,c_over_R,rs_over_R,P_over_ER2,r_over_R,p,p_over_E", rows));
  PetscFunctionReturn(0);
}

io::Json state_json(const MaugisScene& s, const mg::Model& m, const mg::State& st) {
  const mg::ContactState c = m.dimensional(st);
  const double R = s.opt.R, gap = model::equilibrium_gap(s.law);
  io::Json j;
  j.set("A", st.A).set("m", st.m).set("Pbar", st.Pbar).set("Dbar", st.Dbar);  // (m: null where infinite)
  j.set("a", c.a).set("c", c.c).set("r_s", c.r_s).set("P", c.P).set("delta", c.delta).set("u", c.delta - gap);
  j.set("a_over_R", c.a / R).set("rs_over_R", c.r_s / R).set("P_over_ER2", c.P / (s.opt.body1.E * R * R));
  j.set("delta_over_R", c.delta / R).set("u_over_R", (c.delta - gap) / R);
  return j;
}

// Pull-offs, jump-in and contact edge of one model, as members of `out`.
void transitions_json(const MaugisScene& s, const mg::Model& m, io::Json* out) {
  const mg::Transition load = mg::load_control_pulloff(m.lambda());
  const mg::Transition disp = mg::displacement_control_pulloff(m.lambda());
  const mg::JumpIn jump = mg::displacement_control_jump_in(m.lambda());
  out->set("load_control_pulloff", io::Json().set("where", std::string(mg::to_string(load.where))).set("state", state_json(s, m, load.state)));
  out->set("displacement_control_pulloff",
           io::Json().set("where", std::string(mg::to_string(disp.where))).set("state", state_json(s, m, disp.state)));
  out->set("jump_in", io::Json()
                          .set("where", std::string(mg::to_string(jump.where)))
                          .set("from", state_json(s, m, jump.from))
                          .set("to", state_json(s, m, jump.to)));
  out->set("contact_edge", state_json(s, m, mg::contact_edge(m.lambda())));
}

io::Json summary_json(const MaugisScene& s) {
  const mg::Model& m = s.model;
  io::Json j, implied;
  j.set("lambda", m.lambda()).set("lambda_implied", s.implied.lambda()).set("dgamma", m.dgamma());
  j.set("sigma0", m.sigma0()).set("sigma0_law", s.implied.sigma0()).set("h0", m.h0()).set("R", m.R());
  j.set("E_star", m.E_star()).set("K", m.K()).set("r0", s.law.r0).set("w0", s.law.w0);
  j.set("equilibrium_gap", model::equilibrium_gap(s.law));
  j.set("scales", io::Json().set("length", m.length_scale()).set("force", m.force_scale()).set("approach", m.approach_scale()));
  transitions_json(s, m, &j);
  implied.set("lambda", s.implied.lambda()).set("sigma0", s.implied.sigma0());
  transitions_json(s, s.implied, &implied);
  return j.set("implied", implied);
}

PetscErrorCode print_summary(MPI_Comm comm, const MaugisScene& s) {
  const mg::Model& m = s.model;
  const double R = s.opt.R, F = s.opt.body1.E * R * R, Fs = m.force_scale();
  mg::ContactState load{}, disp{};
  std::pair<mg::ContactState, mg::ContactState> jump;
  mg::Where where = mg::Where::none;
  PetscFunctionBeginUser;
  PetscCall(guard(comm, [&] {
    load = m.load_control_pulloff();
    disp = m.displacement_control_pulloff();
    jump = m.jump_in();
    where = mg::displacement_control_jump_in(m.lambda()).where;
  }));
  PetscCall(PetscPrintf(comm, "maugis: R = %g, E* = %g, dgamma = %.6g, lambda = %g (implied by the law: %.6g), sigma0 = %.6g (law: %.6g)\n",
                        R, m.E_star(), m.dgamma(), m.lambda(), s.implied.lambda(), m.sigma0(), s.implied.sigma0()));
  PetscCall(PetscPrintf(comm, "  pull-off, load control:         Pbar = %.6f  P/(E R^2) = %.6e  a/R = %.4f  delta/R = %.5f\n",
                        load.P / Fs, load.P / F, load.a / R, load.delta / R));
  PetscCall(PetscPrintf(comm, "  pull-off, displacement control: Pbar = %.6f  P/(E R^2) = %.6e  a/R = %.4f  delta/R = %.5f\n",
                        disp.P / Fs, disp.P / F, disp.a / R, disp.delta / R));
  PetscCall(PetscPrintf(comm, "  jump-in (%s): delta/R = %.5f, from Pbar = %.6f a/R = %.4f to Pbar = %.6f a/R = %.4f\n",
                        mg::to_string(where), jump.first.delta / R, jump.first.P / Fs, jump.first.a / R, jump.second.P / Fs,
                        jump.second.a / R));
  PetscFunctionReturn(0);
}
}  // namespace

PetscErrorCode write_maugis_report(MPI_Comm comm, const MaugisScene& s) {
  const std::string dir = s.opt.output_dir + "/";
  io::Json summary;
  PetscFunctionBeginUser;
  PetscCall(io::make_directory(comm, s.opt.output_dir));
  PetscCall(write_curve(comm, s, dir + "maugis.csv"));
  PetscCall(write_pressure(comm, s, dir + "pressure.csv"));
  PetscCall(guard(comm, [&] { summary = summary_json(s); }));
  PetscCall(io::write_text(comm, dir + "summary.json", summary.str() + "\n"));
  PetscCall(print_summary(comm, s));
  PetscFunctionReturn(0);
}

}  // namespace cgc::scene
