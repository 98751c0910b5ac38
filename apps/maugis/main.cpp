// Maugis-Dugdale oracle for the sphere scene (MODEL.md §3): the load-approach curve over all
// branches, the pull-offs and the jump-in, and the pressure at given contact radii. Lengths in
// the unit of r0, stresses in the unit of E1; CSV columns "_over_R" are scaled by R and E1 R^2.
#include <petscsys.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "cgc/model/law.hpp"
#include "cgc/model/maugis.hpp"
#include "cgc/core/options.hpp"

namespace mg = cgc::model::maugis;

static const char help[] =
    "Maugis-Dugdale oracle: curve P(delta), pull-offs, jump-in, pressures (MODEL.md section 3).\n"
    "Writes DIR/maugis.csv, DIR/pressure.csv, DIR/summary.json.\n\n";

struct AppOptions {
  double r0 = 1.0, gamma_l = 52.5, R = 52.5;
  double E1 = 1.0, nu1 = 0.0, E2 = 1.0, nu2 = 0.0;
  double gamma_w = 11.55, lambda = 1.3, A_max = 3.0;
  std::vector<double> a_list;
  PetscInt n_samples = 400, n_r = 300;
  std::string output_dir = "results/maugis";
};

static PetscErrorCode check_modulus(const char* name, double E) {
  PetscFunctionBeginUser;
  PetscCheck(E > 0, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "%s must be > 0 (inf: rigid), got %g", name, E);
  PetscFunctionReturn(0);
}

static PetscErrorCode check_poisson(const char* name, double nu) {
  PetscFunctionBeginUser;
  PetscCheck(nu > -1 && nu < 0.5, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "%s must be in (-1, 0.5), got %g",
             name, nu);
  PetscFunctionReturn(0);
}

// A comma-separated list of reals (PETSc turns a YAML sequence into one).
static PetscErrorCode parse_list(const char* name, const char* text, std::vector<double>* out) {
  PetscFunctionBeginUser;
  out->clear();
  for (const char* p = text; *p;) {
    char* end = NULL;
    const double x = std::strtod(p, &end);
    PetscCheck(end != p && (*end == ',' || *end == '\0'), PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG,
               "%s must be a comma list of numbers, got \"%s\"", name, text);
    out->push_back(x);
    p = *end ? end + 1 : end;
  }
  PetscCheck(!out->empty(), PETSC_COMM_WORLD, PETSC_ERR_ARG_WRONG, "%s must not be empty", name);
  PetscFunctionReturn(0);
}

