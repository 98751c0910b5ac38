#pragma once
// A run that may be one piece of a longer one (cgc/path/checkpoint.hpp): with -resume it goes on
// from checkpoint.bin in its output directory, it saves the path follower's state there every
// interval seconds and when it ends, and it counts the wall time and the pieces of the whole run.
#include <petscsys.h>

#include <string>

#include "cgc/assembly/problem.hpp"
#include "cgc/path/checkpoint.hpp"
#include "cgc/path/follower.hpp"

namespace cgc::scene {

class CheckpointedRun {
public:
  // `scene`: the options that define the problem (what a checkpoint must agree with, e.g.
  // indent_scene_name); `started`: PetscTime at the start of this piece.
  CheckpointedRun(const assembly::Problem& problem, const std::string& output_dir, const std::string& scene,
                  double interval, PetscLogDouble started);
  // The follower, set up, goes on from the checkpoint; refused if that run has completed.
  PetscErrorCode resume(path::PathFollower& path);
  bool resumed() const { return before_.runs > 0; }
  // The pieces before this one (none: runs 0): their states, wall time and count.
  const path::SavedRun& before() const { return before_; }
  // After each accepted state (PathFollower::run's on_settled): saves once `interval` has passed
  // since the last save.
  PetscErrorCode settled(const path::PathFollower& path);
  PetscErrorCode save(const path::PathFollower& path);
  // Wall seconds up to now of this piece and of the whole run.
  PetscErrorCode seconds(double* this_piece, double* whole_run) const;
  long runs() const { return before_.runs + 1; }

private:
  const assembly::Problem& problem_;
  std::string dir_, file_;
  double interval_;
  PetscLogDouble started_, saved_at_;
  path::SavedRun before_;
};

}  // namespace cgc::scene
