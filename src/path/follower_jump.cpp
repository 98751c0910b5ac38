// Following::jump: the path as a displacement-controlled experiment goes (include/cgc/path.hpp).
// Steps in u from stable state to stable state; where even a step of jump_du finds none, u has
// passed a limit point and the state relaxes at that u to the stable state that a damped motion
// from the last one reaches: pseudo-transient continuation, D (x - x_n) / tau + R(x) = 0, which
// follows the gradient flow of the energy downhill and ends on a minimum rather than on the
// saddle that Newton alone might find.
#include <petsctime.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "cgc/path/follower.hpp"

namespace cgc::path {

namespace {
// Relaxation: one Newton iteration per pseudo-time step (linearly implicit Euler), so the
// effort goes into moving rather than into solving each pseudo-time state exactly. tau grows by
// `grow` after a full step and is cut by `cut` where the step failed (restarted from its anchor)
// or the line search had to shorten it (kept): tau stays near the longest step the instability
// allows, which is short while a contact front zips in node by node and long while the state
// creeps past the limit point or settles. The relaxation is over once a step moves the surface
// by less than `settled` times the whole relaxation so far and Newton without damping then
// converges to a stable state. It starts from the last state's tangent prediction at u (past
// the limit point along the soft mode, where the motion would otherwise creep out of it) and
// at a tau near the longest full step of the indent scene's first relaxations (their first
// shortened steps came at tau 180-2000; from 16 the first ten pseudo-steps were growing tau).
constexpr double tau_first = 512.0, tau_last = 1e8, settled = 1e-2, grow = 1.5, cut = 0.5;
constexpr int max_pseudo_steps = 2000;
}  // namespace

// Stable under displacement control: the stiffness K positive definite, so det K > 0, which is
// the determinant of the bordered Jacobian (its constraint row is e_N). Known where the solve
// factored the Jacobian (MUMPS); elsewhere assumed, for a short step from a stable state.
PetscErrorCode PathFollower::stable_state(bool* stable) {
  KSP ksp;
  double sign;
  PetscFunctionBeginUser;
  PetscCall(SNESGetKSP(snes_, &ksp));
  PetscCall(determinant_sign(ksp, &sign));
  *stable = sign >= 0;
  PetscFunctionReturn(0);
}

// A stable state at u from the guess in Xpred_, within max_its Newton iterations.
PetscErrorCode PathFollower::static_step(double u, int max_its, Candidate* c, bool* ok) {
  double t0, t1;
  PetscFunctionBeginUser;
  PetscCall(PetscLogStagePush(stage_step_));
  PetscCall(PetscTime(&t0));
  PetscCall(SNESSetTolerances(snes_, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT, max_its, PETSC_DEFAULT));
  give_up_stalled_ = true;
  PetscCall(solve_at_u(u, Xpred_, &c->its, ok));
  give_up_stalled_ = false;
  PetscCall(SNESSetTolerances(snes_, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT, snes_max_its_, PETSC_DEFAULT));
  if (!*ok) {
    SNESConvergedReason reason;
    PetscCall(SNESGetConvergedReason(snes_, &reason));
    PetscCall(PetscInfo(snes_, "static step to u %g failed after %d its: %s\n", u, c->its, SNESConvergedReasons[reason]));
  }
  if (*ok) {
    bool stable;
    PetscCall(stable_state(&stable));
    if (!stable) PetscCall(PetscInfo(snes_, "state at u %g rejected: unstable (det K < 0)\n", u));
    *ok = stable;
  }
  if (*ok) PetscCall(observe_state(X_, &c->u, &c->obs));
  PetscCall(PetscTime(&t1));
  c->seconds = t1 - t0;
  PetscCall(PetscLogStagePop());
  PetscFunctionReturn(0);
}

// Zeroes d off the contact surface (where the metric weights W_ are 0).
PetscErrorCode PathFollower::keep_on_surface(Vec d) const {
  PetscScalar* v;
  const PetscScalar* w;
  PetscFunctionBeginUser;
  PetscCall(VecGetArray(d, &v));
  PetscCall(VecGetArrayRead(W_, &w));
  for (PetscInt i = 0; i < n_local_; ++i)
    if (PetscRealPart(w[i]) == 0) v[i] = 0;
  PetscCall(VecRestoreArrayRead(W_, &w));
  PetscCall(VecRestoreArray(d, &v));
  PetscFunctionReturn(0);
}

// One pseudo-time step of length tau from X_ (its anchor): one damped Newton iteration.
// `full`: the line search took the whole Newton step; otherwise the step was shortened (kept)
// or it failed (X_ back at the anchor).
PetscErrorCode PathFollower::pseudo_step(double tau, PseudoStep* outcome) {
  int its;
  bool conv;
  SNESConvergedReason reason;
  PetscReal lambda;
  SNESLineSearch ls;
  PetscFunctionBeginUser;
  PetscCall(VecCopy(X_, Xanchor_));
  damping_ = 1.0 / tau;
  PetscCall(SNESSetTolerances(snes_, PETSC_DEFAULT, snes_rtol_, PETSC_DEFAULT, 1, PETSC_DEFAULT));
  PetscCall(solve(X_, &its, &conv));
  damping_ = 0;
  PetscCall(SNESGetConvergedReason(snes_, &reason));
  PetscCall(SNESGetLineSearch(snes_, &ls));
  PetscCall(SNESLineSearchGetLambda(ls, &lambda));
  if (!conv && reason != SNES_DIVERGED_MAX_IT) {
    PetscCall(VecCopy(Xanchor_, X_));
    *outcome = PseudoStep::failed;
  } else {
    *outcome = lambda < 0.999 ? PseudoStep::shortened : PseudoStep::full;
  }
  PetscFunctionReturn(0);
}

// Relaxes the state `from` at fixed u to a stable equilibrium (see the top of the file).
PetscErrorCode PathFollower::relax(double u, Vec from, Candidate* c, bool* ok) {
  double t0, t1;
  Vec start;
  PetscFunctionBeginUser;
  PetscCall(PetscLogStagePush(stage_relax_));
  PetscCall(PetscTime(&t0));
  PetscCall(control_displacement(u, from));
  PetscCall(VecDuplicate(X_, &start));
  PetscCall(VecCopy(X_, start));
  double tau = tau_first;
  int total = 0;
  *ok = false;
  for (int k = 0; k < max_pseudo_steps && !*ok && tau > tau_first * 1e-8; ++k) {
    bool stop;
    PetscCall(stop_by_signal(&stop));
    if (stop) break;
    PseudoStep outcome;
    PetscCall(pseudo_step(tau, &outcome));
    ++total;
    double moved, travelled;
    PetscCall(VecWAXPY(Dw_, -1.0, Xanchor_, X_));
    PetscCall(weighted_norm(Dw_, &moved));
    PetscCall(VecWAXPY(Dw_, -1.0, start, X_));
    PetscCall(weighted_norm(Dw_, &travelled));
    PetscCall(PetscInfo(snes_, "relax at u %g: pseudo-step %d, tau %g, %s, moved %g of %g\n", u, k, tau,
                        outcome == PseudoStep::full ? "full" : outcome == PseudoStep::shortened ? "shortened" : "failed",
                        moved, travelled));
    if (outcome != PseudoStep::full) {
      tau *= cut;
      continue;
    }
    tau *= grow;
    if (moved > settled * travelled && tau < tau_last) continue;
    // The motion has nearly stopped: the equilibrium it approaches, without damping, at full
    // tolerance and within max_iterations (it is close).
    int its;
    bool conv, stable = false;
    PetscCall(SNESSetTolerances(snes_, PETSC_DEFAULT, snes_rtol_, PETSC_DEFAULT, opt_.max_iterations, PETSC_DEFAULT));
    PetscCall(VecCopy(X_, Xanchor_));
    // Factored afresh, so that the landing's stability is that of its own stiffness (at the
    // settled state Newton starts from) rather than assumed under a kept factorisation: one
    // factorisation per jump, against the tens of pseudo-steps before it.
    rebuild_ = true;
    PetscCall(solve(X_, &its, &conv));
    total += its;
    if (conv) PetscCall(stable_state(&stable));
    if (conv && stable) *ok = true;
    else PetscCall(VecCopy(Xanchor_, X_));
    PetscCall(PetscInfo(snes_, "relax at u %g: equilibrium %d (converged %d)\n", u, (int)*ok, (int)conv));
  }
  PetscCall(SNESSetTolerances(snes_, PETSC_DEFAULT, snes_rtol_, PETSC_DEFAULT, snes_max_its_, PETSC_DEFAULT));
  PetscCall(VecDestroy(&start));
  c->its = total;
  if (*ok) PetscCall(observe_state(X_, &c->u, &c->obs));
  PetscCall(PetscTime(&t1));
  c->seconds = t1 - t0;
  PetscCall(PetscLogStagePop());
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::record_jump(const PathPoint& from, const Candidate& to) {
  PetscFunctionBeginUser;
  Jump j;
  j.kind = retracting_ ? Jump::Kind::pull_off : Jump::Kind::jump_in;
  j.u = from.u;
  j.P_from = from.P;
  j.a_from = from.a;
  j.P_to = to.obs.P;
  j.a_to = to.obs.a;
  j.landed = true;
  j.P_limit = limit_point_force();  // (NaN at the start: no states before it)
  PetscCall(PetscInfo(snes_, "jump at u %g: limit point predicted %g ahead, P there %g (last state %g)\n", j.u,
                      limit_point_distance(), j.P_limit, j.P_from));
  jumps_.push_back(j);
  landing_ = true;
  if (opt_.progress)
    PetscCall(PetscPrintf(comm_, "%s at u %+.6f: P %+.6e -> %+.6e\n", to_string(j.kind), j.u, j.P_from, j.P_to));
  PetscFunctionReturn(0);
}

// Approaching a limit point at u_f along a branch, the stiffness K (u held) becomes singular:
// its eigenvalue of least magnitude lambda ~ sqrt|u_f - u|, so lambda^2 falls linearly to 0 at
// u_f, and the last two states on one branch (and in one direction) extrapolate to it. lambda
// from one inverse iteration from the tangent (itself K^-1 times the load of u, dominated by
// the soft mode near u_f): lambda ~ |T| / |K^-1 T|, one more solve on the state's factorisation.
PetscErrorCode PathFollower::track_softening(bool smooth) {
  PetscFunctionBeginUser;
  const size_t n = path_.size();
  const bool same_branch = n >= 2 && !path_[n - 1].landed && path_[n - 1].retracting == path_[n - 2].retracting;
  softness_before_ = same_branch ? softness_ : 0;
  softness_ = 0;
  if (smooth) {
    bool solved;
    PetscReal t, w;
    PetscCall(VecCopy(T_, D_));
    PetscCall(set_u(D_, 0.0));
    PetscCall(bordered_solve(D_, D2_, &solved));
    PetscCall(VecNorm(D_, NORM_2, &t));
    PetscCall(VecNorm(D2_, NORM_2, &w));
    if (solved && w > 0) softness_ = (t / w) * (t / w);
  }
  PetscFunctionReturn(0);
}

// Distance in u from the last state to the limit point ahead that the softening predicts
// (infinite where lambda^2 does not fall). An estimate: a step to just short of it is repeated
// shorter where it fails.
double PathFollower::limit_point_distance() const {
  const size_t n = path_.size();
  if (n < 2 || softness_ <= 0 || softness_before_ <= softness_) return std::numeric_limits<double>::infinity();
  return std::abs(path_[n - 1].u - path_[n - 2].u) * softness_ / (softness_before_ - softness_);
}

// P at the limit point ahead of the last state. Along the branch near a limit point both
// lambda and P change linearly with the arc length while u changes quadratically (its square
// root), so P is linear in lambda and the last two states extrapolate it to lambda = 0 to
// second order in their distance from the limit point; the last state's own P is off by the
// first. NaN where the limit point they predict is not within reach of the step that found
// no state (then the jump is not the limit point whose softening they measured).
double PathFollower::limit_point_force() const {
  const size_t n = path_.size();
  if (!(limit_point_distance() <= 2 * opt_.jump_du)) return std::numeric_limits<double>::quiet_NaN();
  const double l1 = std::sqrt(softness_before_), l2 = std::sqrt(softness_);
  return path_[n - 1].P - l2 * (path_[n - 2].P - path_[n - 1].P) / (l1 - l2);
}

// The damping of the relaxations: the stiffness diagonal at the system's initial guess at
// u_started_ (the bodies nearly apart) on the contact surface dofs, zero elsewhere: the
// instabilities are at the surface, and the bulk, undamped, follows it quasi-statically at
// every pseudo-time instead of slowing it down. Leaves the initial guess in Xpred_.
PetscErrorCode PathFollower::relaxation_damping() {
  PetscFunctionBeginUser;
  PetscCall(initial_state(u_started_, Xpred_));
  if (!J_) PetscCall(build_matrix(Xpred_));
  PetscCall(control_displacement(u_started_, Xpred_));
  PetscCall(jacobian(Xpred_, J_));
  PetscCall(MatGetDiagonal(J_, Dmp_));
  PetscCall(VecAbs(Dmp_));
  PetscCall(set_u(Dmp_, 0.0));
  PetscCall(keep_on_surface(Dmp_));
  PetscFunctionReturn(0);
}

// The first state at u_start, from the system's initial guess; where Newton finds no stable
// state near it (strong adhesion), the guess relaxes: the experiment jumps at once.
PetscErrorCode PathFollower::start_jumps(const PointCallback& on_point, bool* ok) {
  PetscFunctionBeginUser;
  u_started_ = opt_.u_start;
  PetscCall(relaxation_damping());
  Candidate c;
  PetscCall(static_step(u_started_, static_cast<int>(snes_max_its_), &c, ok));
  if (!*ok) {
    PathPoint from;
    from.u = u_started_;
    assembly::Observation obs;
    PetscCall(observe_state(Xpred_, &from.u, &obs));
    from.P = obs.P, from.a = obs.a;
    PetscCall(PetscPrintf(comm_, "path: no stable equilibrium near the initial state at u = %g: it jumps\n", u_started_));
    PetscCall(relax(u_started_, Xpred_, &c, ok));
    if (*ok) PetscCall(record_jump(from, c));
  }
  if (!*ok) {
    if (diagnosis_.empty())  // (else a stop signal ended the relaxation)
      diagnosis_ = "no stable equilibrium found at the starting displacement u = " + std::to_string(u_started_);
    PetscFunctionReturn(0);
  }
  PetscCall(accept(c, on_point));
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::run_jumps(const PointCallback& on_point, const StateCallback& on_state,
                                       const SettledCallback& on_settled) {
  PetscFunctionBeginUser;
  bool ok;
  if (!resumed_) {
    PetscCall(start_jumps(on_point, &ok));
    if (!ok) PetscFunctionReturn(0);
    recorded_.assign(opt_.record.size(), false);
    step_ = std::abs(opt_.du_first);
    tangent_known_ = false;
  }
  double& du = step_;
  bool& smooth = tangent_known_;  // T_ holds the tangent dX/du at the last state (false: unknown)
  // The guess at u: along the tangent, else the last state moved rigidly with u.
  auto predict = [&](double u) -> PetscErrorCode {
    PetscFunctionBeginUser;
    PetscCall(VecWAXPY(Xpred_, u - path_.back().u, smooth ? T_ : G_, Xk_));
    PetscCall(set_u(Xpred_, u));
    PetscFunctionReturn(0);
  };
  while (static_cast<int>(path_.size()) < opt_.max_steps) {
    bool stop;
    PetscCall(stop_by_signal(&stop));
    if (stop) break;
    const PathPoint p = path_.back();
    const double dir = retracting_ ? -1.0 : 1.0;
    double u = p.u + dir * du;
    if (!retracting_ && opt_.a_turn == 0) u = std::min(u, opt_.u_turn);
    if (retracting_) u = std::max(u, opt_.u_stop);
    const double step = std::abs(u - p.u);
    const bool shortest = step <= opt_.jump_du * (1 + 1e-9);  // (u - p.u rounds)
    Candidate c;
    PetscCall(predict(u));
    PetscCall(static_step(u, opt_.max_iterations, &c, &ok));
    // A step can also pass a small limit point with Newton landing on the next stable branch by
    // itself: the correction then exceeds the change predicted along the tangent, which it does
    // not on a branch (it is of second order in the step; approaching a limit point at distance
    // d in u it stays below step / 2d, under 1/2 as the step converged). Such steps are repeated
    // shorter; at jump_du a correction three times the prediction is recorded as a jump.
    // Corrections below a tenth of jump_du (surface RMS, r0) are no jumps.
    double correction = 0, predicted = 0;
    auto measure_correction = [&]() -> PetscErrorCode {
      PetscFunctionBeginUser;
      PetscCall(VecWAXPY(Dw_, -1.0, Xpred_, X_));
      PetscCall(weighted_norm(Dw_, &correction));
      PetscCall(VecWAXPY(Dw_, -1.0, Xk_, Xpred_));
      PetscCall(weighted_norm(Dw_, &predicted));
      PetscFunctionReturn(0);
    };
    bool snapped = false, suspect = false;
    if (ok && smooth) {
      PetscCall(measure_correction());
      suspect = correction > predicted && correction > 0.1 * opt_.jump_du;
      snapped = suspect && shortest && correction > 3 * predicted;
      if (suspect) PetscCall(PetscInfo(snes_, "step to u %g: correction %g, predicted %g\n", u, correction, predicted));
    }
    if ((!ok || suspect) && !shortest) {
      // Repeated shorter: half as long, or to just short of the limit point ahead if that is
      // nearer, so that the next step from there, of jump_du, passes it.
      const double ahead = limit_point_distance();
      du = std::max(opt_.jump_du, std::min(0.5 * step, ahead - 0.5 * opt_.jump_du));
      PetscCall(PetscInfo(snes_, "step to u %g failed; limit point predicted %g ahead; next step %g\n", u, ahead, du));
      continue;
    }
    if (!ok) {  // no stable state within jump_du: u passed a limit point; from the prediction
      PetscCall(relax(u, Xpred_, &c, &ok));
      if (!ok) {
        if (diagnosis_.empty())  // (else a stop signal ended the relaxation)
          diagnosis_ = "no stable state found at u = " + std::to_string(u) + " after the limit point at u = " +
                       std::to_string(p.u);
        PetscCall(VecCopy(Xk_, X_));
        break;
      }
      // A relaxation that stays on the branch it left (Newton had stalled short of a limit
      // point just ahead: the coarse 2.17 film once landed 2 % of P away, on the state the
      // previous code reached by a static step) is no jump; the test is the snap's.
      snapped = true;
      if (smooth) {
        PetscCall(measure_correction());
        snapped = correction > 3 * predicted;
        PetscCall(PetscInfo(snes_, "relaxed at u %g: correction %g, predicted %g: %s\n", u, correction, predicted,
                            snapped ? "a jump" : "the same branch"));
      }
    }
    if (snapped) {
      PetscCall(record_jump(p, c));
      PetscCall(accept(c, on_point));
      du = std::abs(opt_.du_first);
    } else {
      bool record = false;
      const RecordTarget* target = crossed_target(c);
      if (target) {
        auto shorter = [&](double s, Candidate* cs, bool* conv) -> PetscErrorCode {
          PetscFunctionBeginUser;
          PetscCall(predict(p.u + dir * s));
          PetscCall(static_step(p.u + dir * s, opt_.max_iterations, cs, conv));
          PetscFunctionReturn(0);
        };
        PetscCall(land_on(*target, step, shorter, &c, &record));
        if (!record) {
          du = std::max(0.5 * step, opt_.jump_du);
          continue;
        }
      }
      PetscCall(accept_recording(c, record ? target : nullptr, on_point, on_state));
      du = next_step(step, c.its, opt_.jump_du);
    }
    PetscCall(border_solve(T_, &smooth));  // dX/du at the new state
    PetscCall(track_softening(smooth));
    PetscCall(locate_minimum());
    if (turn_reached(path_.back())) {
      retracting_ = true;
    } else if (retracting_ && path_.back().u <= opt_.u_stop) {
      completed_ = true;
      break;
    }
    if (on_settled) PetscCall(on_settled());
  }
  if (!completed_ && diagnosis_.empty()) diagnosis_ = "max_steps reached";
  PetscFunctionReturn(0);
}

}  // namespace cgc::path
