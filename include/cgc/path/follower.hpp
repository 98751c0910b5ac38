#pragma once
// Path following for displacement-controlled contact (MODEL.md §3-4): the prescribed
// displacement u becomes an unknown of a bordered system that SNES solves, [R(x,u); c(x,u)] = 0
// (cgc/path/bordered.hpp). c is either u - u_target (plain displacement control) or, to pass
// limit points of u, a local parametrisation (Rheinboldt): the entry j of X = [x; u] that
// changes fastest along the path's tangent t (from the factored bordered Jacobian) holds its
// predicted value, c = X_j - (X_k + ds t)_j. Near a limit point of u some surface displacement
// takes over from u, so S-shaped P(u) curves are traced with their unstable parts.
// Candidates for j and the step length ds use a diagonal metric on the deformation
// (cgc/path/metric.hpp).
// Stability along the traced path (under displacement control) changes at each limit point of
// u; the physical quasi-static path then jumps at those points to the stable branch at the
// same u. docs/theory.md gives the reasons.
// The follower chooses between two ways to follow the path: Following::trace, the whole path
// (cgc/path/trace.hpp), and Following::jump, as the displacement-controlled experiment goes:
// stable states only, and at a limit point the state relaxes at fixed u to the stable state a
// damped motion reaches, reported as a jump (cgc/path/jump.hpp).
#include <petscvec.h>

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "cgc/assembly/system.hpp"
#include "cgc/path/options.hpp"
#include "cgc/path/record.hpp"

namespace cgc::path {

class BorderedSystem;
class Strategy;

class PathFollower {
public:
  using PointCallback = std::function<PetscErrorCode(const PathPoint&)>;
  using StateCallback = std::function<PetscErrorCode(const RecordTarget&, const PathPoint&, Vec x)>;
  using SettledCallback = std::function<PetscErrorCode()>;

  PathFollower(assembly::EquilibriumSystem& system, const PathOptions& options);  // throws on bad options
  ~PathFollower();
  PathFollower(const PathFollower&) = delete;
  PathFollower& operator=(const PathFollower&) = delete;

  PetscErrorCode setup();
  // Follows the path; every accepted state goes to on_point, recorded states to on_state.
  // Returns normally (with completed() false and a diagnosis) when the step falls below
  // ds_min, max_steps is reached or a stop signal came (cgc/core/interrupt.hpp); the last
  // converged state stays in state(). on_settled, if given, is called after each accepted
  // state once the follower is ready for the next step: where checkpoint() can be taken.
  PetscErrorCode run(const PointCallback& on_point, const StateCallback& on_state,
                     const SettledCallback& on_settled = nullptr);
  // The follower's state at its last accepted state: in on_settled, or after run() returned.
  PetscErrorCode checkpoint(PathCheckpoint* cp) const;
  // After setup(): the next run() goes on from cp (of the same system and options, on any
  // number of ranks) instead of starting at u_start. max_steps counts cp's states too.
  PetscErrorCode resume(const PathCheckpoint& cp);
  const std::vector<PathPoint>& path() const;
  // The local minima of P located between states (PathOptions::minimum_du), in path order;
  // each one's step is that of the state it refines, its newton_its and seconds what locating
  // it took.
  const std::vector<PathPoint>& minima() const;
  bool completed() const;
  const std::string& diagnosis() const;
  double u_started() const;  // u_start, or where the back-off found a state
  // The jumps of the experiment: found along the traced path (find_jumps), or as they happened
  // (Following::jump; a jump at u_start means no equilibrium near the initial guess there).
  std::vector<Jump> jumps() const;
  Vec state() const;  // the last converged [x; u]

private:
  PathOptions opt_;
  std::unique_ptr<BorderedSystem> bordered_;
  std::unique_ptr<Strategy> strategy_;
};

}  // namespace cgc::path
