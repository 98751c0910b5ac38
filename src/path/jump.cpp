#include "cgc/path/jump.hpp"

#include <petsctime.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace cgc::path {

namespace {
// Relaxation: one Newton iteration per pseudo-time step (linearly implicit Euler; more only where
// the line search keeps shortening them: pseudo_step), so the effort goes into moving rather
// than into solving each pseudo-time state exactly. tau grows by
// `grow` after a full step and is cut by `cut` where the step failed (restarted from its anchor)
// or the line search had to shorten it (kept): tau stays near the longest step the instability
// allows, which is short while a contact front zips in node by node and long while the state
// creeps past the limit point or settles. The relaxation is over once a step moves the surface
// by less than `settled_motion` times the whole relaxation so far and Newton without damping then
// converges to a stable state. It starts from the last state's tangent prediction at u (past
// the limit point along the soft mode, where the motion would otherwise creep out of it) and
// at a tau near the longest full step of the indent scene's first relaxations (their first
// shortened steps came at tau 180-2000; from 16 the first ten pseudo-steps were growing tau).
constexpr double tau_first = 512.0, tau_last = 1e8, settled_motion = 1e-2, grow = 1.5, cut = 0.5;
// stretch(): the longest stretch of a pseudo-step, and the least cosine between the step and the
// full one before it.
constexpr double max_stretch = 32.0, collinear = 0.9;
constexpr int max_pseudo_steps = 2000;
// pseudo_step(): the damped iterations a step shortened after a shortened step may take more,
// once tau has been halved four times below tau_first.
constexpr int extra_iterations = 2;
constexpr double extra_below = tau_first / 16;
}  // namespace

PetscErrorCode JumpStrategy::setup() {
  PetscFunctionBeginUser;
  PetscCall(Strategy::setup());
  for (OwnedVec* v : {&damping_, &anchor_, &relax_start_, &stretch_dir_, &stretch_trial_, &stretch_residual_,
                      &unstretched_, &last_stretch_, &previous_step_, &work_, &soft_rhs_, &soft_mode_, &crossed_})
    PetscCall(b_.duplicate(v));
  PetscFunctionReturn(0);
}

PetscErrorCode JumpStrategy::save(PathCheckpoint* cp) const {
  cp->jumps = jumps_;
  cp->tangent = tangent_known_;
  cp->softness = softness_, cp->softness_before = softness_before_;
  return 0;
}

PetscErrorCode JumpStrategy::restore(const PathCheckpoint& cp) {
  PetscFunctionBeginUser;
  jumps_ = cp.jumps;
  tangent_known_ = cp.tangent;
  softness_ = cp.softness, softness_before_ = cp.softness_before;
  PetscCall(relaxation_damping());
  PetscFunctionReturn(0);
}

// The tangent at the last state, or (unknown) the rigid motion.
PetscErrorCode JumpStrategy::minimum_direction(Vec dir) {
  PetscFunctionBeginUser;
  PetscCall(VecCopy(tangent_known_ ? T_.get() : b_.metric().rigid_motion(), dir));
  PetscFunctionReturn(0);
}

// The first state at u_start, from the system's initial guess; where Newton finds no stable
// state near it (strong adhesion), the guess relaxes: the experiment jumps at once. The first
// step is du_first, predicted by the rigid motion.
PetscErrorCode JumpStrategy::start(bool* ok) {
  Candidate c;
  PetscFunctionBeginUser;
  u_started_ = opt_.u_start;
  PetscCall(relaxation_damping());
  PetscCall(static_step(u_started_, static_cast<int>(b_.max_iterations()), &c, ok));
  if (!*ok) {
    PathPoint from;
    from.u = u_started_;
    assembly::Observation obs;
    PetscCall(b_.observe(Xpred_, &from.u, &obs));
    from.P = obs.P, from.a = obs.a;
    PetscCall(PetscPrintf(b_.layout().comm, "path: no stable equilibrium near the initial state at u = %g: it jumps\n",
                          u_started_));
    PetscCall(relax(u_started_, Xpred_, &c, ok));
    if (*ok) PetscCall(record_jump(from, c));
  }
  if (!*ok) {
    if (diagnosis_.empty())  // (else a stop signal ended the relaxation)
      diagnosis_ = "no stable equilibrium found at the starting displacement u = " + std::to_string(u_started_);
    PetscFunctionReturn(0);
  }
  PetscCall(accept(c, true));
  step_ = std::abs(opt_.du_first);
  tangent_known_ = false;
  PetscFunctionReturn(0);
}

