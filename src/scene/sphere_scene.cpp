#include "cgc/scene/sphere_scene.hpp"

#include <algorithm>
#include <cmath>

#include "cgc/mesh/elevate.hpp"
#include "cgc/model/obstacle.hpp"
#include "cgc/core/options.hpp"

namespace cgc::scene {

void SphereSceneOptions::validate() const {
  numbers.validate();
  need(numbers.gamma_L >= 5 && numbers.gamma_L <= 1e4, "-gamma_l (R0/r0) must be in [5, 1e4]", numbers.gamma_L);
  sphere.validate("1");
  block.validate("2");
  need(quadrature >= 1 && quadrature <= element::max_contact_gauss,
       "-quadrature (contact Gauss points per element) must be in [1, " + std::to_string(element::max_contact_gauss) + "]",
       quadrature);
  // The traction changes over a fraction of r0 (MODEL.md §2): elements and quadrature spacing
  // coarser than that cannot resolve the law.
  need(mesh.h <= 2.0, "-h (element size at contact) must be <= 2 r0 to resolve the interaction law", mesh.h);
  need(mesh.h / quadrature <= 0.5, "-h / -quadrature (contact point spacing) must be <= 0.5 r0 to resolve the law",
       mesh.h / quadrature);
  need(order == 1 || order == 2, "-order (of the elements) must be 1 (Q1P0) or 2 (Q2P1)", order);
  need(order == 1 || formulation == assembly::Formulation::SF, "-order 2 (Q2P1) is built for -formulation SF only");
  need(order == 1 || rigid_flat || kinematics == element::Kinematics::finite,
       "-order 2 (Q2P1) meets the deformable block with -kinematics finite only (the linear theory's pairing is of order 1)");
  need(order == 1 || rigid_flat || projection == element::NeighbourProjection::normal_field,
       "-order 2 (Q2P1) meets the deformable block along the normal field only (-projection normal_field): "
       "the closest point on curved segments is not built");
  need(lambda > 0, "-lambda (Maugis parameter of the comparison) must be > 0", lambda);
  need(cutoff > 2.0, "-cutoff (law cut-off, in r0) must be > 2", cutoff);
  need(formulation == assembly::Formulation::SF || cutoff <= 100,
       "-formulation BF integrates every cell within the cut-off: -cutoff must be <= 100 r0", cutoff);
  need(kinematics == element::Kinematics::finite || formulation == assembly::Formulation::SF,
       "-kinematics small (the linear theory) is built for -formulation SF only");
  need(body_quadrature >= 1 && body_quadrature <= element::max_body_gauss,
       "-body_quadrature must be in [1, " + std::to_string(element::max_body_gauss) + "]", body_quadrature);
  need(u_start < -1.0, "-u_start (first approach, in r0) must be < -1: the bodies start apart", u_start);
  for (double a : record_a) need(a > 0 && a < 0.6, "-record_a values (Maugis contact radii) must be in (0, 0.6) R0", a);
  SphereMeshOptions m = mesh;
  m.R = R();
  m.validate();
  chosen_path(path, numbers.gamma_W).validate();
}

double SphereSceneOptions::sphere_modulus() const {
  if (!rigid_flat) return sphere.E;
  const double E_star = model::maugis::effective_modulus(sphere.E, sphere.nu, block.E, block.nu);
  return E_star * (1 - sphere.nu * sphere.nu);
}

namespace {
// The sphere's geometry and mesh: -gamma_l, -rigid_flat, -h, -order, -fine_extent, -growth,
// -fine_depth, -block_*.
PetscErrorCode read_geometry(PetscOptionItems* PetscOptionsObject, SphereSceneOptions* o) {
  SphereMeshOptions& m = o->mesh;
  PetscBool rigid = o->rigid_flat ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsBool("-rigid_flat", "rigid flat instead of the block (same E*)", "", rigid, &rigid, nullptr));
  o->rigid_flat = rigid;
  PetscCall(PetscOptionsReal("-h", "element size at the contact, r0, (0, 2]", "", m.h, &m.h, nullptr));
  PetscCall(PetscOptionsInt("-order", "of the elements: 1 (Q1P0) or 2 (Q2P1)", "", o->order, &o->order, nullptr));
  PetscCall(PetscOptionsReal("-fine_extent", "radius of the zone of size h, R0, (0, 0.75]", "", m.fine_extent, &m.fine_extent, nullptr));
  PetscCall(PetscOptionsReal("-growth", "element size ratio outside it, [1, 2]", "", m.growth, &m.growth, nullptr));
  PetscCall(PetscOptionsReal("-fine_depth", "depth of the layer of size h, r0, (0, R0/4] (3, 6, .. cells; levels 3x coarser below), or 0 (the graded mesh)", "", m.fine_depth, &m.fine_depth, nullptr));
  PetscCall(PetscOptionsReal("-block_width", "half-space block width, R0, >= 1", "", m.block_width, &m.block_width, nullptr));
  PetscCall(PetscOptionsReal("-block_depth", "half-space block depth, R0, >= 1", "", m.block_depth, &m.block_depth, nullptr));
  PetscFunctionReturn(0);
}

// How the contact is integrated: -quadrature, -formulation, -body_quadrature, -kinematics,
// -densities, -cutoff.
PetscErrorCode read_discretisation(PetscOptionItems* PetscOptionsObject, SphereSceneOptions* o) {
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsInt("-quadrature", "contact Gauss points per element, [1, 32], h/quadrature <= 0.5 r0", "", o->quadrature, &o->quadrature, nullptr));
  PetscCall(read_choice<assembly::Formulation>(PetscOptionsObject, "-formulation",
                                               "SF (surface force) or BF (body force, needs a cut-off: 20 r0 unless -cutoff)",
                                               {{"SF", assembly::Formulation::SF}, {"BF", assembly::Formulation::BF}}, &o->formulation));
  PetscCall(PetscOptionsInt("-body_quadrature", "BF: Gauss points per direction in a cell, [1, 16]", "", o->body_quadrature, &o->body_quadrature, nullptr));
  PetscCall(read_kinematics(PetscOptionsObject, &o->kinematics));
  PetscCall(read_densities(PetscOptionsObject, &o->densities));
  PetscCall(read_choice<element::NeighbourProjection>(
      PetscOptionsObject, "-projection",
      "two bodies: where a point projects onto the other surface, closest (point) or normal_field (continuous at the nodes)",
      {{"closest", element::NeighbourProjection::closest_point}, {"normal_field", element::NeighbourProjection::normal_field}},
      &o->projection));
  PetscCall(PetscOptionsReal("-cutoff", "interaction cut-off, r0, > 2 (1e300: none)", "", o->cutoff, &o->cutoff, nullptr));
  PetscFunctionReturn(0);
}

