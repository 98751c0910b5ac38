#include "cgc/scene/checkpointed_run.hpp"

#include <petsctime.h>

namespace cgc::scene {

CheckpointedRun::CheckpointedRun(const assembly::Problem& problem, const std::string& output_dir,
                                 const std::string& scene, double interval, PetscLogDouble started)
    : problem_(problem), dir_(output_dir), file_(output_dir + "/checkpoint.bin"), interval_(interval),
      started_(started), saved_at_(started) {
  before_.scene = scene;
  before_.runs = 0;
}

PetscErrorCode CheckpointedRun::resume(path::PathFollower& path) {
  PetscFunctionBeginUser;
  PetscCall(path::read_checkpoint(file_, before_.scene, problem_, &before_));
  PetscCheck(!before_.path.completed, problem_.comm(), PETSC_ERR_USER_INPUT,
             "-resume: the run in %s has completed; nothing to go on with", dir_.c_str());
  PetscCall(path.resume(before_.path));
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointedRun::settled(const path::PathFollower& path) {
  PetscLogDouble now;
  PetscFunctionBeginUser;
  PetscCall(PetscTime(&now));
  if (now - saved_at_ >= interval_) PetscCall(save(path));
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointedRun::save(const path::PathFollower& path) {
  path::SavedRun now;
  PetscFunctionBeginUser;
  now.scene = before_.scene;
  PetscCall(PetscTime(&saved_at_));
  now.wall_seconds = before_.wall_seconds + (saved_at_ - started_);
  now.runs = runs();
  PetscCall(path.checkpoint(&now.path));
  PetscCall(path::write_checkpoint(file_, problem_, now));
  PetscFunctionReturn(0);
}

PetscErrorCode CheckpointedRun::seconds(double* this_piece, double* whole_run) const {
  PetscLogDouble now;
  PetscFunctionBeginUser;
  PetscCall(PetscTime(&now));
  *this_piece = now - started_;
  *whole_run = before_.wall_seconds + *this_piece;
  PetscFunctionReturn(0);
}

}  // namespace cgc::scene
