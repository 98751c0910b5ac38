#pragma once
// The indent scene's results (lengths in R0, forces in E R0^2): curve.csv as the path grows (the
// states of the pieces before first, when resumed), fields.xmf/.h5 at the turn in the indenter's
// frame, minima.csv (the least forces located between states), summary.json (the force at the
// turn, the most attractive force before contact, the pull-off, the jumps, the cost).
#include <petscsys.h>

#include <string>

#include "cgc/assembly/problem.hpp"
#include "cgc/io/output.hpp"
#include "cgc/mesh/mesh_quality.hpp"
#include "cgc/path/follower.hpp"
#include "cgc/scene/checkpointed_run.hpp"
#include "cgc/scene/indent_scene.hpp"

namespace cgc::scene {

// summary.json's members from the path (its wall time `wall`), before the run's count and size.
io::Json indent_summary(MPI_Comm comm, const IndentSceneOptions& opt, const path::PathFollower& path, double wall);

class IndentReport {
public:
  IndentReport(MPI_Comm comm, const IndentSceneOptions& opt);
  // Creates the output directory and curve.csv with the states of `run`'s pieces before; prints
  // the mesh's size and quality.
  PetscErrorCode open(const CheckpointedRun& run);
  PetscErrorCode point(const path::PathPoint& p);
  // A recorded state: the fields at the turn (the target "u_max").
  PetscErrorCode state(assembly::Problem& problem, const path::RecordTarget& target, const path::PathPoint& p, Vec X);
  // minima.csv, summary.json and the closing line.
  PetscErrorCode finish(const assembly::Problem& problem, const path::PathFollower& path, const CheckpointedRun& run);

private:
  std::string row(const path::PathPoint& p) const;
  PetscErrorCode write_fields(assembly::Problem& problem, const path::PathPoint& p, Vec X);

  MPI_Comm comm_;
  const IndentSceneOptions& opt_;
  io::CsvFile curve_;
  mesh::MeshQuality quality_;  // of the scene's mesh (mesh_quality.hpp)
};

}  // namespace cgc::scene
