#include "cgc/scene/indent_scene.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <unistd.h>

#include "cgc/mesh/elevate.hpp"
#include "cgc/model/obstacle.hpp"
#include "cgc/core/options.hpp"

namespace cgc::scene {

double machine_memory_gb() {
  return static_cast<double>(sysconf(_SC_PHYS_PAGES)) * static_cast<double>(sysconf(_SC_PAGESIZE)) / 1e9;
}

// Peak resident memory over the dofs, from whole runs on 2 ranks (docs/performance.md,
// /usr/bin/time -v): the 3D fine film, 185,000 dofs, 2 x 3.3 GB, 36 kB per dof, nearly all of
// it the MUMPS factorisation's fill; the cone's 33,700 dofs, 2 x 110 MB less PETSc's own ~50 MB
// per rank, some 4 kB per dof. A nested-dissection factorisation fills as n^(4/3) in 3D (so the
// cost per dof grows as n^(1/3)) and as n log n in 2D (kept at the measured cost); 0.1 GB per
// rank on top for PETSc itself.
double estimated_memory_gb(const IndentSceneOptions& o) {
  IndentMeshOptions m = o.mesh;
  m.R0 = o.R0();
  m.axisymmetric = o.indenter == IndentSceneOptions::Indenter::cone;
  m.validate();
  // (Order 2: a node per corner, edge and cell, some 4 per corner.)
  const double dofs = static_cast<double>(indent_scene_nodes(m)) * (m.axisymmetric ? 2 : 3) * (o.order == 2 ? 4 : 1);
  const double bytes_per_dof = m.axisymmetric ? 4e3 : 36e3 * std::cbrt(dofs / 185000.0);
  return 0.2 + dofs * bytes_per_dof / 1e9;
}

void IndentSceneOptions::validate() const {
  numbers.validate();
  need(numbers.gamma_L >= 5 && numbers.gamma_L <= 1e4, "-gamma_l (R0/r0) must be in [5, 1e4]", numbers.gamma_L);
  film.validate("");
  IndentMeshOptions m = mesh;
  m.R0 = R0();
  m.validate();
  need(quadrature >= 1 && quadrature <= element::max_contact_gauss,
       "-quadrature must be in [1, " + std::to_string(element::max_contact_gauss) + "]", quadrature);
  // The traction changes over a fraction of r0: the contact points must be closer than that.
  if (mesh.refine_h == 0)
    need(R0() / mesh.elements_per_R0 / quadrature <= 0.5,
         "-mesh / -quadrature: contact point spacing R0/(N q) must be <= 0.5 r0 to resolve the law",
         R0() / mesh.elements_per_R0 / quadrature);
  else
    need(mesh.refine_h / quadrature <= 0.5, "-refine_h / -quadrature: contact point spacing h/q must be <= 0.5 r0 to resolve the law",
         mesh.refine_h / quadrature);
  need(order == 1 || order == 2, "-order (of the elements) must be 1 (Q1P0) or 2 (Q2P1)", order);
  need(order == 1 || indenter == Indenter::cone, "-order 2 (Q2P1) is axisymmetric: it needs -indenter cone");
  need(memory_limit >= 0, "-memory_limit (GB) must be >= 0 (0: the machine's memory)", memory_limit);
  const double limit = memory_limit > 0 ? memory_limit : machine_memory_gb();
  const double estimate = estimated_memory_gb(*this);
  char too_large[256];
  std::snprintf(too_large, sizeof too_large,
                "-mesh / -refine_h / -refine_radius / -refine_depth / -segment: the film mesh would need some %.3g GB, "
                "over -memory_limit %.3g GB",
                estimate, limit);
  need(estimate <= limit, too_large);
  need(gap * R0() >= 1 && gap < 0.5, "-gap (initial gap, R0) must be in [r0/R0, 0.5): the tip starts outside the law's core", gap);
  need(u_max > gap && u_max < 0.9, "-u_max (indenter travel, R0) must be in (gap, 0.9)", u_max);
  need(u_end < gap, "-u_end must lie below the initial gap (the indenter ends apart)", u_end);
  need(cutoff > 2, "-cutoff (law cut-off, in r0) must be > 2", cutoff);
  need(checkpoint_interval >= 0, "-checkpoint_interval (seconds) must be >= 0", checkpoint_interval);
  chosen_path(path, numbers.gamma_W).validate();
}

namespace {
// -mesh: coarse (10 elements along R0), fine (25) or their number.
PetscErrorCode read_mesh_size(PetscOptionItems* PetscOptionsObject, MPI_Comm comm, int* elements_per_R0) {
  char mesh[32] = "coarse";
  PetscFunctionBeginUser;
  if (*elements_per_R0 != 10) PetscCall(PetscSNPrintf(mesh, sizeof mesh, "%d", *elements_per_R0));
  PetscCall(PetscOptionsString("-mesh", "coarse (10 elements along R0), fine (25) or a number in [2, 200]", "", mesh, mesh, sizeof mesh, nullptr));
  const std::string m = mesh;
  char* end = nullptr;
  const long n = m == "coarse" ? 10 : m == "fine" ? 25 : std::strtol(mesh, &end, 10);
  PetscCheck(!end || (*end == '\0' && n >= 2 && n <= 200), comm, PETSC_ERR_USER_INPUT,
             "-mesh must be coarse, fine or a number of elements along R0 in [2, 200], got %s", mesh);
  *elements_per_R0 = static_cast<int>(n);
  PetscFunctionReturn(0);
}

// The film, its mesh and the indenter: -indenter, -gamma_l, -gamma_w, -E, -nu, -mesh, ...
PetscErrorCode read_geometry(PetscOptionItems* PetscOptionsObject, MPI_Comm comm, IndentSceneOptions* o) {
  using Indenter = IndentSceneOptions::Indenter;
  PetscFunctionBeginUser;
  PetscCall(read_choice<Indenter>(PetscOptionsObject, "-indenter",
                                  "pyramid (Vickers, quarter model, 3D) or cone (its equal-area cone, axisymmetric)",
                                  {{"pyramid", Indenter::pyramid}, {"cone", Indenter::cone}}, &o->indenter));
  PetscCall(read_model_numbers(PetscOptionsObject, "film thickness R0/r0, [5, 1e4]", &o->numbers));
  PetscCall(read_elastic_body(PetscOptionsObject, "", "film", &o->film));
  PetscCall(read_mesh_size(PetscOptionsObject, comm, &o->mesh.elements_per_R0));
  PetscCall(PetscOptionsInt("-order", "of the elements: 1 (Q1P0) or 2 (Q2P1, -indenter cone only)", "", o->order, &o->order, nullptr));
  PetscCall(PetscOptionsReal("-segment", "the film segment's half-width (the quarter's side; the round film's radius), R0, [1, 20]",
                             "", o->mesh.width, &o->mesh.width, nullptr));
  PetscCall(read_choice<FarSide>(PetscOptionsObject, "-far_side",
                                 "the segment's far sides: free, roller (normal displacement held) or clamped (held as the substrate)",
                                 {{"free", FarSide::free}, {"roller", FarSide::roller}, {"clamped", FarSide::clamped}},
                                 &o->mesh.far_side));
  PetscCall(PetscOptionsReal("-fine_extent", "half-width of the uniform zone under the indenter, R0", "", o->mesh.fine_extent, &o->mesh.fine_extent, nullptr));
  PetscCall(PetscOptionsReal("-growth", "element size ratio outside it, [1, 2]", "", o->mesh.growth, &o->mesh.growth, nullptr));
  PetscCall(PetscOptionsReal("-refine_h", "local refinement: the finest element size at the surface, r0, [0.05, 1] (0: off, the -mesh film)",
                             "", o->mesh.refine_h, &o->mesh.refine_h, nullptr));
  PetscCall(PetscOptionsReal("-refine_radius", "local refinement: width of the box of size -refine_h about the axis, R0", "",
                             o->mesh.refine_radius, &o->mesh.refine_radius, nullptr));
  PetscCall(PetscOptionsReal("-refine_depth", "local refinement: depth of that box, R0; coarser by 3 per level beyond and below, to the -mesh size",
                             "", o->mesh.refine_depth, &o->mesh.refine_depth, nullptr));
  PetscCall(PetscOptionsReal("-memory_limit", "refuse a mesh estimated to need more memory, GB (0: the machine's)", "",
                             o->memory_limit, &o->memory_limit, nullptr));
  PetscFunctionReturn(0);
}

// The travel, the contact's integration and law, the path, the run: -gap, -u_max, ..., -resume.
PetscErrorCode read_experiment(PetscOptionItems* PetscOptionsObject, MPI_Comm comm, IndentSceneOptions* o) {
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsReal("-gap", "initial tip-film gap, R0, (0, 0.5)", "", o->gap, &o->gap, nullptr));
  PetscCall(PetscOptionsReal("-u_max", "indenter travel at the turn, R0, (gap, 0.9)", "", o->u_max, &o->u_max, nullptr));
  PetscCall(PetscOptionsReal("-u_end", "travel where unloading ends, R0, < gap", "", o->u_end, &o->u_end, nullptr));
  PetscCall(PetscOptionsInt("-quadrature", "contact Gauss points per direction, R0/(mesh quadrature) <= 0.5 r0", "", o->quadrature, &o->quadrature, nullptr));
  PetscCall(read_kinematics(PetscOptionsObject, &o->kinematics));
  PetscCall(read_densities(PetscOptionsObject, &o->densities));
  PetscCall(PetscOptionsReal("-cutoff", "interaction cut-off, r0, > 2 (1e300: none)", "", o->cutoff, &o->cutoff, nullptr));
  PetscCall(PetscOptionsBool("-attraction", "false: repulsive wall only (adhesion switched off)", "", o->attraction, &o->attraction, nullptr));
  PetscCall(PetscOptionsReal("-azimuth", "pyramid rotation about its axis, degrees", "", o->azimuth, &o->azimuth, nullptr));
  // The round film's section factors in 6 triangular solves' time (12,660 dofs, 1 rank), so
  // GMRES on a kept factorisation costs more than factoring afresh: 0.73 of the wall with 0
  // (docs/performance.md). The 3D film's factors in some 40: it keeps them.
  if (o->indenter == IndentSceneOptions::Indenter::cone) o->path.reuse_its = 0;
  PetscCall(path::read_path_options(PetscOptionsObject, comm, &o->path));
  PetscCall(read_partitioner(PetscOptionsObject, &o->partitioner));
  PetscCall(read_output_dir(PetscOptionsObject, &o->output_dir));
  PetscCall(PetscOptionsBool("-resume", "go on from the checkpoint in -output_dir", "", o->resume, &o->resume, nullptr));
  PetscCall(PetscOptionsReal("-checkpoint_interval", "seconds between checkpoints, >= 0 (0: every state)", "",
                             o->checkpoint_interval, &o->checkpoint_interval, nullptr));
  PetscFunctionReturn(0);
}
}  // namespace