// The next u: a step of step_ in the direction of travel, not beyond the turn or the end, and
// short of the limit point the states predict ahead (short_of_limit).
double JumpStrategy::next_u(const PathPoint& p) const {
  double u = p.u + (retracting_ ? -1.0 : 1.0) * short_of_limit(step_);
  if (!retracting_ && opt_.a_turn == 0) u = std::min(u, opt_.u_turn);
  if (retracting_) u = std::max(u, opt_.u_stop);
  return u;
}

// A step of at most `step` that ends half a jump_du short of the limit point the states predict
// ahead (limit_point_distance), so that the step after it, of jump_du, passes it: otherwise the
// step would be halved from beyond it, each failed static step costing two or three Newton
// iterations (the cone's whole gamma_W = 2.17 run: 2725 Newton iterations without it, 2562
// with it; bench/results/indent_jumps.md).
double JumpStrategy::short_of_limit(double step) const {
  return std::max(opt_.jump_du, std::min(step, limit_point_distance() - 0.5 * opt_.jump_du));
}

// The guess at u: along the tangent, else the last state moved rigidly with u.
PetscErrorCode JumpStrategy::predict(double u) {
  PetscFunctionBeginUser;
  PetscCall(VecWAXPY(Xpred_, u - path_.back().u, tangent_known_ ? T_.get() : b_.metric().rigid_motion(), Xk_));
  PetscCall(b_.layout().set_u(Xpred_, u));
  PetscFunctionReturn(0);
}

// A step can also pass a small limit point with Newton landing on the next stable branch by
// itself: the correction then exceeds the change predicted along the tangent, which it does not
// on a branch (it is of second order in the step; approaching a limit point at distance d in u
// it stays below step / 2d, under 1/2 as the step converged). The correction of the state from
// the prediction, and the prediction's change from the last state, in the metric.
PetscErrorCode JumpStrategy::measure_correction(double* correction, double* predicted) {
  PetscFunctionBeginUser;
  PetscCall(VecWAXPY(work_, -1.0, Xpred_, b_.state()));
  PetscCall(b_.metric().norm(work_, correction));
  PetscCall(VecWAXPY(work_, -1.0, Xk_, Xpred_));
  PetscCall(b_.metric().norm(work_, predicted));
  PetscFunctionReturn(0);
}

