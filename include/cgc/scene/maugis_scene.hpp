#pragma once
// The Maugis-Dugdale oracle of the sphere scene (MODEL.md §3) on its own: the scene's law and
// bodies as options, and the Maugis model at the fitted lambda beside the one the law implies
// (sigma0 = the law's maximum tension). Lengths in the unit of r0, stresses in that of E1.
#include <petscsys.h>

#include <string>
#include <vector>

#include "cgc/model/law.hpp"
#include "cgc/model/maugis.hpp"
#include "cgc/scene/scene_options.hpp"

namespace cgc::scene {

struct MaugisSceneOptions {
  double r0 = 1.0;                      // equilibrium spacing of the law (the length unit)
  ModelNumbers numbers{52.5, 11.55};    // gamma_L = R/r0 (sets R), gamma_W = E1/w0
  double R = 52.5;                      // effective radius R1 R2/(R1+R2): -R, or gamma_L r0
  ElasticBody body1, body2;             // -E1, -nu1 (the stress unit: finite), -E2 (inf: rigid), -nu2
  double lambda = 1.3;                  // Maugis parameter used
  double A_max = 3.0;                   // curve extent in Maugis' A (extended to cover a_list)
  std::vector<double> a_list = {0.050, 0.186, 0.329, 0.420};  // contact radii a/R of the pressure profiles
  PetscInt n_samples = 400;             // samples of the curve
  PetscInt n_r = 300;                   // radii per pressure profile
  std::string output_dir = "results/maugis";

  void validate() const;                // throws std::invalid_argument naming the option and its range
};

// Reads every option from the PETSc options database (defaults shown by -help).
PetscErrorCode read_maugis_options(MPI_Comm comm, MaugisSceneOptions* opt);

struct MaugisScene {
  MaugisSceneOptions opt;
  model::InteractionLaw law;
  model::maugis::Model model;    // at opt.lambda
  model::maugis::Model implied;  // sigma0 = the law's maximum tension
};
MaugisScene maugis_scene(const MaugisSceneOptions& opt);

}  // namespace cgc::scene