static PetscErrorCode process_options(AppOptions* o) {
  PetscBool set_R = PETSC_FALSE, set_gl = PETSC_FALSE, set = PETSC_FALSE;
  char dir[PETSC_MAX_PATH_LEN], list[PETSC_MAX_PATH_LEN] = "0.050,0.186,0.329,0.420";
  PetscFunctionBeginUser;
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "Maugis-Dugdale oracle options", NULL);
  PetscCall(PetscOptionsReal("-r0", "equilibrium spacing of the law (length unit), > 0", NULL, o->r0, &o->r0, NULL));
  PetscCall(PetscOptionsReal("-gamma_l", "size parameter R/r0, > 0 (sets R)", NULL, o->gamma_l, &o->gamma_l, &set_gl));
  o->R = o->gamma_l * o->r0;
  PetscCall(PetscOptionsReal("-R", "effective radius R1 R2/(R1+R2), > 0 (default gamma_l r0)", NULL, o->R, &o->R, &set_R));
  PetscCall(PetscOptionsReal("-E1", "Young's modulus of body 1 (sphere; stress unit), > 0 finite", NULL, o->E1, &o->E1, NULL));
  PetscCall(PetscOptionsReal("-nu1", "Poisson ratio of body 1, in (-1, 0.5)", NULL, o->nu1, &o->nu1, NULL));
  PetscCall(PetscOptionsReal("-E2", "Young's modulus of body 2, > 0 (inf: rigid)", NULL, o->E2, &o->E2, NULL));
  PetscCall(PetscOptionsReal("-nu2", "Poisson ratio of body 2, in (-1, 0.5)", NULL, o->nu2, &o->nu2, NULL));
  PetscCall(PetscOptionsReal("-gamma_w", "strength parameter E1/w0, > 0", NULL, o->gamma_w, &o->gamma_w, NULL));
  PetscCall(PetscOptionsReal("-lambda", "Maugis parameter used, > 0", NULL, o->lambda, &o->lambda, NULL));
  PetscCall(PetscOptionsString("-a_list", "comma list of contact radii a/R for the pressure output, each > 0", NULL,
                               list, list, sizeof(list), &set));
  PetscCall(parse_list("-a_list", list, &o->a_list));
  PetscCall(PetscOptionsInt("-n_samples", "samples of the curve, >= 2", NULL, o->n_samples, &o->n_samples, NULL));
  PetscCall(PetscOptionsInt("-n_r", "radii per pressure profile, >= 2", NULL, o->n_r, &o->n_r, NULL));
  PetscCall(PetscOptionsReal("-A_max", "curve extent in Maugis' A, > 0 (extended to cover -a_list)", NULL, o->A_max, &o->A_max, NULL));
  PetscCall(PetscOptionsString("-output_dir", "output directory (created)", NULL, o->output_dir.c_str(), dir, sizeof(dir), &set));
  if (set) o->output_dir = dir;
  PetscOptionsEnd();

  PetscCheck(o->r0 > 0, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-r0 must be > 0, got %g", o->r0);
  PetscCheck(!(set_R && set_gl), PETSC_COMM_WORLD, PETSC_ERR_ARG_INCOMP, "give -R or -gamma_l, not both");
  PetscCheck(o->R > 0 && std::isfinite(o->R), PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-R (or -gamma_l) must give R > 0, got %g", o->R);
  PetscCall(check_modulus("-E1", o->E1));
  PetscCheck(std::isfinite(o->E1), PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-E1 must be finite: it is the stress unit");
  PetscCall(check_modulus("-E2", o->E2));
  PetscCall(check_poisson("-nu1", o->nu1));
  PetscCall(check_poisson("-nu2", o->nu2));
  PetscCheck(o->gamma_w > 0, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-gamma_w must be > 0, got %g", o->gamma_w);
  PetscCheck(o->lambda > 0, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-lambda must be > 0, got %g", o->lambda);
  for (double a : o->a_list) PetscCheck(a > 0, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-a_list entries must be > 0, got %g", a);
  PetscCheck(o->n_samples >= 2, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-n_samples must be >= 2, got %" PetscInt_FMT, o->n_samples);
  PetscCheck(o->n_r >= 2, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-n_r must be >= 2, got %" PetscInt_FMT, o->n_r);
  PetscCheck(o->A_max > 0, PETSC_COMM_WORLD, PETSC_ERR_ARG_OUTOFRANGE, "-A_max must be > 0, got %g", o->A_max);
  PetscFunctionReturn(0);
}

// The scene's law and the Maugis model at a given lambda (sigma0 follows from it).
struct Scene {
  AppOptions opt;
  cgc::model::InteractionLaw law;
  mg::Model model;
  mg::Model implied;  // sigma0 = the law's maximum tension
};

static mg::Model make_model(const AppOptions& o, const cgc::model::InteractionLaw& law, std::optional<double> lambda) {
  mg::Parameters p;
  p.R = o.R;
  p.E1 = o.E1, p.nu1 = o.nu1, p.E2 = o.E2, p.nu2 = o.nu2;
  p.dgamma = mg::map_law(law).dgamma;
  if (lambda) p.lambda = lambda;
  else p.sigma0 = mg::map_law(law).sigma0;
  return mg::Model(p);
}

static Scene make_scene(const AppOptions& o) {
  cgc::model::InteractionLaw law;
  law.r0 = o.r0;
  law.w0 = o.E1 / o.gamma_w;
  return {o, law, make_model(o, law, o.lambda), make_model(o, law, std::nullopt)};
}

// ------------------------------------------------------------------------------- output

static std::vector<mg::State> curve_states(const Scene& s) {
  double A_max = s.opt.A_max;
  for (double a : s.opt.a_list) A_max = std::max(A_max, 1.05 * a * s.opt.R / s.model.length_scale());
  return mg::sample_curve(s.model.lambda(), A_max, int(s.opt.n_samples));
}

static PetscErrorCode write_curve(const Scene& s, const char* path) {
  const double R = s.opt.R, gap = cgc::model::equilibrium_gap(s.law), F = s.opt.E1 * R * R;
  std::vector<mg::State> curve;
  FILE* fp = NULL;
  PetscFunctionBeginUser;
  PetscCallCXX(curve = curve_states(s));
  PetscCall(PetscFOpen(PETSC_COMM_WORLD, path, "w", &fp));
  PetscCall(PetscFPrintf(PETSC_COMM_WORLD, fp, "A,m,Pbar,Dbar,a_over_R,c_over_R,rs_over_R,P,delta,u,P_over_ER2,delta_over_R,u_over_R\n"));
  for (const mg::State& st : curve) {
    mg::ContactState c{};
    PetscCallCXX(c = s.model.dimensional(st));
    PetscCall(PetscFPrintf(PETSC_COMM_WORLD, fp, "%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n",
                           st.A, st.m, st.Pbar, st.Dbar, c.a / R, c.c / R, c.r_s / R, c.P, c.delta, c.delta - gap,
                           c.P / F, c.delta / R, (c.delta - gap) / R));
  }
  PetscCall(PetscFClose(PETSC_COMM_WORLD, fp));
  PetscFunctionReturn(0);
}

// Uniform radii over [0, 1.5 c] plus the three radii where p changes character.
static std::vector<double> profile_radii(const mg::ContactState& c, PetscInt n) {
  std::vector<double> radii{c.r_s, c.a, c.c};
  for (PetscInt i = 0; i < n; ++i) radii.push_back(1.5 * c.c * double(i) / double(n - 1));
  std::sort(radii.begin(), radii.end());
  radii.erase(std::unique(radii.begin(), radii.end()), radii.end());
  return radii;
}

static PetscErrorCode write_pressure(const Scene& s, const char* path) {
  const double R = s.opt.R, E = s.opt.E1;
  FILE* fp = NULL;
  PetscFunctionBeginUser;
  PetscCall(PetscFOpen(PETSC_COMM_WORLD, path, "w", &fp));
  PetscCall(PetscFPrintf(PETSC_COMM_WORLD, fp, "a_over_R,c_over_R,rs_over_R,P_over_ER2,r_over_R,p,p_over_E\n"));
  for (double a_R : s.opt.a_list) {
    mg::ContactState c{};
    PetscCallCXX(c = s.model.at_contact_radius(a_R * R));
    for (double r : profile_radii(c, s.opt.n_r)) {
      const double p = s.model.pressure(c, r);
      PetscCall(PetscFPrintf(PETSC_COMM_WORLD, fp, "%.12g,%.12g,%.12g,%.12g,%.12g,%.12g,%.12g\n", a_R, c.c / R, c.r_s / R,
                             c.P / (E * R * R), r / R, p, p / E));
    }
  }
  PetscCall(PetscFClose(PETSC_COMM_WORLD, fp));
  PetscFunctionReturn(0);
}

static std::string json_state(const Scene& s, const mg::Model& m, const mg::State& st) {
  const mg::ContactState c = m.dimensional(st);
  const double R = s.opt.R, gap = cgc::model::equilibrium_gap(s.law);
  char m_text[32] = "null", buf[1024];
  if (std::isfinite(st.m)) std::snprintf(m_text, sizeof(m_text), "%.12g", st.m);
  std::snprintf(buf, sizeof(buf),
                "{\"A\": %.12g, \"m\": %s, \"Pbar\": %.12g, \"Dbar\": %.12g, \"a\": %.12g, \"c\": %.12g, "
                "\"r_s\": %.12g, \"P\": %.12g, \"delta\": %.12g, \"u\": %.12g, \"a_over_R\": %.12g, "
                "\"rs_over_R\": %.12g, \"P_over_ER2\": %.12g, \"delta_over_R\": %.12g, \"u_over_R\": %.12g}",
                st.A, m_text, st.Pbar, st.Dbar, c.a, c.c, c.r_s, c.P,
                c.delta, c.delta - gap, c.a / R, c.r_s / R, c.P / (s.opt.E1 * R * R), c.delta / R, (c.delta - gap) / R);
  return buf;
}

// Pull-offs and jump-in of one model, as JSON members.
static std::string json_transitions(const Scene& s, const mg::Model& m) {
  const mg::Transition load = mg::load_control_pulloff(m.lambda());
  const mg::Transition disp = mg::displacement_control_pulloff(m.lambda());
  const mg::JumpIn jump = mg::displacement_control_jump_in(m.lambda());
  return std::string("\"load_control_pulloff\": {\"where\": \"") + mg::to_string(load.where) +
         "\", \"state\": " + json_state(s, m, load.state) + "},\n  \"displacement_control_pulloff\": {\"where\": \"" +
         mg::to_string(disp.where) + "\", \"state\": " + json_state(s, m, disp.state) +
         "},\n  \"jump_in\": {\"where\": \"" + mg::to_string(jump.where) + "\", \"from\": " +
         json_state(s, m, jump.from) + ", \"to\": " + json_state(s, m, jump.to) + "},\n  \"contact_edge\": " +
         json_state(s, m, mg::contact_edge(m.lambda()));
}

static PetscErrorCode write_summary(const Scene& s, const char* path) {
  const mg::Model& m = s.model;
  std::string used, implied;
  FILE* fp = NULL;
  PetscFunctionBeginUser;
  PetscCallCXX(used = json_transitions(s, m));
  PetscCallCXX(implied = json_transitions(s, s.implied));
  PetscCall(PetscFOpen(PETSC_COMM_WORLD, path, "w", &fp));
  PetscCall(PetscFPrintf(PETSC_COMM_WORLD, fp,
                         "{\n  \"lambda\": %.12g,\n  \"lambda_implied\": %.12g,\n  \"dgamma\": %.12g,\n  \"sigma0\": %.12g,\n"
                         "  \"sigma0_law\": %.12g,\n  \"h0\": %.12g,\n  \"R\": %.12g,\n  \"E_star\": %.12g,\n  \"K\": %.12g,\n"
                         "  \"r0\": %.12g,\n  \"w0\": %.12g,\n  \"equilibrium_gap\": %.12g,\n"
                         "  \"scales\": {\"length\": %.12g, \"force\": %.12g, \"approach\": %.12g},\n  %s,\n"
                         "  \"implied\": {\"lambda\": %.12g, \"sigma0\": %.12g,\n  %s}\n}\n",
                         m.lambda(), s.implied.lambda(), m.dgamma(), m.sigma0(), s.implied.sigma0(), m.h0(), m.R(),
                         m.E_star(), m.K(), s.law.r0, s.law.w0, cgc::model::equilibrium_gap(s.law), m.length_scale(),
                         m.force_scale(), m.approach_scale(), used.c_str(), s.implied.lambda(), s.implied.sigma0(),
                         implied.c_str()));
  PetscCall(PetscFClose(PETSC_COMM_WORLD, fp));
  PetscFunctionReturn(0);
}

static PetscErrorCode report(const Scene& s) {
  const mg::Model& m = s.model;
  const double R = s.opt.R, F = s.opt.E1 * R * R, Fs = m.force_scale();
  mg::ContactState load{}, disp{};
  std::pair<mg::ContactState, mg::ContactState> jump;
  mg::Where where = mg::Where::none;
  PetscFunctionBeginUser;
  PetscCallCXX(load = m.load_control_pulloff());
  PetscCallCXX(disp = m.displacement_control_pulloff());
  PetscCallCXX(jump = m.jump_in());
  PetscCallCXX(where = mg::displacement_control_jump_in(m.lambda()).where);
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "maugis: R = %g, E* = %g, dgamma = %.6g, lambda = %g (implied by the law: %.6g), sigma0 = %.6g (law: %.6g)\n",
                        R, m.E_star(), m.dgamma(), m.lambda(), s.implied.lambda(), m.sigma0(), s.implied.sigma0()));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "  pull-off, load control:         Pbar = %.6f  P/(E R^2) = %.6e  a/R = %.4f  delta/R = %.5f\n",
                        load.P / Fs, load.P / F, load.a / R, load.delta / R));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "  pull-off, displacement control: Pbar = %.6f  P/(E R^2) = %.6e  a/R = %.4f  delta/R = %.5f\n",
                        disp.P / Fs, disp.P / F, disp.a / R, disp.delta / R));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "  jump-in (%s): delta/R = %.5f, from Pbar = %.6f a/R = %.4f to Pbar = %.6f a/R = %.4f\n",
                        mg::to_string(where), jump.first.delta / R, jump.first.P / Fs, jump.first.a / R, jump.second.P / Fs,
                        jump.second.a / R));
  PetscFunctionReturn(0);
}

int main(int argc, char** argv) {
  AppOptions opt;
  std::optional<Scene> scene;
  PetscMPIInt rank;
  std::error_code ec;
  PetscFunctionBeginUser;
  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  PetscCall(cgc::accept_cgc_prefix());
  PetscCall(process_options(&opt));
  PetscCall(cgc::reject_unknown_options(PETSC_COMM_WORLD));
  PetscCallCXX(scene.emplace(make_scene(opt)));

  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  if (rank == 0) std::filesystem::create_directories(opt.output_dir, ec);
  PetscCheck(!ec, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "-output_dir: cannot create %s: %s", opt.output_dir.c_str(),
             ec.message().c_str());
  const std::string dir = opt.output_dir + "/";
  PetscCall(write_curve(*scene, (dir + "maugis.csv").c_str()));
  PetscCall(write_pressure(*scene, (dir + "pressure.csv").c_str()));
  PetscCall(write_summary(*scene, (dir + "summary.json").c_str()));
  PetscCall(report(*scene));
  PetscCall(PetscFinalize());
  return 0;
}