// One step from the last state: to a stable state at the next u (accepted, or landing on a
// target), shorter where it finds none or one it may have snapped to, or across a limit point
// by a jump; `stop` where no stable state is found after a limit point.
PetscErrorCode JumpStrategy::advance(Outcome* outcome) {
  const PathPoint p = path_.back();
  const double u = next_u(p), step = std::abs(u - p.u);
  const bool shortest = step <= opt_.jump_du * (1 + 1e-9);  // (u - p.u rounds)
  Candidate c;
  bool ok, snapped = false, suspect = false;
  PetscFunctionBeginUser;
  PetscCall(predict(u));
  PetscCall(static_step(u, opt_.max_iterations, &c, &ok));
  // Steps whose correction exceeds the prediction are repeated shorter; at jump_du a correction
  // three times the prediction is recorded as a jump. Corrections below a tenth of jump_du
  // (surface RMS, r0) are no jumps.
  if (ok && tangent_known_) {
    double correction, predicted;
    PetscCall(measure_correction(&correction, &predicted));
    suspect = correction > predicted && correction > 0.1 * opt_.jump_du;
    snapped = suspect && shortest && correction > 3 * predicted;
    if (suspect)
      PetscCall(PetscInfo(b_.snes(), "step to u %g: correction %g, predicted %g\n", u, correction, predicted));
  }
  *outcome = Outcome::retry;
  if ((!ok || suspect) && !shortest) {
    PetscCall(shorten(u, step));
    PetscFunctionReturn(0);
  }
  if (!ok) {  // no stable state within jump_du: u passed a limit point; from the prediction
    PetscCall(relax_past_limit(u, p, &c, &ok, &snapped));
    if (!ok) {
      *outcome = Outcome::stop;
      PetscFunctionReturn(0);
    }
  }
  if (!snapped) {
    PetscCall(accept_static(p, step, &c, outcome));
    PetscFunctionReturn(0);
  }
  PetscCall(record_jump(p, c));
  PetscCall(accept(c, true));
  step_ = std::abs(opt_.du_first);
  *outcome = Outcome::accepted;
  PetscFunctionReturn(0);
}

// Repeated shorter: half as long, or to just short of the limit point ahead if that is nearer,
// so that the next step from there, of jump_du, passes it.
PetscErrorCode JumpStrategy::shorten(double u, double step) {
  PetscFunctionBeginUser;
  step_ = short_of_limit(0.5 * step);
  PetscCall(PetscInfo(b_.snes(), "step to u %g failed; limit point predicted %g ahead; next step %g\n", u,
                      limit_point_distance(), step_));
  PetscFunctionReturn(0);
}

// Relaxes the prediction at u past the limit point after p. A relaxation that stays on the
// branch it left (Newton had stalled short of a limit point just ahead: the coarse 2.17 film
// once landed 2 % of P away, on the state the previous code reached by a static step) is no
// jump; the test is the snap's (advance). Close to a limit point the tangent grows like
// 1/lambda and its prediction at jump_du can lie far from any state: where the relaxation from
// it finds none, it starts again from the last state itself (slower out of the saddle, but from
// an equilibrium). In the two-body snap of tests/mpi/test_sphere_scene.cpp this rescued the
// first jump-in, whose relaxation from the prediction wandered off (moving 1.4 r0 at a tau
// falling to 1e-4).
PetscErrorCode JumpStrategy::relax_past_limit(double u, const PathPoint& p, Candidate* c, bool* ok, bool* snapped) {
  PetscFunctionBeginUser;
  PetscCall(relax(u, Xpred_, c, ok));
  if (!*ok && diagnosis_.empty()) {
    PetscCall(PetscInfo(b_.snes(), "relaxation at u %g from the prediction found no state: again from the last state\n", u));
    PetscCall(relax(u, Xk_, c, ok));
  }
  if (!*ok) {
    if (diagnosis_.empty())  // (else a stop signal ended the relaxation)
      diagnosis_ = "no stable state found at u = " + std::to_string(u) + " after the limit point at u = " +
                   std::to_string(p.u);
    PetscCall(VecCopy(Xk_, b_.state()));
    PetscFunctionReturn(0);
  }
  *snapped = true;
  if (tangent_known_) {
    double correction, predicted;
    PetscCall(measure_correction(&correction, &predicted));
    *snapped = correction > 3 * predicted;
    PetscCall(PetscInfo(b_.snes(), "relaxed at u %g: correction %g, predicted %g: %s\n", u, correction, predicted,
                        *snapped ? "a jump" : "the same branch"));
  }
  PetscFunctionReturn(0);
}

