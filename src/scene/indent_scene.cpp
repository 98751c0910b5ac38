#include "cgc/scene/indent_scene.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "cgc/model/obstacle.hpp"
#include "cgc/core/options.hpp"

namespace cgc::scene {

namespace {
void need(bool ok, const std::string& msg) {
  if (!ok) throw std::invalid_argument(msg);
}
}  // namespace

void IndentSceneOptions::validate() const {
  need(gamma_L >= 5 && gamma_L <= 1e4, "-gamma_l (R0/r0) must be in [5, 1e4]");
  need(gamma_W > 0 && std::isfinite(gamma_W), "-gamma_w (E/w0) must be > 0");
  need(E > 0, "-E must be > 0");
  need(nu > -1 && nu < 0.5, "-nu must be in (-1, 0.5)");
  IndentMeshOptions m = mesh;
  m.R0 = R0();
  m.validate();
  need(quadrature >= 1 && quadrature <= element::max_contact_gauss,
       "-quadrature must be in [1, " + std::to_string(element::max_contact_gauss) + "]");
  // The traction changes over a fraction of r0: the contact points must be closer than that.
  need(R0() / mesh.elements_per_R0 / quadrature <= 0.5,
       "-mesh / -quadrature: contact point spacing R0/(N q) must be <= 0.5 r0 to resolve the law");
  need(gap > 0 && gap < 0.5, "-gap (initial gap, R0) must be in (0, 0.5)");
  need(u_max > gap && u_max < 0.9, "-u_max (indenter travel, R0) must be in (gap, 0.9)");
  need(u_end < gap, "-u_end must lie below the initial gap (the indenter ends apart)");
  need(cutoff > 2, "-cutoff must be > 2 r0");
  need(checkpoint_interval >= 0, "-checkpoint_interval (seconds) must be >= 0");
  mesh::partitioner_from_name(partitioner);
  path.validate();
}

PetscErrorCode read_indent_options(MPI_Comm comm, IndentSceneOptions* o) {
  char mesh[32] = "coarse", indenter[32] = "pyramid", kin[32] = "finite", part[32] = "metis", dir[PETSC_MAX_PATH_LEN];
  PetscFunctionBeginUser;
  PetscCall(PetscStrncpy(dir, o->output_dir.c_str(), sizeof dir));
  PetscOptionsBegin(comm, nullptr, "Indent scene (MODEL.md 4); lengths in r0 or R0 as stated, moduli in E", "");
  PetscCall(PetscOptionsString("-indenter", "pyramid (Vickers, quarter model, 3D) or cone (its equal-area cone, axisymmetric)",
                               "", indenter, indenter, sizeof indenter, nullptr));
  PetscCall(PetscOptionsReal("-gamma_l", "film thickness R0/r0, [5, 1e4]", "", o->gamma_L, &o->gamma_L, nullptr));
  PetscCall(PetscOptionsReal("-gamma_w", "adhesion strength E/w0, > 0 (cases 1000, 10, 2.17)", "", o->gamma_W, &o->gamma_W, nullptr));
  PetscCall(PetscOptionsReal("-E", "film Young's modulus, > 0", "", o->E, &o->E, nullptr));
  PetscCall(PetscOptionsReal("-nu", "film Poisson ratio, (-1, 0.5)", "", o->nu, &o->nu, nullptr));
  PetscCall(PetscOptionsString("-mesh", "coarse (10 elements along R0), fine (25) or a number", "", mesh, mesh, sizeof mesh, nullptr));
  PetscCall(PetscOptionsReal("-fine_extent", "half-width of the uniform zone under the indenter, R0", "", o->mesh.fine_extent, &o->mesh.fine_extent, nullptr));
  PetscCall(PetscOptionsReal("-growth", "element size ratio outside it, [1, 2]", "", o->mesh.growth, &o->mesh.growth, nullptr));
  PetscCall(PetscOptionsReal("-gap", "initial tip-film gap, R0", "", o->gap, &o->gap, nullptr));
  PetscCall(PetscOptionsReal("-u_max", "indenter travel at the turn, R0", "", o->u_max, &o->u_max, nullptr));
  PetscCall(PetscOptionsReal("-u_end", "travel where unloading ends, R0", "", o->u_end, &o->u_end, nullptr));
  PetscCall(PetscOptionsInt("-quadrature", "contact Gauss points per direction", "", o->quadrature, &o->quadrature, nullptr));
  PetscCall(PetscOptionsString("-kinematics", "finite or small", "", kin, kin, sizeof kin, nullptr));
  PetscCall(PetscOptionsReal("-cutoff", "interaction cut-off, r0 (1e300: none)", "", o->cutoff, &o->cutoff, nullptr));
  PetscCall(PetscOptionsBool("-attraction", "false: repulsive wall only (adhesion switched off)", "", o->attraction, &o->attraction, nullptr));
  PetscCall(PetscOptionsReal("-azimuth", "pyramid rotation about its axis, degrees", "", o->azimuth, &o->azimuth, nullptr));
  PetscCall(path::read_path_options(PetscOptionsObject, comm, &o->path));
  PetscCall(PetscOptionsString("-partitioner", "metis, ptscotch or simple", "", part, part, sizeof part, nullptr));
  PetscCall(PetscOptionsString("-output_dir", "directory of the results", "", dir, dir, sizeof dir, nullptr));
  PetscCall(PetscOptionsBool("-resume", "go on from the checkpoint in -output_dir", "", o->resume, &o->resume, nullptr));
  PetscCall(PetscOptionsReal("-checkpoint_interval", "seconds between checkpoints, >= 0 (0: every state)", "",
                             o->checkpoint_interval, &o->checkpoint_interval, nullptr));
  PetscOptionsEnd();
  const std::string m = mesh;
  if (m == "coarse") o->mesh.elements_per_R0 = 10;
  else if (m == "fine") o->mesh.elements_per_R0 = 25;
  else {
    char* end = nullptr;
    const long n = std::strtol(mesh, &end, 10);
    PetscCheck(end && *end == '\0' && n >= 2 && n <= 200, comm, PETSC_ERR_USER_INPUT,
               "-mesh must be coarse, fine or a number of elements along R0 in [2, 200], got %s", mesh);
    o->mesh.elements_per_R0 = static_cast<int>(n);
  }
  PetscCheck(std::string(indenter) == "pyramid" || std::string(indenter) == "cone", comm, PETSC_ERR_USER_INPUT,
             "-indenter must be pyramid or cone, got %s", indenter);
  o->indenter = std::string(indenter) == "cone" ? IndentSceneOptions::Indenter::cone : IndentSceneOptions::Indenter::pyramid;
  PetscCheck(std::string(kin) == "finite" || std::string(kin) == "small", comm, PETSC_ERR_USER_INPUT,
             "-kinematics must be finite or small, got %s", kin);
  o->kinematics = std::string(kin) == "small" ? element::Kinematics::small : element::Kinematics::finite;
  o->partitioner = part;
  o->output_dir = dir;
  o->mesh.R0 = o->R0();
  PetscCall(guard(comm, [&] { o->validate(); }));
  PetscFunctionReturn(0);
}

mesh::CellMesh indent_mesh(const IndentSceneOptions& o) {
  IndentMeshOptions m = o.mesh;
  m.R0 = o.R0();
  m.axisymmetric = o.indenter == IndentSceneOptions::Indenter::cone;
  return indent_scene_mesh(m);
}

assembly::ProblemSpec indent_problem_spec(const IndentSceneOptions& o) {
  assembly::ProblemSpec spec;
  spec.materials = {model::NeoHookean{o.E, o.nu}};
  spec.kinematics = o.kinematics;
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

path::PathOptions indent_path_options(const IndentSceneOptions& o) {
  path::PathOptions p = o.path;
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
                o.gamma_L, o.gamma_W, o.E, o.nu, m.elements_per_R0, m.fine_extent, m.width, m.growth,
                static_cast<int>(m.grade_depth), o.gap, o.u_max, o.u_end, o.quadrature,
                o.kinematics == element::Kinematics::small ? "small" : "finite", o.cutoff, static_cast<int>(o.attraction),
                o.azimuth, o.path.following == path::PathOptions::Following::jump ? "jump" : "trace");
  // (The pyramid's name is the one earlier checkpoints carry.)
  return o.indenter == IndentSceneOptions::Indenter::cone ? std::string(line) + " indenter cone" : line;
}

}  // namespace cgc::scene
