#include "cgc/path/trace.hpp"

#include <petsctime.h>

#include <algorithm>
#include <cmath>

namespace cgc::path {

PetscErrorCode TraceStrategy::setup() {
  PetscFunctionBeginUser;
  PetscCall(Strategy::setup());
  PetscCall(b_.duplicate(&Tc_));
  PetscCall(b_.duplicate(&secant_));
  PetscCall(b_.duplicate(&Xbefore_));
  PetscCall(predictor_.setup(Xk_));
  PetscFunctionReturn(0);
}

PetscErrorCode TraceStrategy::save(PathCheckpoint* cp) const {
  PetscFunctionBeginUser;
  cp->orientation = orientation_;
  cp->x_before.clear();
  cp->before = before_;
  if (before_) PetscCall(b_.layout().split(Xbefore_, &cp->x_before, &cp->u_before));
  PetscFunctionReturn(0);
}

// (After Strategy::resume has set the last state and its tangent.)
PetscErrorCode TraceStrategy::restore(const PathCheckpoint& cp) {
  PetscFunctionBeginUser;
  orientation_ = cp.orientation;
  before_ = cp.before && cp.x_before.size() == cp.x.size();
  if (before_) PetscCall(b_.layout().join(cp.x_before, cp.u_before, Xbefore_));
  PetscCall(bend());
  PetscFunctionReturn(0);
}

PetscErrorCode TraceStrategy::minimum_direction(Vec dir) {
  double t_u;
  PetscFunctionBeginUser;
  PetscCall(b_.layout().get_u(T_, &t_u));
  PetscCall(VecAXPBY(dir, 1.0 / t_u, 0.0, T_));  // (t_u != 0: u is monotone here)
  PetscFunctionReturn(0);
}

// One step of length step_ from the last accepted state: accepted (and recorded where it lands
// on a target), or to be repeated shorter, or the end of the run (the step fell below ds_min).
PetscErrorCode TraceStrategy::advance(Outcome* outcome) {
  double& ds = step_;
  Candidate c;
  bool ok;
  PetscFunctionBeginUser;
  *outcome = Outcome::retry;
  PetscCall(try_step(ds, &c, &ok));
  if (!ok) {
    failed_first_residual_ = {failed_first_residual_[1], c.first_residual};
    ds *= 0.5;
    if (ds < opt_.ds_min) {
      diagnosis_ = ds_min_diagnosis();
      PetscCall(VecCopy(Xk_, b_.state()));
      *outcome = Outcome::stop;
    }
    PetscFunctionReturn(0);
  }
  if (crosses_limit(c) && ds > opt_.limit_ds) {
    PetscCall(PetscInfo(b_.snes(), "step ds %g crosses a limit point: shortened\n", ds));
    if (opt_.monitor) PetscCall(PetscPrintf(b_.layout().comm, "  (crosses a limit point: shortened)\n"));
    ds = std::max(0.25 * ds, opt_.limit_ds);
    PetscFunctionReturn(0);
  }
  bool landed = false;
  const RecordTarget* target = crossed_target(c);
  if (target) {
    const Step step_of = [this](double s, Candidate* cs, bool* conv) { return try_step(s, cs, conv); };
    PetscCall(land_on(*target, ds, step_of, &c, &landed));
    bool passed = false;
    if (!landed && 0.5 * ds < opt_.ds_min) PetscCall(pass_target(*target, ds, step_of, &c, &passed));
    if (!landed && !passed) {  // no landing: retry from a shorter step
      PetscCall(PetscInfo(b_.snes(), "landing on %s failed from ds %g\n", target->label.c_str(), ds));
      ds *= 0.5;
      PetscFunctionReturn(0);
    }
  }
  PetscCall(accept_traced(c));
  failed_first_residual_ = {};
  PetscCall(record(landed ? target : nullptr));
  ds = next_step(ds, c.its, opt_.ds_min);
  PetscCall(locate_minimum());
  *outcome = Outcome::accepted;
  PetscFunctionReturn(0);
}

// After an accepted state: the turn at a_turn (or u_turn), the end at u_stop.
PetscErrorCode TraceStrategy::after_state(bool* done) {
  const PathPoint& p = path_.back();
  PetscFunctionBeginUser;
  *done = true;
  if (!retracting_ && retraces_approach()) {
    diagnosis_ = "the path turned back below its start (u = " + std::to_string(p.u) +
                 ") before reaching the turn: a limit point too sharp for the step control";
    PetscFunctionReturn(0);
  }
  if (turn_reached(p)) {
    retracting_ = true;
    PetscCall(VecScale(T_, -1.0));
    orientation_ = -orientation_;
  } else if (retracting_ && p.stable && p.u <= opt_.u_stop) {
    completed_ = true;
    PetscFunctionReturn(0);
  }
  *done = false;
  PetscFunctionReturn(0);
}

// Back across the start on the approach at the start's load: the corrector turned onto the
// part already traced (a tangent oriented the wrong way at a sharp limit point), to be stopped
// rather than retraced. Strong adhesion's unstable branch after the jump-in goes below the start
// too, on its way to the displacement-controlled pull-off, but crosses it at a load far from the
// start's: that path goes on. On a retrace the load at the crossing, interpolated linearly
// between the two states either side, is the approach's own to the interpolation error (a small
// part of the range of P traced so far); the branches differ by a large part of it.
bool TraceStrategy::retraces_approach() const {
  constexpr double same_load = 0.05;  // of the range of P traced so far
  const size_t n = path_.size();
  if (n < 3) return false;
  const PathPoint &a = path_[n - 2], &b = path_[n - 1];
  if (!(b.u < u_started_ && a.u >= u_started_)) return false;
  const double P_cross = a.P + (u_started_ - a.u) / (b.u - a.u) * (b.P - a.P);
  const double P_start = path_.front().P;
  double range = 0;
  for (const PathPoint& q : path_) range = std::max(range, std::abs(q.P - P_start));
  return std::abs(P_cross - P_start) <= same_load * range;
}

// Why the steps fell below ds_min. Along a smooth path the residual at the prediction shrinks
// like ds^2 (ds^3 with the quadratic predictor) as the step is halved; a residual that does not
// shrink (by less than shrink_least from one halving to the next) is not continuous in the
// state there, and no shorter step can converge.
std::string TraceStrategy::ds_min_diagnosis() const {
  constexpr double shrink_least = 1.5;
  std::string why = "step size fell below ds_min = " + std::to_string(opt_.ds_min) + " after u = " +
                    std::to_string(path_.back().u) + ": no converged state beyond it";
  const double longer = failed_first_residual_[0], shorter = failed_first_residual_[1];
  if (shorter > 0 && longer > 0 && longer < shrink_least * shorter)
    why += "; the residual at the prediction does not shrink with the step (" + std::to_string(longer) + " and " +
           std::to_string(shorter) + " at the two shortest): the residual is not continuous in the state there";
  return why;
}

// Two states at fixed u start the path; their secant is the first tangent, its length the first
// step. The first one backs off from u_start while no equilibrium is found there
// (start_backoff > 0).
PetscErrorCode TraceStrategy::start(bool* ok) {
  const MPI_Comm comm = b_.layout().comm;
  OwnedVec guess;
  PetscFunctionBeginUser;
  PetscCall(b_.duplicate(&guess));
  const int tries = opt_.start_backoff > 0 ? opt_.max_backoff + 1 : 1;
  *ok = false;
  for (int k = 0; k < tries && !*ok; ++k) {
    u_started_ = opt_.u_start - k * opt_.start_backoff;
    PetscCall(solve_from_guess(u_started_, guess, ok));
    if (!*ok && k + 1 < tries)
      PetscCall(PetscPrintf(comm, "path: no equilibrium at u = %g, starting further back\n", u_started_));
  }
  if (*ok && u_started_ != opt_.u_start)
    PetscCall(PetscPrintf(comm, "path: the state at u = %g jumps at once; the path starts at u = %g\n", opt_.u_start,
                          u_started_));
  if (!*ok) {
    diagnosis_ = "no equilibrium found at the starting displacement u = " + std::to_string(u_started_) +
                 " (start further apart: the sphere's -u_start, the indent's -gap)";
  } else {
    // The trace's second state: where it fails, the surfaces jump together within du_first of
    // the first one, which the trace cannot start on and the experiment's path can.
    PetscCall(solve_from_guess(u_started_ + opt_.du_first, guess, ok));
    if (!*ok)
      diagnosis_ = "no equilibrium found at u = " + std::to_string(u_started_ + opt_.du_first) +
                   ", one first step beyond the first state at u = " + std::to_string(u_started_) +
                   ": the surfaces jump together there (follow the experiment's path: -path jump)";
  }
  step_ = last_ds_;
  PetscFunctionReturn(0);
}

// A state at fixed u from the system's initial guess; accepted (and reported) if it converges.
PetscErrorCode TraceStrategy::solve_from_guess(double u, Vec guess, bool* ok) {
  Candidate c;
  double t0, t1;
  PetscFunctionBeginUser;
  PetscCall(b_.initial_state(u, guess));
  PetscCall(PetscTime(&t0));
  PetscCall(b_.solve_at_u(u, guess, &c.its, ok));
  PetscCall(PetscTime(&t1));
  c.seconds = t1 - t0;
  spent(c.its, c.seconds);
  if (!*ok) PetscFunctionReturn(0);
  PetscCall(b_.observe(b_.state(), &c.u, &c.obs));
  PetscCall(accept_traced(c));
  PetscFunctionReturn(0);
}

PetscErrorCode TraceStrategy::try_step(double ds, Candidate* c, bool* ok) {
  double t0, t1;
  const char* why = "accepted";
  PetscFunctionBeginUser;
  PetscCall(PetscLogStagePush(b_.stages().step));
  PetscCall(PetscTime(&t0));
  c->ds = ds;
  c->predictor_error = 0;
  PetscCall(parametrised_step(ds, c, &why, ok));
  if (*ok) PetscCall(b_.observe(b_.state(), &c->u, &c->obs));
  // The tangent at the end of the step must agree with the secant as the one at its start does
  // (parametrised_step): otherwise the path turned sharply near the end, and the secant would
  // not orient the new tangent. Steps already at limit_ds go through (orient_tangent copes).
  if (*ok && c->its > 0) {
    PetscCall(raw_tangent(c));
    if (c->tangent && std::abs(c->cos_secant) < opt_.turn_cos && ds > opt_.limit_ds) {
      PetscCall(PetscInfo(b_.snes(), "step ds %g rejected: the tangent at its end turns %g from it\n", ds,
                          c->cos_secant));
      why = "end turned";
      *ok = false;
    }
  }
  PetscCall(PetscTime(&t1));
  c->seconds = t1 - t0;
  spent(c->its, c->seconds);
  PetscCall(PetscLogStagePop());
  PetscCall(monitor_attempt(*c, why));
  PetscFunctionReturn(0);
}

// One step of length ds from the last accepted state Xk along T, with the fastest-changing
// entry of T held at its predicted value; why it was rejected, if it was, in *why.
PetscErrorCode TraceStrategy::parametrised_step(double ds, Candidate* c, const char** why, bool* ok) {
  double norm, along;
  PetscFunctionBeginUser;
  PetscCall(predictor_.predict(ds, Xk_, T_, Xpred_));
  PetscCall(b_.control_locally(T_, Xpred_));
  // A corrector that needs many iterations has usually left the branch it started on: it is
  // not let run past them.
  PetscCall(b_.limit_iterations(opt_.max_iterations));
  PetscCall(b_.full_steps(true));
  PetscCall(b_.corrector_tolerance(true));
  PetscCall(b_.solve(&c->its, ok));
  PetscCall(b_.corrector_tolerance(false));
  PetscCall(b_.full_steps(false));
  c->first_residual = b_.first_residual();
  PetscCall(b_.limit_iterations(b_.max_iterations()));
  if (!*ok || c->its > opt_.max_iterations) {
    PetscCall(PetscInfo(b_.snes(), "step ds %g failed: converged %d after %d iterations\n", ds, (int)*ok, c->its));
    *why = "diverged";
    *ok = false;
    PetscFunctionReturn(0);
  }
  PetscCall(VecWAXPY(secant_, -1.0, Xpred_, b_.state()));
  PetscCall(b_.metric().norm(secant_, &c->predictor_error));
  PetscCall(VecWAXPY(secant_, -1.0, Xk_, b_.state()));
  PetscCall(b_.metric().norm(secant_, &norm));
  PetscCall(b_.metric().dot(secant_, T_, &along));
  // along/norm is the cosine of the turn from the tangent at Xk: it goes to 1 with ds on a
  // smooth path, so a large turn means the step was too long for the path's curvature there
  // (a sharp limit point), and a corrector that fell onto another part of the path turns it
  // even further or lands far from the predictor.
  *ok = norm > 0 && along > opt_.turn_cos * norm && norm < 3 * ds;
  if (!*ok) {
    PetscCall(PetscInfo(b_.snes(), "step ds %g rejected: length %g, along the tangent %g\n", ds, norm, along));
    *why = "turned";
  }
  PetscFunctionReturn(0);
}

// -path_monitor: a line per step tried, how it ended.
PetscErrorCode TraceStrategy::monitor_attempt(const Candidate& c, const char* why) const {
  PetscFunctionBeginUser;
  if (opt_.monitor)
    PetscCall(PetscPrintf(b_.layout().comm, "  try ds %.4e  its %2d  predictor error %.3e  u %+.6f  %s\n", c.ds, c.its,
                          c.predictor_error, c.u, why));
  PetscFunctionReturn(0);
}

// The tangent of the path at the converged state, unoriented, into Tc_ (the border solve),
// scaled to unit length in the metric. Also the sign of det A when this step factored A, and
// the cosine of t with the secant from the last accepted state. False in c->tangent if the
// solve fails.
PetscErrorCode TraceStrategy::raw_tangent(Candidate* c) {
  bool solved;
  double norm = 0, along, secant_norm;
  Metric& metric = b_.metric();
  PetscFunctionBeginUser;
  c->tangent = false;
  PetscCall(b_.tangent(Tc_, &solved));
  if (solved) PetscCall(metric.norm(Tc_, &norm));
  if (!(solved && norm > 0)) PetscFunctionReturn(0);
  PetscCall(VecScale(Tc_, 1.0 / norm));
  PetscCall(b_.determinant_sign(&c->det_sign));
  PetscCall(VecWAXPY(secant_, -1.0, Xk_, b_.state()));
  PetscCall(metric.norm(secant_, &secant_norm));
  PetscCall(metric.dot(Tc_, secant_, &along));
  c->cos_secant = secant_norm > 0 ? along / secant_norm : 0.0;
  c->tangent = secant_norm > 0;
  PetscFunctionReturn(0);
}

// Orients the candidate's tangent Tc_ into T_ (which holds the unit secant): like the secant,
// which steps ending at a tangent that turns from it (rejected in try_step) make reliable,
// except in a step already at limit_ds with the tangent nearly perpendicular to the secant. Then
// by the determinant: det[J; t^T] = det(A) |t|^2 (matrix determinant lemma), and the sign of
// det[J; t^T] is constant along the path between bifurcation points, so the sign of t follows
// sign(det A) (MUMPS reports it). Without it, the way the last controlled entry was driven.
PetscErrorCode TraceStrategy::orient_tangent(const Candidate& c) {
  double sign;
  PetscFunctionBeginUser;
  if (std::abs(c.cos_secant) > 0.2) {
    sign = c.cos_secant < 0 ? -1.0 : 1.0;
  } else if (c.det_sign != 0 && orientation_ != 0) {
    sign = orientation_ * c.det_sign;
  } else {
    double t_j, secant_j;
    PetscCall(b_.metric().deformation_entry(Tc_, b_.control(), &t_j));
    PetscCall(b_.metric().deformation_entry(T_, b_.control(), &secant_j));
    sign = t_j * secant_j < 0 ? -1.0 : 1.0;
  }
  orientation_ = c.det_sign * sign;
  PetscCall(VecAXPBY(T_, sign, 0.0, Tc_));
  PetscFunctionReturn(0);
}

// Accepts c, and turns the secant from the last state into the new tangent, oriented.
// Under displacement control a branch is stable where u moves in the direction of travel;
// stability changes at every limit point of u.
PetscErrorCode TraceStrategy::accept_traced(const Candidate& c) {
  PetscFunctionBeginUser;
  const bool stable = path_.empty() || (retracting_ ? c.u < path_.back().u : c.u > path_.back().u);
  if (!path_.empty()) {
    double norm;
    PetscCall(VecWAXPY(T_, -1.0, Xk_, b_.state()));
    PetscCall(b_.metric().norm(T_, &norm));
    PetscCall(VecScale(T_, 1.0 / norm));
    last_ds_ = norm;
    Candidate t = c;
    if (c.its > 0 && !c.tangent) PetscCall(raw_tangent(&t));  // states not reached by try_step
    if (t.tangent) PetscCall(orient_tangent(t));
    PetscCall(VecCopy(Xk_, Xbefore_));
    before_ = true;
  }
  PetscCall(accept(c, stable));
  PetscCall(bend());
  PetscFunctionReturn(0);
}

// The prediction from the new state (Xk_, T_) and the one before it.
PetscErrorCode TraceStrategy::bend() {
  const auto kind = opt_.prediction == PathOptions::Prediction::quadratic ? Predictor::Kind::quadratic
                                                                          : Predictor::Kind::tangent;
  PetscFunctionBeginUser;
  PetscCall(predictor_.bend(kind, opt_.turn_cos, b_.metric(), Xk_, T_, before_ ? Xbefore_.get() : nullptr));
  PetscFunctionReturn(0);
}

// Whether accepting c would leave the stable part for an unstable one (a limit point of u).
bool TraceStrategy::crosses_limit(const Candidate& c) const {
  if (path_.size() < 2) return false;
  const PathPoint& p = path_.back();
  const bool stable = retracting_ ? c.u < p.u : c.u > p.u;
  return stable != p.stable;
}

}  // namespace cgc::path
