#pragma once
// The sphere scene (MODEL.md §3) as a set of options and the objects built from them: mesh,
// assembly spec, Maugis-Dugdale reference and path. Reduced units: r0 = 1, E of the sphere = 1.
#include <petscsys.h>

#include <string>
#include <vector>

#include "cgc/element/q1p0.hpp"
#include "cgc/model/maugis.hpp"
#include "cgc/scene/scene_mesh.hpp"
#include "cgc/scene/scene_options.hpp"
#include "cgc/path/follower.hpp"
#include "cgc/path/parts.hpp"
#include "cgc/mesh/plex.hpp"
#include "cgc/assembly/problem.hpp"

namespace cgc::scene {

struct SphereSceneOptions {
  ModelNumbers numbers{52.5, 11.55};  // gamma_L = R0 / r0 (R0 the sphere radius), gamma_W = E / w0
  // MODEL.md §3: both bodies the film's rubber (nu = 0.499); nu = 0 is a studied variant.
  ElasticBody sphere{1.0, 0.499};  // -E1, -nu1
  ElasticBody block{1.0, 0.499};   // -E2, -nu2 (or the rigid flat's equivalent, see rigid_flat)
  // The reduced model: a rigid flat instead of the block, with the sphere's modulus set so that
  // E* (linear theory) is the same as the two deformable bodies'.
  bool rigid_flat = false;
  SphereMeshOptions mesh;    // R is set from gamma_L
  // 1: Q1P0 quadrilaterals; 2: Q2P1 rings (the same mesh's cells, raised to 9 nodes with the
  // sphere's surface curved: mesh/elevate.hpp), with the rigid flat only.
  int order = 1;
  int quadrature = element::default_contact_gauss;
  element::Kinematics kinematics = element::Kinematics::finite;
  assembly::Formulation formulation = assembly::Formulation::SF;
  assembly::Densities densities = assembly::Densities::current;
  // Two bodies at finite strain: along the normal field, continuous where the closest point's
  // residual jumps (docs/theory.md); -projection closest for the projection before it.
  element::NeighbourProjection projection = element::NeighbourProjection::normal_field;
  int body_quadrature = element::default_body_gauss;  // BF: Gauss points per direction in a cell
  double cutoff = 1e300;     // law cut-off, in r0 (1e300: none; BF: 20 unless given)
  double lambda = 1.3;       // Maugis parameter of the comparison
  std::vector<double> record_a = {0.050, 0.186, 0.329, 0.420};  // Maugis contact radii, in R0
  double u_start = -5.0;     // first approach (bodies apart, before the jump-in), in r0
  mesh::Partitioner partitioner = mesh::Partitioner::metis;
  std::string output_dir = "results/sphere";
  // The path control of issue 19 (bench/results/path_control.md), as data/sphere.yaml has it:
  // Newton converged at the residual's roundoff floor, the quadratic predictor, and the trace's
  // correctors at 1e-5 E r0^2 (the located pull-off as at 1e-8 to 1e-8).
  path::PathOptions path = [] {
    path::PathOptions p;
    p.residual_floor = true;
    p.corrector_atol = 1e-5;
    p.prediction = path::PathOptions::Prediction::quadratic;
    p.following = path::PathOptions::Following::automatic;  // (scene_options.hpp)
    return p;
  }();

  void validate() const;     // throws std::invalid_argument naming the option and its range
  double R() const { return numbers.gamma_L; }
  double w0() const { return sphere.E / numbers.gamma_W; }
  double sphere_modulus() const;  // E1, or the equivalent one with a rigid flat
};

// Reads every option from the PETSc options database (defaults shown by -help).
PetscErrorCode read_sphere_options(MPI_Comm comm, SphereSceneOptions* opt);

mesh::CellMesh sphere_mesh(const SphereSceneOptions& opt);
assembly::ProblemSpec sphere_problem_spec(const SphereSceneOptions& opt);
// Collective: the mesh and the problem spec as a distributed problem.
PetscErrorCode make_sphere_problem(MPI_Comm comm, const SphereSceneOptions& opt, std::unique_ptr<assembly::Problem>* problem);
// The Maugis-Dugdale model of the scene: R, E* of the two bodies, dgamma of the law, lambda.
model::maugis::Model sphere_maugis(const SphereSceneOptions& opt);
// Maugis' part of his S-curve at contact radius a, named as the traced path's parts are
// (cgc/path/parts.hpp): the branch by the limit points of his approach delta(a) (the jump-in,
// its maximum, and the displacement-controlled pull-off, its minimum; where delta(a) has none,
// one branch: any), the side by his least load (the load-controlled pull-off).
path::Part maugis_part(const model::maugis::Model& model, double a);
// Path options: record states where the CGC contact radius equals Maugis' r_s at record_a, on
// Maugis' branch (where his pressure is tensile throughout, r_s = 0: where P equals his load,
// on his branch and side of the least load), turn after the last one, end apart again.
path::PathOptions sphere_path_options(const SphereSceneOptions& opt, const model::maugis::Model& model);

}  // namespace cgc::scene
