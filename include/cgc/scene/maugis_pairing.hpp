#pragma once
// The sphere scene's states paired with Maugis' (sphere_path_options), as apps/sphere and
// apps/halfspace report them: per target Maugis' state and his part of the S-curve, the state
// paired with it or why there is none, and beside it the state at Maugis' approach u on the
// same branch (docs/validation.md, "Pairing states with Maugis"). Lengths in R0, forces in
// E R0^2.
#include <petscsys.h>

#include <optional>
#include <string>
#include <vector>

#include "cgc/io/output.hpp"
#include "cgc/model/maugis.hpp"
#include "cgc/path/parts.hpp"

namespace cgc::scene {

struct PairingUnits {
  double R;    // R0, in r0
  double F;    // E R0^2
  double gap;  // the law's equilibrium gap: u = delta - gap is Maugis' approach as CGC's u
};

// The target at Maugis' approach u of its state instead (Maugis' contact radius a_maugis), on
// its branch: u grows along each branch, so the branch alone places the state.
path::RecordTarget at_maugis_u(const path::RecordTarget& target, const model::maugis::Model& model, double a_maugis,
                               double gap);

// Why no approach state of `path` meets the target: the branch never reached, or the range of
// the target's quantity on its part.
std::string unpaired_reason(const std::vector<path::PathPoint>& path, const path::RecordTarget& target,
                            const PairingUnits& units);

// A state found for a target, with its part of the path.
struct PairedState {
  path::PathPoint at;
  path::Part part;
};

// One entry of summary.json "states": how the target is paired, the paired state (or "paired":
// "no: <reason>"), Maugis' state and part, and "at_maugis_u" (or why there is none). `path`:
// the approach states (to say why).
io::Json pairing_json(const path::RecordTarget& target, const model::maugis::Model& model, double a_maugis,
                      const std::optional<PairedState>& paired, const std::optional<PairedState>& at_u,
                      const std::vector<path::PathPoint>& path, const PairingUnits& units);

// Prints "<app>: state <label> not paired: <reason>" for each target without a state
// (collective; paired[k]: whether targets[k] has one).
PetscErrorCode print_unpaired(MPI_Comm comm, const char* app, const std::vector<path::RecordTarget>& targets,
                              const std::vector<bool>& paired, const std::vector<path::PathPoint>& path,
                              const PairingUnits& units);

}  // namespace cgc::scene