// Accepts the static step c from p (of length `step` in u), landing on a target it crossed by
// static steps shorter from p; retried shorter where the landing fails, down to jump_du, where
// the target is passed unrecorded: by a static step of jump_du, or, where none converges (c came
// from a relaxation past a limit point), with c itself.
PetscErrorCode JumpStrategy::accept_static(const PathPoint& p, double step, Candidate* c, Outcome* outcome) {
  const double dir = retracting_ ? -1.0 : 1.0;
  const bool least = step <= opt_.jump_du * (1 + 1e-9);  // (as advance's shortest: u - p.u rounds)
  bool landed = false;
  PetscFunctionBeginUser;
  const RecordTarget* target = crossed_target(*c);
  if (target) {
    auto shorter = [&](double s, Candidate* cs, bool* conv) -> PetscErrorCode {
      PetscFunctionBeginUser;
      PetscCall(predict(p.u + dir * s));
      PetscCall(static_step(p.u + dir * s, opt_.max_iterations, cs, conv));
      PetscFunctionReturn(0);
    };
    const Candidate crossing = *c;
    PetscCall(VecCopy(b_.state(), crossed_));
    PetscCall(land_on(*target, step, shorter, c, &landed));
    bool passed = false;
    if (!landed && least) PetscCall(pass_target(*target, step, shorter, c, &passed));
    if (!landed && !passed && least) {
      *c = crossing;
      PetscCall(VecCopy(crossed_, b_.state()));
      passed = true;
      PetscCall(PetscInfo(b_.snes(), "%s = %g: no static step of the least step lands or passes: the state that "
                          "crossed it kept, unrecorded\n", target->label.c_str(), target->value));
    }
    if (!landed && !passed) {
      step_ = std::max(0.5 * step, opt_.jump_du);
      *outcome = Outcome::retry;
      PetscFunctionReturn(0);
    }
  }
  PetscCall(accept(*c, true));
  PetscCall(record(landed ? target : nullptr));
  step_ = next_step(step, c->its, opt_.jump_du);
  *outcome = Outcome::accepted;
  PetscFunctionReturn(0);
}

// After an accepted state: the tangent dX/du there, the softening, a minimum of P behind it,
// the turn, the end.
PetscErrorCode JumpStrategy::after_state(bool* done) {
  PetscFunctionBeginUser;
  PetscCall(b_.tangent(T_, &tangent_known_));
  PetscCall(track_softening(tangent_known_));
  PetscCall(locate_minimum());
  *done = false;
  if (turn_reached(path_.back())) {
    retracting_ = true;
  } else if (retracting_ && path_.back().u <= opt_.u_stop) {
    completed_ = true;
    *done = true;
  }
  PetscFunctionReturn(0);
}

// A stable state at u from the guess in Xpred_, within max_its Newton iterations.
PetscErrorCode JumpStrategy::static_step(double u, int max_its, Candidate* c, bool* ok) {
  double t0, t1;
  PetscFunctionBeginUser;
  PetscCall(PetscLogStagePush(b_.stages().step));
  PetscCall(PetscTime(&t0));
  PetscCall(b_.limit_iterations(max_its));
  b_.give_up_stalled(true);
  PetscCall(b_.solve_at_u(u, Xpred_, &c->its, ok));
  b_.give_up_stalled(false);
  PetscCall(b_.limit_iterations(b_.max_iterations()));
  if (!*ok) {
    SNESConvergedReason reason;
    PetscCall(SNESGetConvergedReason(b_.snes(), &reason));
    PetscCall(PetscInfo(b_.snes(), "static step to u %g failed after %d its: %s\n", u, c->its,
                        SNESConvergedReasons[reason]));
  }
  if (*ok) {
    bool stable;
    PetscCall(b_.stable(&stable));
    if (!stable) PetscCall(PetscInfo(b_.snes(), "state at u %g rejected: unstable (det K < 0)\n", u));
    *ok = stable;
  }
  if (*ok) PetscCall(b_.observe(b_.state(), &c->u, &c->obs));
  PetscCall(PetscTime(&t1));
  c->seconds = t1 - t0;
  spent(c->its, c->seconds);
  PetscCall(PetscLogStagePop());
  PetscFunctionReturn(0);
}

