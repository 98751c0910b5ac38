#include "cgc/scene/sphere_scene.hpp"

#include <cmath>
#include <stdexcept>

#include "cgc/model/obstacle.hpp"
#include "cgc/core/options.hpp"

namespace cgc::scene {

namespace {
void need(bool ok, const std::string& msg) {
  if (!ok) throw std::invalid_argument(msg);
}
}  // namespace

void SphereSceneOptions::validate() const {
  need(gamma_L >= 5 && gamma_L <= 1e4, "-gamma_l (R0/r0) must be in [5, 1e4]");
  need(gamma_W > 0 && std::isfinite(gamma_W), "-gamma_w (E/w0) must be > 0");
  need(E1 > 0 && std::isfinite(E1), "-E1 (sphere Young's modulus) must be > 0");
  need(nu1 > -1 && nu1 < 0.5, "-nu1 (sphere Poisson ratio) must be in (-1, 0.5)");
  need(E2 > 0 && std::isfinite(E2), "-E2 (half-space Young's modulus) must be > 0");
  need(nu2 > -1 && nu2 < 0.5, "-nu2 (half-space Poisson ratio) must be in (-1, 0.5)");
  need(quadrature >= 1 && quadrature <= element::max_contact_gauss,
       "-quadrature (contact Gauss points per element) must be in [1, " + std::to_string(element::max_contact_gauss) + "]");
  // The traction changes over a fraction of r0 (MODEL.md §2): elements and quadrature spacing
  // coarser than that cannot resolve the law.
  need(mesh.h <= 2.0, "-h (element size at contact) must be <= 2 r0 to resolve the interaction law");
  need(mesh.h / quadrature <= 0.5, "-h / -quadrature (contact point spacing) must be <= 0.5 r0 to resolve the law");
  need(lambda > 0, "-lambda (Maugis parameter of the comparison) must be > 0");
  need(cutoff > 2.0, "-cutoff (law cut-off, in r0) must be > 2");
  need(formulation == assembly::Formulation::SF || cutoff <= 100, "-formulation BF integrates every cell within the cut-off: -cutoff must be <= 100 r0");
  need(body_quadrature >= 1 && body_quadrature <= element::max_body_gauss, "-body_quadrature must be in [1, 16]");
  need(u_start < -1.0, "-u_start (first approach, in r0) must be < -1: the bodies start apart");
  for (double a : record_a) need(a > 0 && a < 0.6, "-record_a values (Maugis contact radii) must be in (0, 0.6) R0");
  mesh::partitioner_from_name(partitioner);
  SphereMeshOptions m = mesh;
  m.R = R();
  m.validate();
  path.validate();
}

double SphereSceneOptions::sphere_modulus() const {
  if (!rigid_flat) return E1;
  const double E_star = model::maugis::effective_modulus(E1, nu1, E2, nu2);
  return E_star * (1 - nu1 * nu1);
}

PetscErrorCode read_sphere_options(MPI_Comm comm, SphereSceneOptions* o) {
  char kin[32] = "finite", part[32] = "metis", form[8] = "SF", dir[PETSC_MAX_PATH_LEN];
  PetscInt nrec = 8;
  double rec[8];
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(PetscStrncpy(dir, o->output_dir.c_str(), sizeof dir));
  PetscOptionsBegin(comm, nullptr, "Sphere scene (MODEL.md 3); lengths in r0, moduli in E", "");
  PetscCall(PetscOptionsReal("-gamma_l", "size R0/r0, [5, 1e4]", "", o->gamma_L, &o->gamma_L, nullptr));
  PetscCall(PetscOptionsReal("-gamma_w", "adhesion strength E/w0, > 0", "", o->gamma_W, &o->gamma_W, nullptr));
  PetscCall(PetscOptionsReal("-E1", "sphere Young's modulus, > 0", "", o->E1, &o->E1, nullptr));
  PetscCall(PetscOptionsReal("-nu1", "sphere Poisson ratio, (-1, 0.5)", "", o->nu1, &o->nu1, nullptr));
  PetscCall(PetscOptionsReal("-E2", "half-space Young's modulus, > 0", "", o->E2, &o->E2, nullptr));
  PetscCall(PetscOptionsReal("-nu2", "half-space Poisson ratio, (-1, 0.5)", "", o->nu2, &o->nu2, nullptr));
  PetscBool rigid = o->rigid_flat ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(PetscOptionsBool("-rigid_flat", "rigid flat instead of the block (same E*)", "", rigid, &rigid, nullptr));
  o->rigid_flat = rigid;
  PetscCall(PetscOptionsReal("-h", "element size at the contact, r0, (0, 2]", "", o->mesh.h, &o->mesh.h, nullptr));
  PetscCall(PetscOptionsReal("-fine_extent", "radius of the zone of size h, R0, (0, 0.75]", "", o->mesh.fine_extent, &o->mesh.fine_extent, nullptr));
  PetscCall(PetscOptionsReal("-growth", "element size ratio outside it, [1, 2]", "", o->mesh.growth, &o->mesh.growth, nullptr));
  PetscCall(PetscOptionsReal("-block_width", "half-space block width, R0, >= 1", "", o->mesh.block_width, &o->mesh.block_width, nullptr));
  PetscCall(PetscOptionsReal("-block_depth", "half-space block depth, R0, >= 1", "", o->mesh.block_depth, &o->mesh.block_depth, nullptr));
  PetscCall(PetscOptionsInt("-quadrature", "contact Gauss points per element, [1, 32], h/quadrature <= 0.5 r0", "", o->quadrature, &o->quadrature, nullptr));
  PetscCall(PetscOptionsString("-formulation", "SF (surface force) or BF (body force, needs a cut-off: 20 r0 unless -cutoff)", "", form, form, sizeof form, nullptr));
  PetscCall(PetscOptionsInt("-body_quadrature", "BF: Gauss points per direction in a cell, [1, 16]", "", o->body_quadrature, &o->body_quadrature, nullptr));
  PetscCall(PetscOptionsString("-kinematics", "finite or small", "", kin, kin, sizeof kin, nullptr));
  PetscCall(PetscOptionsReal("-cutoff", "interaction cut-off, r0, > 2 (1e300: none)", "", o->cutoff, &o->cutoff, nullptr));
  PetscCall(PetscOptionsReal("-lambda", "Maugis parameter of the comparison, > 0", "", o->lambda, &o->lambda, nullptr));
  for (size_t i = 0; i < o->record_a.size(); ++i) rec[i] = o->record_a[i];
  nrec = static_cast<PetscInt>(o->record_a.size());
  PetscCall(PetscOptionsRealArray("-record_a", "Maugis contact radii of the recorded states, R0", "", rec, &nrec, &set));
  if (set) o->record_a.assign(rec, rec + nrec);
  PetscCall(PetscOptionsReal("-u_start", "first approach (apart), r0, < -1", "", o->u_start, &o->u_start, nullptr));
  PetscCall(path::read_path_options(PetscOptionsObject, comm, &o->path));
  PetscCall(PetscOptionsString("-partitioner", "metis, ptscotch or simple", "", part, part, sizeof part, nullptr));
  PetscCall(PetscOptionsString("-output_dir", "directory of the results", "", dir, dir, sizeof dir, nullptr));
  PetscOptionsEnd();
  PetscCheck(std::string(form) == "SF" || std::string(form) == "BF", comm, PETSC_ERR_USER_INPUT,
             "-formulation must be SF or BF, got %s", form);
  o->formulation = std::string(form) == "BF" ? assembly::Formulation::BF : assembly::Formulation::SF;
  if (o->formulation == assembly::Formulation::BF && o->cutoff >= 1e299) o->cutoff = 20.0;
  PetscCheck(std::string(kin) == "finite" || std::string(kin) == "small", comm, PETSC_ERR_USER_INPUT,
             "-kinematics must be finite or small, got %s", kin);
  o->kinematics = std::string(kin) == "small" ? element::Kinematics::small : element::Kinematics::finite;
  o->partitioner = part;
  o->output_dir = dir;
  o->mesh.R = o->R();
  o->path.u_start = o->u_start;
  o->path.u_stop = o->u_start;
  PetscCall(guard(comm, [&] { o->validate(); }));
  PetscFunctionReturn(0);
}

mesh::CellMesh sphere_mesh(const SphereSceneOptions& o) {
  SphereMeshOptions m = o.mesh;
  m.R = o.R();
  m.rigid_flat = o.rigid_flat;
  return sphere_scene_mesh(m);
}

assembly::ProblemSpec sphere_problem_spec(const SphereSceneOptions& o) {
  assembly::ProblemSpec spec;
  spec.materials = {model::NeoHookean{o.sphere_modulus(), o.nu1}, model::NeoHookean{o.E2, o.nu2}};
  spec.kinematics = o.kinematics;
  spec.law = model::scene_law(o.w0(), o.cutoff);
  spec.contact_gauss = o.quadrature;
  spec.formulation = o.formulation;
  spec.body_gauss = o.body_quadrature;
  if (o.rigid_flat) {
    // (r, 0, z) embedding: the flat z = 0 with normal +z.
    spec.contacts = {assembly::ContactSpec{sphere_body, 0, std::make_shared<model::HalfSpace>(Vec3::Zero(), Vec3(0, 0, 1))}};
  } else {
    spec.contacts = {assembly::ContactSpec{sphere_body, block_body, nullptr}, assembly::ContactSpec{block_body, sphere_body, nullptr}};
  }
  spec.load_body = sphere_body;
  spec.load_direction = Vec3(0, 0, 1);  // the block pushes the sphere up when compressive
  return spec;
}

model::maugis::Model sphere_maugis(const SphereSceneOptions& o) {
  model::maugis::Parameters p;
  p.R = o.R();
  p.E1 = o.E1;
  p.nu1 = o.nu1;
  p.E2 = o.E2;
  p.nu2 = o.nu2;
  model::InteractionLaw law;
  law.w0 = o.w0();
  p.dgamma = model::work_of_adhesion(law);
  p.lambda = o.lambda;
  return model::maugis::Model(p);
}

path::PathOptions sphere_path_options(const SphereSceneOptions& o, const model::maugis::Model& model) {
  path::PathOptions p = o.path;
  p.record.clear();
  double last = 0;
  for (size_t i = 0; i < o.record_a.size(); ++i) {
    const double a = o.record_a[i];
    const model::maugis::ContactState s = model.at_contact_radius(a * o.R());
    path::RecordTarget t;
    t.label = "a=" + std::to_string(a);
    t.id = static_cast<int>(i);  // (SphereReport::state: its Maugis contact radius)
    if (s.r_s > 0) {  // pair by contact radius: CGC's sign change of the traction is Maugis' r_s
      t.quantity = path::RecordTarget::Quantity::a;
      t.value = s.r_s;
    } else {  // no compressive zone in Maugis: pair by load on the same branch
      const double A = a * o.R() / model.length_scale();
      t.quantity = path::RecordTarget::Quantity::P;
      t.value = s.P;
      t.branch = model::maugis::slope(model.lambda(), A).dDbar_dA > 0 ? path::RecordTarget::Branch::stable
                                                                : path::RecordTarget::Branch::unstable;
    }
    last = std::max(last, s.r_s);
    p.record.push_back(t);
  }
  p.a_turn = last > 0 ? last : 0.42 * o.R();
  return p;
}

}  // namespace cgc::scene