// The comparison with Maugis and the path: -lambda, -record_a, -u_start, the path's options.
PetscErrorCode read_experiment(PetscOptionItems* PetscOptionsObject, MPI_Comm comm, SphereSceneOptions* o) {
  double rec[8];
  PetscInt nrec = static_cast<PetscInt>(std::min<size_t>(o->record_a.size(), 8));  // (at most as many as the default)
  PetscBool set;
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsReal("-lambda", "Maugis parameter of the comparison, > 0", "", o->lambda, &o->lambda, nullptr));
  std::copy(o->record_a.begin(), o->record_a.begin() + nrec, rec);
  PetscCall(PetscOptionsRealArray("-record_a", "Maugis contact radii of the recorded states, R0, in (0, 0.6)", "", rec, &nrec, &set));
  if (set) o->record_a.assign(rec, rec + nrec);
  PetscCall(PetscOptionsReal("-u_start", "first approach (apart), r0, < -1", "", o->u_start, &o->u_start, nullptr));
  PetscCall(path::read_path_options(PetscOptionsObject, comm, &o->path));
  PetscFunctionReturn(0);
}
}  // namespace

PetscErrorCode read_sphere_options(MPI_Comm comm, SphereSceneOptions* o) {
  PetscFunctionBeginUser;
  PetscCall(options_block(comm, "Sphere scene (MODEL.md 3); lengths in r0, moduli in E", [&](PetscOptionItems* PetscOptionsObject) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(read_model_numbers(PetscOptionsObject, "size R0/r0 (the sphere radius), [5, 1e4]", &o->numbers));
    PetscCall(read_elastic_body(PetscOptionsObject, "1", "sphere", &o->sphere));
    PetscCall(read_elastic_body(PetscOptionsObject, "2", "half-space", &o->block));
    PetscCall(read_geometry(PetscOptionsObject, o));
    PetscCall(read_discretisation(PetscOptionsObject, o));
    PetscCall(read_experiment(PetscOptionsObject, comm, o));
    PetscCall(read_partitioner(PetscOptionsObject, &o->partitioner));
    PetscCall(read_output_dir(PetscOptionsObject, &o->output_dir));
    PetscFunctionReturn(0);
  }));
  if (o->formulation == assembly::Formulation::BF && o->cutoff >= 1e299) o->cutoff = 20.0;
  o->mesh.R = o->R();
  o->path.u_start = o->u_start;
  o->path.u_stop = o->u_start;
  PetscCall(guard(comm, [&] { o->validate(); }));
  PetscCall(say_chosen_following(comm, o->path, o->numbers.gamma_W));
  PetscFunctionReturn(0);
}