PetscErrorCode read_indent_options(MPI_Comm comm, IndentSceneOptions* o) {
  PetscFunctionBeginUser;
  PetscCall(options_block(comm, "Indent scene (MODEL.md 4); lengths in r0 or R0 as stated, moduli in E", [&](PetscOptionItems* PetscOptionsObject) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(read_geometry(PetscOptionsObject, comm, o));
    PetscCall(read_experiment(PetscOptionsObject, comm, o));
    PetscFunctionReturn(0);
  }));
  o->mesh.R0 = o->R0();
  PetscCall(guard(comm, [&] { o->validate(); }));
  PetscCall(say_chosen_following(comm, o->path, o->numbers.gamma_W));
  PetscFunctionReturn(0);
}

mesh::CellMesh indent_mesh(const IndentSceneOptions& o) {
  IndentMeshOptions m = o.mesh;
  m.R0 = o.R0();
  m.axisymmetric = o.indenter == IndentSceneOptions::Indenter::cone;
  mesh::CellMesh q1 = indent_scene_mesh(m);
  return o.order == 2 ? mesh::elevate_to_q2(q1) : q1;  // (the film's surface is flat: its chords are)
}

assembly::ProblemSpec indent_problem_spec(const IndentSceneOptions& o) {
  assembly::ProblemSpec spec;
  spec.materials = {model::NeoHookean{o.film.E, o.film.nu}};
  spec.kinematics = o.kinematics;
  spec.densities = o.densities;
  spec.law = model::scene_law(o.w0(), o.cutoff);
  spec.law.attraction = o.attraction;
  spec.contact_gauss = o.quadrature;
  const Vec3 tip(0, 0, o.gap * o.R0());  // (axisymmetric: points meet it embedded as (r, 0, z))
  spec.load_body = film_body;
  if (o.indenter == IndentSceneOptions::Indenter::cone) {
    const double half_angle = model::Cone::equal_area_half_angle(model::VickersPyramid::vickers_half_angle);
    spec.contacts = {assembly::ContactSpec{film_body, 0, std::make_shared<model::Cone>(tip, half_angle)}};
    spec.load_direction = Vec3(0, 0, -1);  // P > 0 when the indenter pushes the film down
  } else {
    auto pyramid = std::make_shared<model::VickersPyramid>(tip, model::VickersPyramid::vickers_half_angle, o.azimuth);
    spec.contacts = {assembly::ContactSpec{film_body, 0, pyramid}};
    spec.load_direction = Vec3(0, 0, -4);  // ... of which the quarter model carries a quarter
  }
  return spec;
}

