#include "cgc/scene/maugis_scene.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "cgc/core/options.hpp"

namespace cgc::scene {

namespace mg = model::maugis;

void MaugisSceneOptions::validate() const {
  need(r0 > 0, "-r0 must be > 0", r0);
  numbers.validate();
  need(R > 0 && std::isfinite(R), "-R (or -gamma_l) must give R > 0", R);
  body1.validate("1");  // (the stress unit)
  body2.validate("2", true);
  need(lambda > 0, "-lambda must be > 0", lambda);
  need(!a_list.empty(), "-a_list must not be empty");
  for (double a : a_list) need(a > 0, "-a_list entries must be > 0", a);
  need(n_samples >= 2, "-n_samples must be >= 2", n_samples);
  need(n_r >= 2, "-n_r must be >= 2", n_r);
  need(A_max > 0, "-A_max must be > 0", A_max);
}

PetscErrorCode read_maugis_options(MPI_Comm comm, MaugisSceneOptions* o) {
  PetscBool set_R = PETSC_FALSE, set_gamma_l = PETSC_FALSE, set;
  double a[64];
  PetscInt na = static_cast<PetscInt>(std::min<size_t>(o->a_list.size(), 64));
  PetscFunctionBeginUser;
  std::copy(o->a_list.begin(), o->a_list.begin() + na, a);
  PetscCall(options_block(comm, "Maugis-Dugdale oracle options", [&](PetscOptionItems* PetscOptionsObject) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(PetscOptionsReal("-r0", "equilibrium spacing of the law (length unit), > 0", "", o->r0, &o->r0, nullptr));
    PetscCall(read_model_numbers(PetscOptionsObject, "size parameter R/r0, > 0 (sets R)", &o->numbers, &set_gamma_l));
    o->R = o->numbers.gamma_L * o->r0;
    PetscCall(PetscOptionsReal("-R", "effective radius R1 R2/(R1+R2), > 0 (default gamma_l r0)", "", o->R, &o->R, &set_R));
    PetscCall(read_elastic_body(PetscOptionsObject, "1", "body 1 (sphere; the stress unit: finite)", &o->body1));
    PetscCall(read_elastic_body(PetscOptionsObject, "2", "body 2 (inf: rigid)", &o->body2));
    PetscCall(PetscOptionsReal("-lambda", "Maugis parameter used, > 0", "", o->lambda, &o->lambda, nullptr));
    na = 64;
    PetscCall(PetscOptionsRealArray("-a_list", "comma list of contact radii a/R for the pressure output, each > 0", "", a, &na, &set));
    if (set) o->a_list.assign(a, a + na);
    PetscCall(PetscOptionsInt("-n_samples", "samples of the curve, >= 2", "", o->n_samples, &o->n_samples, nullptr));
    PetscCall(PetscOptionsInt("-n_r", "radii per pressure profile, >= 2", "", o->n_r, &o->n_r, nullptr));
    PetscCall(PetscOptionsReal("-A_max", "curve extent in Maugis' A, > 0 (extended to cover -a_list)", "", o->A_max, &o->A_max, nullptr));
    PetscCall(read_output_dir(PetscOptionsObject, &o->output_dir));
    PetscFunctionReturn(0);
  }));
  PetscCheck(!(set_R && set_gamma_l), comm, PETSC_ERR_USER_INPUT, "give -R or -gamma_l, not both");
  PetscCall(guard(comm, [&] { o->validate(); }));
  PetscFunctionReturn(0);
}

namespace {
mg::Model make_model(const MaugisSceneOptions& o, const model::InteractionLaw& law, std::optional<double> lambda) {
  mg::Parameters p;
  p.R = o.R;
  p.E1 = o.body1.E, p.nu1 = o.body1.nu, p.E2 = o.body2.E, p.nu2 = o.body2.nu;
  p.dgamma = mg::map_law(law).dgamma;
  if (lambda) p.lambda = lambda;
  else p.sigma0 = mg::map_law(law).sigma0;
  return mg::Model(p);
}
}  // namespace

MaugisScene maugis_scene(const MaugisSceneOptions& o) {
  model::InteractionLaw law;
  law.r0 = o.r0;
  law.w0 = o.body1.E / o.numbers.gamma_W;
  return {o, law, make_model(o, law, o.lambda), make_model(o, law, std::nullopt)};
}

}  // namespace cgc::scene