mesh::CellMesh sphere_mesh(const SphereSceneOptions& o) {
  SphereMeshOptions m = o.mesh;
  m.R = o.R();
  m.rigid_flat = o.rigid_flat;
  mesh::CellMesh q1 = sphere_scene_mesh(m);
  if (o.order == 1) return q1;
  // The sphere's centre is (0, R): its contact faces' middles go onto it; the block's top is flat.
  const double R = m.R;
  return mesh::elevate_to_q2(q1, [R](int body, const std::array<double, 2>& x) {
    if (body != sphere_body) return x;
    const double dr = x[0], dz = x[1] - R, d = std::hypot(dr, dz);
    return std::array<double, 2>{R * dr / d, R + R * dz / d};
  });
}

assembly::ProblemSpec sphere_problem_spec(const SphereSceneOptions& o) {
  assembly::ProblemSpec spec;
  spec.materials = {model::NeoHookean{o.sphere_modulus(), o.sphere.nu}, model::NeoHookean{o.block.E, o.block.nu}};
  spec.kinematics = o.kinematics;
  spec.law = model::scene_law(o.w0(), o.cutoff);
  spec.contact_gauss = o.quadrature;
  spec.formulation = o.formulation;
  spec.densities = o.densities;
  spec.projection = o.projection;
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

PetscErrorCode make_sphere_problem(MPI_Comm comm, const SphereSceneOptions& o, std::unique_ptr<assembly::Problem>* problem) {
  mesh::CellMesh mesh;
  PetscFunctionBeginUser;
  PetscCall(guard(comm, [&] { mesh = sphere_mesh(o); }));
  PetscCall(assembly::make_problem(comm, mesh, o.partitioner, sphere_problem_spec(o), problem));
  PetscFunctionReturn(0);
}

model::maugis::Model sphere_maugis(const SphereSceneOptions& o) {
  model::maugis::Parameters p;
  p.R = o.R();
  p.E1 = o.sphere.E;
  p.nu1 = o.sphere.nu;
  p.E2 = o.block.E;
  p.nu2 = o.block.nu;
  model::InteractionLaw law;
  law.w0 = o.w0();
  p.dgamma = model::work_of_adhesion(law);
  p.lambda = o.lambda;
  return model::maugis::Model(p);
}

path::Part maugis_part(const model::maugis::Model& model, double a) {
  namespace mg = model::maugis;
  using Branch = path::RecordTarget::Branch;
  const double lambda = model.lambda(), A = a / model.length_scale();
  const mg::JumpIn in = mg::displacement_control_jump_in(lambda);
  path::Part part;
  if (in.where == mg::Where::none) part.branch = Branch::any;
  else if (A < in.from.A) part.branch = Branch::apart;
  else if (A < mg::displacement_control_pulloff(lambda).state.A) part.branch = Branch::unstable;
  else part.branch = Branch::contact;
  const mg::Transition least = mg::load_control_pulloff(lambda);
  part.side = least.where == mg::Where::stationary && A < least.state.A ? path::RecordTarget::Side::before_least_load
                                                                        : path::RecordTarget::Side::beyond_least_load;
  return part;
}

path::PathOptions sphere_path_options(const SphereSceneOptions& o, const model::maugis::Model& model) {
  path::PathOptions p = chosen_path(o.path, o.numbers.gamma_W);
  p.record.clear();
  double last = 0;
  for (size_t i = 0; i < o.record_a.size(); ++i) {
    const double a = o.record_a[i] * o.R();
    const model::maugis::ContactState s = model.at_contact_radius(a);
    const path::Part part = maugis_part(model, a);
    path::RecordTarget t;
    t.label = "a=" + std::to_string(o.record_a[i]);
    t.id = static_cast<int>(i);  // (SphereReport::state: its Maugis contact radius)
    t.branch = part.branch;
    if (s.r_s > 0) {  // by contact radius: CGC's sign change of the traction is Maugis' r_s
      // (a grows along the branch: the branch alone places the state)
      t.quantity = path::RecordTarget::Quantity::a;
      t.value = s.r_s;
    } else {  // no compressive zone in Maugis: by load, on his side of the least load too
      t.quantity = path::RecordTarget::Quantity::P;
      t.value = s.P;
      t.side = part.side;
    }
    last = std::max(last, s.r_s);
    p.record.push_back(t);
  }
  p.a_turn = last > 0 ? last : 0.42 * o.R();
  return p;
}

}  // namespace cgc::scene