PetscErrorCode make_indent_problem(MPI_Comm comm, const IndentSceneOptions& o, std::unique_ptr<assembly::Problem>* problem) {
  mesh::CellMesh mesh;
  PetscFunctionBeginUser;
  PetscCall(guard(comm, [&] { mesh = indent_mesh(o); }));
  PetscCall(assembly::make_problem(comm, mesh, o.partitioner, indent_problem_spec(o), problem));
  PetscFunctionReturn(0);
}

path::PathOptions indent_path_options(const IndentSceneOptions& o) {
  path::PathOptions p = chosen_path(o.path, o.numbers.gamma_W);
  p.u_start = 0.0;
  p.start_backoff = 0.02 * o.R0();  // strong adhesion: the film may jump to the tip at once
  p.du_first = 0.005 * o.R0();
  p.a_turn = 0.0;
  p.u_turn = o.u_max * o.R0();
  p.u_stop = o.u_end * o.R0();
  // The fields are written at the turn, u = u_max (sigma_r about the tip). A state at u = gap,
  // where the tip reaches the undeformed surface, closes the stretch over which the most
  // attractive force before contact is taken (wherever the states before it fell). (Appended
  // after u_max: a checkpoint written before it existed resumes without it, PathFollower::resume.)
  p.record = {path::RecordTarget{path::RecordTarget::Quantity::u, o.u_max * o.R0(), path::RecordTarget::Branch::any, "u_max", indent_record_u_max},
              path::RecordTarget{path::RecordTarget::Quantity::u, o.gap * o.R0(), path::RecordTarget::Branch::any, "contact_onset", indent_record_contact_onset}};
  return p;
}