// The damping of the relaxations: the stiffness diagonal at the system's initial guess at
// u_started_ (the bodies nearly apart) on the contact surface dofs, zero elsewhere: the
// instabilities are at the surface, and the bulk, undamped, follows it quasi-statically at
// every pseudo-time instead of slowing it down. Leaves the initial guess in Xpred_.
PetscErrorCode JumpStrategy::relaxation_damping() {
  PetscFunctionBeginUser;
  PetscCall(b_.initial_state(u_started_, Xpred_));
  PetscCall(b_.stiffness_diagonal(u_started_, Xpred_, damping_));
  PetscCall(VecAbs(damping_));
  PetscCall(b_.layout().set_u(damping_, 0.0));
  PetscCall(b_.metric().keep_on_surface(damping_));
  PetscFunctionReturn(0);
}

// Relaxes the state `from` at fixed u to a stable equilibrium (see the top of the file).
PetscErrorCode JumpStrategy::relax(double u, Vec from, Candidate* c, bool* ok) {
  double t0, t1;
  PetscFunctionBeginUser;
  PetscCall(PetscLogStagePush(b_.stages().relax));
  PetscCall(PetscTime(&t0));
  PetscCall(b_.control_displacement(u, from));
  PetscCall(VecCopy(b_.state(), relax_start_));
  double tau = tau_first;
  int total = 0;
  stretching_ = opt_.stretch_relaxations, stretched_ = false;
  last_pseudo_step_ = PseudoStep::full;
  bool after_full = false;  // (stretch)
  *ok = false;
  for (int k = 0; k < max_pseudo_steps && !*ok && tau > tau_first * 1e-8; ++k) {
    bool stop;
    PetscCall(stop_by_signal(&stop));
    if (stop) break;
    PseudoStep outcome;
    double moved, travelled;
    int its;
    PetscCall(pseudo_step(tau, &outcome, &its));
    total += its;
    double alpha = 1;
    if (outcome == PseudoStep::full) PetscCall(stretch(after_full, &alpha));
    after_full = outcome == PseudoStep::full;
    PetscCall(motion(&moved, &travelled));
    PetscCall(PetscInfo(b_.snes(), "relax at u %g: pseudo-step %d, tau %g, %s, stretched %g, moved %g of %g\n", u, k,
                        tau, name(outcome), alpha, moved, travelled));
    if (outcome == PseudoStep::solved) continue;
    if (outcome != PseudoStep::full) {
      tau *= cut;
      continue;
    }
    tau *= grow;
    if (moved > settled_motion * travelled && tau < tau_last) continue;
    int settle_its;
    PetscCall(settle(u, &settle_its, ok));
    total += settle_its;
  }
  PetscCall(b_.limit_iterations(b_.max_iterations()));
  c->its = total;
  if (*ok) PetscCall(b_.observe(b_.state(), &c->u, &c->obs));
  PetscCall(PetscTime(&t1));
  c->seconds = t1 - t0;
  spent(c->its, c->seconds);
  PetscCall(PetscLogStagePop());
  PetscFunctionReturn(0);
}

