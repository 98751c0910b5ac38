#pragma once
// A long run saved so that it can go on later, on any number of ranks: the path follower's
// state (PathCheckpoint) with the last state's free dofs, each keyed by the reference position
// of its node and its component (Problem::dof_positions), so that another partition of the
// same mesh finds its own. `scene` names the problem the state belongs to (the options that
// define it): a checkpoint is read only into the same scene and mesh. One binary file, written
// collectively (MPI-IO: each rank its own dofs' records) beside the last one and renamed over it
// by rank 0 (cgc/core/replace_file.hpp), so that a run killed at any moment leaves the previous
// checkpoint or this one; read by every rank in blocks, each taking its own dofs. No rank holds
// more than its own dofs and a block.
#include <petscsys.h>

#include <string>

#include "cgc/assembly/problem.hpp"
#include "cgc/path/record.hpp"

namespace cgc::path {

struct SavedRun {
  std::string scene;
  double wall_seconds = 0;  // of all the runs that made it
  long runs = 1;            // how many: the first and each resumption
  PathCheckpoint path;
};

// Collective.
PetscErrorCode write_checkpoint(const std::string& file, const assembly::Problem& problem, const SavedRun& run);

// Collective. Fails with a message naming the file when it is missing, not a checkpoint, of
// another scene than `scene`, or of another mesh than problem's.
PetscErrorCode read_checkpoint(const std::string& file, const std::string& scene, const assembly::Problem& problem,
                               SavedRun* run);

}  // namespace cgc::path
