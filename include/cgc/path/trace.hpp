#pragma once
// Following::trace: the whole path, its unstable parts too (cgc/path/follower.hpp). Each step
// predicts along the tangent and corrects under a local parametrisation (Rheinboldt): the entry
// of the state that changes fastest along the tangent is held at its predicted value, so that
// limit points of u are passed. The tangent is oriented like the secant of the step (steps
// whose end tangent turns from the secant are repeated shorter), and by the sign of the
// bordered determinant where even a shortest step cannot tell; steps across a limit point are
// repeated shorter down to limit_ds, which locates the jumps (find_jumps).
#include <array>
#include <string>

#include "cgc/path/predictor.hpp"
#include "cgc/path/strategy.hpp"

namespace cgc::path {

class TraceStrategy : public Strategy {
public:
  using Strategy::Strategy;
  PetscErrorCode setup() override;
  std::vector<Jump> jumps() const override { return find_jumps(path_); }

private:
  PetscErrorCode start(bool* ok) override;
  PetscErrorCode advance(Outcome* outcome) override;
  PetscErrorCode after_state(bool* done) override;
  PetscErrorCode save(PathCheckpoint* cp) const override;
  PetscErrorCode restore(const PathCheckpoint& cp) override;
  PetscErrorCode minimum_direction(Vec dir) override;
  PetscErrorCode solve_from_guess(double u, Vec guess, bool* ok);
  PetscErrorCode try_step(double ds, Candidate* c, bool* ok);
  PetscErrorCode parametrised_step(double ds, Candidate* c, const char** why, bool* ok);
  PetscErrorCode monitor_attempt(const Candidate& c, const char* why) const;
  PetscErrorCode raw_tangent(Candidate* c);
  PetscErrorCode orient_tangent(const Candidate& c);
  PetscErrorCode accept_traced(const Candidate& c);
  PetscErrorCode bend();
  bool crosses_limit(const Candidate& c) const;
  bool retraces_approach() const;
  std::string ds_min_diagnosis() const;

  OwnedVec Tc_;      // the tangent at the candidate state (raw_tangent)
  OwnedVec secant_;  // from the last accepted state to the candidate
  OwnedVec Xbefore_;      // the accepted state before the last one ...
  bool before_ = false;   // ... if there is one
  Predictor predictor_;   // from the last state, its tangent and the state before
  double orientation_ = 0;  // sign of det[J; t^T] along the path (0: not known yet)
  double last_ds_ = 0;      // weighted length of the last accepted step
  // The first residuals of the last two failed steps (the shorter last): how the residual at
  // the prediction shrinks with the step (ds_min_diagnosis).
  std::array<double, 2> failed_first_residual_{};
};

}  // namespace cgc::path
