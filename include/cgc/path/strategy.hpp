#pragma once
// What the two ways of following a path (cgc/path/trace.hpp, cgc/path/jump.hpp) share: the
// states accepted so far and the callbacks that receive them, landing on the states to record,
// locating the minima of P between states, the turn and the end of the path, a stop signal,
// and the checkpoint of all that.
#include <petscvec.h>

#include <functional>
#include <string>
#include <vector>

#include "cgc/core/owned.hpp"
#include "cgc/path/bordered.hpp"
#include "cgc/path/options.hpp"
#include "cgc/path/record.hpp"

namespace cgc::path {

struct PathCallbacks {
  std::function<PetscErrorCode(const PathPoint&)> on_point;  // every accepted state
  std::function<PetscErrorCode(const RecordTarget&, const PathPoint&, Vec x)> on_state;  // recorded ones
  std::function<PetscErrorCode()> on_settled;  // ready for the next step (may be empty)
};

// A converged state not yet accepted.
struct Candidate {
  double u = 0;
  assembly::Observation obs;
  int its = 0;
  double seconds = 0;
  bool tangent = false;    // trace: the tangent at the state is known, unoriented, with:
  double cos_secant = 0;   // its cosine with the secant from the last accepted state
  double det_sign = 0;     // the sign of the bordered determinant (0: unknown)
  double ds = 0;               // trace: the step's length ...
  double predictor_error = 0;  // ... and the distance of its prediction from the state (metric)
  double first_residual = 0;   // the corrector's residual norm at the prediction
};

class Strategy {
public:
  Strategy(BorderedSystem& bordered, const PathOptions& options) : b_(bordered), opt_(options) {}
  virtual ~Strategy() = default;
  Strategy(const Strategy&) = delete;
  Strategy& operator=(const Strategy&) = delete;

  virtual PetscErrorCode setup();  // after the bordered system's
  // Follows the path from its start, or from where resume() put it.
  PetscErrorCode run(const PathCallbacks& callbacks);
  PetscErrorCode checkpoint(PathCheckpoint* cp) const;
  PetscErrorCode resume(const PathCheckpoint& cp);
  virtual std::vector<Jump> jumps() const = 0;

  const std::vector<PathPoint>& path() const { return path_; }
  const std::vector<PathPoint>& minima() const { return minima_; }
  bool completed() const { return completed_; }
  const std::string& diagnosis() const { return diagnosis_; }
  double u_started() const { return u_started_; }

protected:
  enum class Outcome { accepted, retry, stop };
  // The first states of a fresh run, and the first step; false in *ok where none is found.
  virtual PetscErrorCode start(bool* ok) = 0;
  // One step from the last accepted state: a new state accepted, the step to be repeated
  // (shorter), or the end of the run.
  virtual PetscErrorCode advance(Outcome* outcome) = 0;
  // After an accepted state: true in *done where the path ends there.
  virtual PetscErrorCode after_state(bool* done) = 0;
  // The strategy's own part of a checkpoint.
  virtual PetscErrorCode save(PathCheckpoint* cp) const = 0;
  virtual PetscErrorCode restore(const PathCheckpoint& cp) = 0;
  // dX/du at the last state, to move the guesses of the solves that locate a minimum.
  virtual PetscErrorCode minimum_direction(Vec dir) = 0;

  // Records the bordered system's state (c) as the next point of the path; `stable` as the
  // strategy judges it. The point's Newton iterations and seconds are all spent() since the
  // point before it: c's own solve and every try rejected on the way (shorter retries, the
  // steps a landing repeats, the static step before a relaxation).
  PetscErrorCode accept(const Candidate& c, bool stable);
  // Every solve that may give a state (each try, accepted or not) is charged here once.
  void spent(int its, double seconds) { spent_its_ += its, spent_seconds_ += seconds; }
  // Hands the last accepted state to on_state if it landed on `target` (else nothing).
  PetscErrorCode record(const RecordTarget* target);
  const RecordTarget* crossed_target(const Candidate& c) const;
  // A step of length s from the last accepted state, to the candidate c.
  using Step = std::function<PetscErrorCode(double s, Candidate* c, bool* ok)>;
  PetscErrorCode land_on(const RecordTarget& target, double s1, const Step& step, Candidate* c, bool* ok);
  PetscErrorCode land_exactly_at_u(double u, Candidate* c, bool* ok);
  // A step already at its least length s crosses `target` but no shorter one lands on it: its
  // quantity jumps over the value there (the contact radius, as the surface snaps node by
  // node). The whole step is taken again (c) and the target passed unrecorded, rather than
  // repeated forever.
  PetscErrorCode pass_target(const RecordTarget& target, double s, const Step& step, Candidate* c, bool* ok);
  PetscErrorCode locate_minimum();
  double next_step(double step, int its, double shortest) const;
  bool turn_reached(const PathPoint& p) const;
  PetscErrorCode stop_by_signal(bool* stop);  // sets the diagnosis (cgc/core/interrupt.hpp)

  BorderedSystem& b_;
  const PathOptions& opt_;
  PathCallbacks cb_;
  OwnedVec Xk_, T_;  // the last accepted state and the tangent there
  OwnedVec Xpred_;   // the prediction of the next state
  std::vector<PathPoint> path_;
  std::vector<bool> recorded_;  // per record target
  std::vector<PathPoint> minima_;
  bool retracting_ = false;
  bool completed_ = false;
  bool landing_ = false;  // the next accepted state is where the last jump landed
  bool resumed_ = false;  // run() goes on from a checkpoint (resume)
  double u_started_ = 0;
  double step_ = 0;       // the next step: ds (trace) or du (jump)
  std::string diagnosis_;

private:
  long spent_its_ = 0;       // spent() since the last accepted state
  double spent_seconds_ = 0;
  PetscErrorCode describe_targets() const;
  PetscErrorCode solve_near_minimum(double u, double u_near, Vec dir, Vec near, Candidate* e, bool* ok);
};

}  // namespace cgc::path
