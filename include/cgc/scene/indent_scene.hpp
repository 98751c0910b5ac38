#pragma once
// The indent scene (MODEL.md §4): a rigid Vickers pyramid pressed into a Neo-Hookean film bonded
// to a rigid substrate, quarter model with symmetry planes. Reduced units: r0 = 1, E = 1.
// `-indenter cone`: the pyramid's equal-area cone on a round film, axisymmetric: a 2D stand-in,
// hundreds of times cheaper per element size, for mesh studies the 3D model cannot afford.
// In the assembled problem the pyramid stays put and the substrate rises by u: the same relative
// motion as the indenter's travel u (displacements differ by the rigid translation u e_z).
#include <petscsys.h>

#include <string>

#include "cgc/element/q1p0.hpp"
#include "cgc/scene/scene_mesh.hpp"
#include "cgc/scene/scene_options.hpp"
#include "cgc/path/follower.hpp"
#include "cgc/mesh/plex.hpp"
#include "cgc/assembly/problem.hpp"

namespace cgc::scene {

struct IndentSceneOptions {
  enum class Indenter { pyramid, cone };
  Indenter indenter = Indenter::pyramid;
  ModelNumbers numbers{25.0, 1000.0};  // gamma_L = R0 / r0 (R0 the film thickness), gamma_W = E / w0
                                       // (reference cases 1000, 10, 2.17)
  ElasticBody film{1.0, 0.499};  // -E, -nu
  IndentMeshOptions mesh;    // R0 set from gamma_L; elements_per_R0 from -mesh, width from -segment,
                             // far_side from -far_side
  double gap = 0.06;         // initial gap between tip and film, in R0
  double u_max = 0.5;        // indenter travel at the turn, in R0
  double u_end = -0.2;       // unloading ends here (the indenter pulled off), in R0
  int quadrature = 8;
  int order = 1;             // 1: Q1P0; 2: Q2P1 (the cone: mesh/elevate.hpp's 9-node rings)
  element::Kinematics kinematics = element::Kinematics::finite;
  assembly::Densities densities = assembly::Densities::current;
  double cutoff = 1e300;
  double azimuth = 0.0;      // pyramid rotation about its axis, degrees
  PetscBool attraction = PETSC_TRUE;  // PETSC_FALSE: adhesion switched off (repulsive wall only)
  mesh::Partitioner partitioner = mesh::Partitioner::metis;
  std::string output_dir = "results/indent";
  PetscBool resume = PETSC_FALSE;   // go on from output_dir/checkpoint.bin (cgc/checkpoint.hpp)
  double checkpoint_interval = 60;  // seconds between checkpoints (0: after every state)
  double memory_limit = 0;          // GB a mesh may be estimated to need (0: the machine's memory)
  // 3D: a factorisation costs about 50 triangular solves (docs/performance.md), so it is kept
  // while GMRES needs at most 10 iterations more than right after it (the cone's 2D film is read
  // with 0: read_indent_options). The least forces (before
  // contact, on unloading) are located to 1e-3 r0 in u: on the coarse gamma_W = 1000 film that
  // gives P to 2e-6 of its value located to 1e-5 r0, in the same 9 solves per minimum.
  // The path control of issue 19 (docs/performance.md): Newton converged at the residual's
  // roundoff floor (on the cone at 60 el/R0, gamma_W = 2.17, -path jump, 3310 Newton iterations
  // against 5544, the same pull-off to 2e-7, and no spurious jump where a Newton stalled at
  // roundoff was taken for a limit point) and the quadratic predictor (the coarse cone at
  // gamma_W = 1000: 399 Newton iterations against 451, the same states). The trace's correctors
  // converge at a residual of 1e-5 E r0^2 (the coarse film at gamma_W = 1000: 324 Newton
  // iterations against 387, P(0.5 R0) equal to 10 digits, the pull-off to 2e-8).
  path::PathOptions path = [] {
    path::PathOptions p;
    p.reuse_its = 10;
    p.minimum_du = 1e-3;
    p.residual_floor = true;
    p.corrector_atol = 1e-5;
    p.prediction = path::PathOptions::Prediction::quadratic;
    p.following = path::PathOptions::Following::automatic;  // (scene_options.hpp)
    return p;
  }();

  void validate() const;
  double R0() const { return numbers.gamma_L; }
  double w0() const { return film.E / numbers.gamma_W; }
};

PetscErrorCode read_indent_options(MPI_Comm comm, IndentSceneOptions* opt);
// The memory a run of `opt` is estimated to need (all ranks), from its dofs; and the machine's.
double estimated_memory_gb(const IndentSceneOptions& opt);
double machine_memory_gb();
mesh::CellMesh indent_mesh(const IndentSceneOptions& opt);
assembly::ProblemSpec indent_problem_spec(const IndentSceneOptions& opt);
// Collective: the mesh and the problem spec as a distributed problem.
PetscErrorCode make_indent_problem(MPI_Comm comm, const IndentSceneOptions& opt, std::unique_ptr<assembly::Problem>* problem);
path::PathOptions indent_path_options(const IndentSceneOptions& opt);
// The states indent_path_options records (their RecordTarget::id).
enum IndentRecord : int { indent_record_u_max, indent_record_contact_onset };
// The options that define the problem and its path (not how it is solved), in one line: what a
// checkpoint must agree with to be resumed.
std::string indent_scene_name(const IndentSceneOptions& opt);

}  // namespace cgc::scene
