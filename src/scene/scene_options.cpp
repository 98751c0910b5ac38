#include "cgc/scene/scene_options.hpp"

#include <cmath>

#include "cgc/core/options.hpp"

namespace cgc::scene {

void ModelNumbers::validate() const {
  need(gamma_L > 0 && std::isfinite(gamma_L), "-gamma_l (R0/r0) must be > 0", gamma_L);
  need(gamma_W > 0 && std::isfinite(gamma_W), "-gamma_w (E/w0) must be > 0", gamma_W);
}

PetscErrorCode read_model_numbers(PetscOptionItems* PetscOptionsObject, const char* size_help, ModelNumbers* n,
                                  PetscBool* size_set) {
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsReal("-gamma_l", size_help, "", n->gamma_L, &n->gamma_L, size_set));
  PetscCall(PetscOptionsReal("-gamma_w", "adhesion strength E/w0, > 0 (sphere 11.55; indent 1000, 10, 2.17)", "",
                             n->gamma_W, &n->gamma_W, nullptr));
  PetscFunctionReturn(0);
}

path::PathOptions chosen_path(const path::PathOptions& p, double gamma_W) {
  using F = path::PathOptions::Following;
  path::PathOptions chosen = p;
  if (p.following == F::automatic) chosen.following = gamma_W < trace_least_gamma_W ? F::jump : F::trace;
  return chosen;
}

const char* following_name(path::PathOptions::Following f) {
  using F = path::PathOptions::Following;
  return f == F::jump ? "jump" : f == F::trace ? "trace" : "auto";
}

PetscErrorCode say_chosen_following(MPI_Comm comm, const path::PathOptions& p, double gamma_W) {
  using F = path::PathOptions::Following;
  PetscFunctionBeginUser;
  if (p.following == F::automatic && chosen_path(p, gamma_W).following == F::jump)
    PetscCall(PetscPrintf(comm,
                          "path: followed as the experiment (jump): gamma_W = %g is below %.1f, where the traced path "
                          "snaps node by node (-path trace traces it)\n",
                          gamma_W, trace_least_gamma_W));
  PetscFunctionReturn(0);
}

void ElasticBody::validate(const std::string& suffix, bool may_be_rigid) const {
  if (may_be_rigid) need(E > 0, "-E" + suffix + " must be > 0 (inf: rigid)", E);
  else need(E > 0 && std::isfinite(E), "-E" + suffix + " must be > 0 and finite", E);
  need(nu > -1 && nu < 0.5, "-nu" + suffix + " must be in (-1, 0.5)", nu);
}

PetscErrorCode read_elastic_body(PetscOptionItems* PetscOptionsObject, const std::string& suffix, const char* body,
                                 ElasticBody* b) {
  const std::string E = "-E" + suffix, nu = "-nu" + suffix;
  const std::string E_help = std::string(body) + " Young's modulus, > 0", nu_help = std::string(body) + " Poisson ratio, (-1, 0.5)";
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsReal(E.c_str(), E_help.c_str(), "", b->E, &b->E, nullptr));
  PetscCall(PetscOptionsReal(nu.c_str(), nu_help.c_str(), "", b->nu, &b->nu, nullptr));
  PetscFunctionReturn(0);
}

PetscErrorCode read_kinematics(PetscOptionItems* PetscOptionsObject, element::Kinematics* k) {
  PetscFunctionBeginUser;
  PetscCall(read_choice<element::Kinematics>(PetscOptionsObject, "-kinematics", "finite (Neo-Hookean) or small (linear)",
                                             {{"finite", element::Kinematics::finite}, {"small", element::Kinematics::small}}, k));
  PetscFunctionReturn(0);
}

PetscErrorCode read_densities(PetscOptionItems* PetscOptionsObject, assembly::Densities* d) {
  PetscFunctionBeginUser;
  PetscCall(read_choice<assembly::Densities>(
      PetscOptionsObject, "-densities",
      "molecular densities in the contact term: current (beta_0/J, MODEL.md 1) or reference (J = 1); small kinematics: reference",
      {{"current", assembly::Densities::current}, {"reference", assembly::Densities::reference}}, d));
  PetscFunctionReturn(0);
}

PetscErrorCode read_partitioner(PetscOptionItems* PetscOptionsObject, mesh::Partitioner* p) {
  PetscFunctionBeginUser;
  PetscCall(read_choice<mesh::Partitioner>(PetscOptionsObject, "-partitioner", "how the mesh is cut across ranks",
                                           {{"metis", mesh::Partitioner::metis},
                                            {"ptscotch", mesh::Partitioner::ptscotch},
                                            {"simple", mesh::Partitioner::simple}},
                                           p));
  PetscFunctionReturn(0);
}

PetscErrorCode read_output_dir(PetscOptionItems* PetscOptionsObject, std::string* dir) {
  char path[PETSC_MAX_PATH_LEN];
  PetscFunctionBeginUser;
  PetscCall(PetscStrncpy(path, dir->c_str(), sizeof path));
  PetscCall(PetscOptionsString("-output_dir", "directory of the results (created)", "", path, path, sizeof path, nullptr));
  *dir = path;
  PetscFunctionReturn(0);
}

}  // namespace cgc::scene