// One pseudo-time step of length tau from the state (its anchor): one damped Newton iteration.
// `full`: the line search took the whole Newton step; otherwise the step was shortened (kept)
// or it failed (the state back at the anchor). Only the surface is damped, so a shortened step
// can be the bulk's own nonlinearity, which a shorter tau does not ease: nearly incompressible
// bodies (nu = 0.4999) snapping together cut tau step after step to the floor while the
// surface hardly moved ("no stable state found"). So a step shortened right after another, at
// a tau already cut below extra_below, goes on iterating at the same tau (up to
// extra_iterations more); `solved` where it then takes a full step: tau is kept. Measured: the
// two-body sphere's jump-in at gamma_W = 1, nu = 0.4999, h = 2 r0 lands (bench/hard_cases.py's
// tiny set: 10 of 10 runs on 2 ranks); below tau_first itself instead, 4 of 7, and the cone's
// gamma_W = 2.17 run and the coarse 3D film took 2-6 % more Newton iterations, where now they
// take the same (docs/performance.md).
PetscErrorCode JumpStrategy::pseudo_step(double tau, PseudoStep* outcome, int* its) {
  PetscFunctionBeginUser;
  PetscCall(VecCopy(b_.state(), anchor_));
  b_.damp(1.0 / tau, damping_, anchor_);
  PetscCall(damped_iteration(outcome, its));
  const bool again = last_pseudo_step_ == PseudoStep::shortened && tau < extra_below;
  for (int k = 0; again && k < extra_iterations && *outcome == PseudoStep::shortened; ++k) {
    int more;
    PetscCall(damped_iteration(outcome, &more));
    *its += more;
    if (*outcome == PseudoStep::full) *outcome = PseudoStep::solved;
  }
  b_.damp(0, nullptr, nullptr);
  last_pseudo_step_ = *outcome;
  PetscFunctionReturn(0);
}

const char* JumpStrategy::name(PseudoStep outcome) {
  switch (outcome) {
    case PseudoStep::full: return "full";
    case PseudoStep::solved: return "solved";
    case PseudoStep::shortened: return "shortened";
    case PseudoStep::failed: return "failed";
  }
  return "?";
}

// One Newton iteration on the damped system as it stands.
PetscErrorCode JumpStrategy::damped_iteration(PseudoStep* outcome, int* its) {
  bool conv;
  SNESConvergedReason reason;
  PetscReal lambda;
  SNESLineSearch ls;
  PetscFunctionBeginUser;
  PetscCall(b_.limit_iterations(1));
  PetscCall(b_.solve(its, &conv));
  PetscCall(SNESGetConvergedReason(b_.snes(), &reason));
  PetscCall(SNESGetLineSearch(b_.snes(), &ls));
  PetscCall(SNESLineSearchGetLambda(ls, &lambda));
  if (!conv && reason != SNES_DIVERGED_MAX_IT) {
    PetscCall(VecCopy(anchor_, b_.state()));
    *outcome = PseudoStep::failed;
  } else {
    *outcome = lambda < 0.999 ? PseudoStep::shortened : PseudoStep::full;
  }
  PetscFunctionReturn(0);
}

// While the state creeps out of the saddle past the limit point along its soft mode, each damped
// step is far shorter than the way down: in the indent scene's relaxations the steps start at a
// few 1e-5 r0 and grow by a quarter per step, in one direction, for tens of steps. A full step d
// that follows a full step and is longer than it and within `collinear` of its direction is
// stretched: the state moves on to the farthest alpha of 2, 4, ... max_stretch up to which
// s(alpha) = d . R(anchor + alpha d) stays negative (R the residual, u held: for a conservative
// model the slope of the energy along d) and every element stays upright; a residual costs a
// twentieth of a Newton iteration on the refined film. The damped steps go on from there.
// (Stretching any full step took the two-body sphere's relaxation after a snap out of reach.)
PetscErrorCode JumpStrategy::stretch(bool after_full, double* alpha) {
  bool kept;
  PetscScalar along;
  PetscReal length, before;
  PetscFunctionBeginUser;
  *alpha = 1;
  if (!stretching_) PetscFunctionReturn(0);
  PetscCall(VecWAXPY(stretch_dir_, -1.0, anchor_, b_.state()));
  PetscCall(VecDot(stretch_dir_, previous_step_, &along));
  PetscCall(VecNorm(stretch_dir_, NORM_2, &length));
  PetscCall(VecNorm(previous_step_, NORM_2, &before));
  PetscCall(VecCopy(stretch_dir_, previous_step_));
  if (!after_full || !(length > before && along > collinear * length * before)) PetscFunctionReturn(0);
  PetscCall(farthest_downhill(alpha));
  if (*alpha == 1) PetscFunctionReturn(0);
  PetscCall(stretch_kept(&kept));
  if (!kept) {
    *alpha = 1;
    stretching_ = false;
    PetscFunctionReturn(0);
  }
  PetscCall(VecCopy(b_.state(), unstretched_));
  PetscCall(VecWAXPY(b_.state(), *alpha, stretch_dir_, anchor_));
  PetscCall(VecWAXPY(last_stretch_, -1.0, unstretched_, b_.state()));
  stretched_ = true;
  PetscFunctionReturn(0);
}

