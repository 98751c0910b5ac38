#pragma once
// The half-space oracle's results in its output directory, in the sphere scene's units (lengths
// in R0, forces in E R0^2, E = E1): curve.csv (the states in order along the path: u, P, the
// contact radius a and the branch, as the sphere scene's curve.csv), pressure.csv (the traction
// and gap at the recorded states beside Maugis' pressure), summary.json (the pull-offs under
// load and displacement control, the jump-in, P at a = 0.42 R0, the states paired with Maugis'
// as the sphere scene pairs them, or why not (cgc/scene/maugis_pairing.hpp), beside Maugis at
// -lambda and at the law's implied lambda; the Tabor parameter; the truncation of the
// attraction; the cost) and a printed summary (with a line per state not paired).
#include <petscsys.h>

#include "cgc/scene/halfspace_scene.hpp"

namespace cgc::scene {

// Collective; creates the output directory.
PetscErrorCode write_halfspace_report(MPI_Comm comm, const HalfSpaceScene& scene, const HalfSpaceResults& results);

}  // namespace cgc::scene
