#pragma once
// The Maugis-Dugdale oracle's results in its output directory: maugis.csv (the curve over all
// branches, Maugis' reduced quantities beside the dimensional ones and the CGC approach
// u = delta - equilibrium gap; columns "_over_R" scaled by R and E1 R^2), pressure.csv (the
// pressure profiles at -a_list), summary.json (the model's parameters and scales, pull-offs,
// jump-in and contact edge, at the fitted lambda and at the one the law implies), and a
// printed summary.
#include <petscsys.h>

#include "cgc/scene/maugis_scene.hpp"

namespace cgc::scene {

// Collective; creates the output directory.
PetscErrorCode write_maugis_report(MPI_Comm comm, const MaugisScene& scene);

}  // namespace cgc::scene