std::string indent_scene_name(const IndentSceneOptions& o) {
  const IndentMeshOptions& m = o.mesh;
  char line[512];
  std::snprintf(line, sizeof line,
                "indent gamma_l %.15g gamma_w %.15g E %.15g nu %.15g mesh %d fine_extent %.15g width %.15g "
                "growth %.15g grade_depth %d gap %.15g u_max %.15g u_end %.15g quadrature %d kinematics %s "
                "cutoff %.15g attraction %d azimuth %.15g path %s",
                o.numbers.gamma_L, o.numbers.gamma_W, o.film.E, o.film.nu, m.elements_per_R0, m.fine_extent, m.width, m.growth,
                static_cast<int>(m.grade_depth), o.gap, o.u_max, o.u_end, o.quadrature,
                o.kinematics == element::Kinematics::small ? "small" : "finite", o.cutoff, static_cast<int>(o.attraction),
                o.azimuth, following_name(chosen_path(o.path, o.numbers.gamma_W).following));
  // (The pyramid's name with the reference densities and free far sides is the one earlier
  // checkpoints carry: they were computed so.)
  std::string name = line;
  if (o.indenter == IndentSceneOptions::Indenter::cone) name += " indenter cone";
  if (o.densities == assembly::Densities::current && o.kinematics == element::Kinematics::finite) name += " densities current";
  if (m.far_side != FarSide::free) name += std::string(" far_side ") + far_side_name(m.far_side);
  if (o.order == 2) name += " order 2";
  if (m.refine_h > 0) {
    std::snprintf(line, sizeof line, " refine_h %.15g refine_radius %.15g refine_depth %.15g", m.refine_h, m.refine_radius, m.refine_depth);
    name += line;
  }
  return name;
}

}  // namespace cgc::scene