// The farthest alpha of 2, 4, ... max_stretch up to which d . R(anchor + alpha d) < 0 with every
// element upright (1: none), d in stretch_dir_.
PetscErrorCode JumpStrategy::farthest_downhill(double* alpha) {
  PetscFunctionBeginUser;
  *alpha = 1;
  for (double a = 2; a <= max_stretch; a *= 2) {
    bool defined;
    PetscScalar slope;
    PetscCall(VecWAXPY(stretch_trial_, a, stretch_dir_, anchor_));
    PetscCall(b_.residual(stretch_trial_, stretch_residual_, &defined));
    if (!defined) break;
    PetscCall(VecDot(stretch_dir_, stretch_residual_, &slope));
    if (!(slope < 0)) break;
    *alpha = a;
  }
  PetscFunctionReturn(0);
}

// The damped steps are no descent of an energy (past a limit point the stiffness is indefinite,
// and the contact tractions are not exactly a gradient either: docs/theory.md), so they need not
// follow a stretch: while any full step was stretched, on the springs' S-curve and in the cone's
// peel-off they led back, over a few steps, to where it began, and then the next stretch came
// again (with the condition on the step before, once in the two-body sphere's snap of
// tests/mpi/test_sphere_scene.cpp). The last stretch was kept where, when the next one is due,
// the state is still at least half of it ahead of where it began; where not, this relaxation
// goes on without stretches.
PetscErrorCode JumpStrategy::stretch_kept(bool* kept) {
  PetscScalar ahead, length2;
  PetscFunctionBeginUser;
  *kept = true;
  if (!stretched_) PetscFunctionReturn(0);
  PetscCall(VecWAXPY(work_, -1.0, unstretched_, b_.state()));
  PetscCall(VecDot(work_, last_stretch_, &ahead));
  PetscCall(VecDot(last_stretch_, last_stretch_, &length2));
  *kept = ahead >= 0.5 * length2;
  if (!*kept) PetscCall(PetscInfo(b_.snes(), "the damped steps took the stretch back: no more stretches in this relaxation\n"));
  PetscFunctionReturn(0);
}

// How far the last pseudo-step moved the state, and the whole relaxation so far, in the metric.
PetscErrorCode JumpStrategy::motion(double* moved, double* travelled) {
  PetscFunctionBeginUser;
  PetscCall(VecWAXPY(work_, -1.0, anchor_, b_.state()));
  PetscCall(b_.metric().norm(work_, moved));
  PetscCall(VecWAXPY(work_, -1.0, relax_start_, b_.state()));
  PetscCall(b_.metric().norm(work_, travelled));
  PetscFunctionReturn(0);
}

// The motion has nearly stopped: the equilibrium it approaches, without damping, at full
// tolerance and within max_iterations (it is close). Factored afresh, so that the landing's
// stability is that of its own stiffness (at the settled state Newton starts from) rather than
// assumed under a kept factorisation: one factorisation per jump, against the tens of
// pseudo-steps before it. The state stays where the relaxation was if it fails.
// A relaxation that creeps (nearly incompressible bodies snapping together) meets the motion
// test at step after step while still far from a state; Newton from there does not converge,
// so it gives up once stalled, as the static steps do (BorderedSystem::stalled): at gamma_W =
// 1, nu = 0.4999 the two-body sphere's jump-in tried 307 settles, each spending all 10
// iterations with the residual falling by 1e-6 per iteration.
PetscErrorCode JumpStrategy::settle(double u, int* its, bool* ok) {
  bool conv, stable = false;
  PetscFunctionBeginUser;
  PetscCall(b_.limit_iterations(opt_.max_iterations));
  PetscCall(VecCopy(b_.state(), anchor_));
  b_.refactor_next();
  b_.give_up_stalled(true);
  PetscCall(b_.solve(its, &conv));
  b_.give_up_stalled(false);
  if (conv) PetscCall(b_.stable(&stable));
  if (conv && stable) *ok = true;
  else PetscCall(VecCopy(anchor_, b_.state()));
  PetscCall(PetscInfo(b_.snes(), "relax at u %g: equilibrium %d (converged %d)\n", u, (int)*ok, (int)conv));
  PetscFunctionReturn(0);
}

PetscErrorCode JumpStrategy::record_jump(const PathPoint& from, const Candidate& to) {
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
  PetscCall(PetscInfo(b_.snes(), "jump at u %g: limit point predicted %g ahead, P there %g (last state %g)\n", j.u,
                      limit_point_distance(), j.P_limit, j.P_from));
  jumps_.push_back(j);
  landing_ = true;
  if (opt_.progress)
    PetscCall(PetscPrintf(b_.layout().comm, "%s at u %+.6f: P %+.6e -> %+.6e\n", to_string(j.kind), j.u, j.P_from,
                          j.P_to));
  PetscFunctionReturn(0);
}

// Approaching a limit point at u_f along a branch, the stiffness K (u held) becomes singular:
// its eigenvalue of least magnitude lambda ~ sqrt|u_f - u|, so lambda^2 falls linearly to 0 at
// u_f, and the last two states on one branch (and in one direction) extrapolate to it. lambda
// from one inverse iteration from the tangent t (itself K^-1 times the load of u): w = K^-1 t,
// one more solve on the state's factorisation, and lambda as w's Rayleigh quotient,
// w.K w / w.w = w.t / w.w. Near u_f the soft mode dominates w (it is amplified by 1/lambda^2)
// but not t (by 1/lambda only: the other modes' part of t stays), so |t| / |w| would fall like
// lambda^2 instead, and the extrapolation would put the limit point at about half its distance
// (docs/theory.md: the cone's teeth, 0.38-0.64 times it, against 0.58-1.38 with the quotient).
PetscErrorCode JumpStrategy::track_softening(bool smooth) {
  PetscFunctionBeginUser;
  const size_t n = path_.size();
  const bool same_branch = n >= 2 && !path_[n - 1].landed && path_[n - 1].retracting == path_[n - 2].retracting;
  softness_before_ = same_branch ? softness_ : 0;
  softness_ = 0;
  if (smooth) {
    bool solved;
    PetscScalar wt, ww;
    PetscCall(VecCopy(T_, soft_rhs_));
    PetscCall(b_.layout().set_u(soft_rhs_, 0.0));
    PetscCall(b_.apply_inverse(soft_rhs_, soft_mode_, &solved));
    PetscCall(VecDot(soft_mode_, soft_rhs_, &wt));
    PetscCall(VecDot(soft_mode_, soft_mode_, &ww));
    if (solved && ww > 0 && wt > 0) softness_ = (wt / ww) * (wt / ww);
  }
  PetscFunctionReturn(0);
}

// Distance in u from the last state to the limit point ahead that the softening predicts
// (infinite where lambda^2 does not fall). An estimate: a step to just short of it is repeated
// shorter where it fails.
double JumpStrategy::limit_point_distance() const {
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
double JumpStrategy::limit_point_force() const {
  const size_t n = path_.size();
  if (!(limit_point_distance() <= 2 * opt_.jump_du)) return std::numeric_limits<double>::quiet_NaN();
  const double l1 = std::sqrt(softness_before_), l2 = std::sqrt(softness_);
  return path_[n - 1].P - l2 * (path_[n - 2].P - path_[n - 1].P) / (l1 - l2);
}

}  // namespace cgc::path
