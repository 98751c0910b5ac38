#include "cgc/path/strategy.hpp"

#include <petsctime.h>

#include <algorithm>
#include <cmath>

#include "cgc/core/interrupt.hpp"
#include "cgc/path/minimum.hpp"
#include "cgc/path/parts.hpp"

namespace cgc::path {

namespace {
// The candidate as the next approach state after p: stable where u grows.
PathPoint next_point(const PathPoint& p, const Candidate& c, bool landing) {
  PathPoint q;
  q.u = c.u, q.P = c.obs.P, q.a = c.obs.a;
  q.stable = c.u > p.u;
  q.landed = landing;
  return q;
}
}  // namespace

PetscErrorCode Strategy::setup() {
  PetscFunctionBeginUser;
  for (OwnedVec* v : {&Xk_, &T_, &Xpred_}) PetscCall(b_.duplicate(v));
  PetscFunctionReturn(0);
}

PetscErrorCode Strategy::run(const PathCallbacks& callbacks) {
  PetscFunctionBeginUser;
  cb_ = callbacks;
  if (!resumed_) {
    bool ok;
    PetscCall(start(&ok));
    if (!ok) PetscFunctionReturn(0);
    recorded_.assign(opt_.record.size(), false);
  }
  PetscCall(describe_targets());
  while (static_cast<int>(path_.size()) < opt_.max_steps) {
    bool stop, done;
    PetscCall(stop_by_signal(&stop));
    if (stop) break;
    Outcome outcome;
    PetscCall(advance(&outcome));
    if (outcome == Outcome::retry) continue;
    if (outcome == Outcome::stop) break;
    PetscCall(after_state(&done));
    if (done) break;
    // Each state's solves start from a fresh factorisation, as a run resumed from its checkpoint
    // does: the Newton steps are solved inexactly on a kept one (bordered.cpp), and a state
    // must not depend on when the run was last stopped.
    b_.refactor_next();
    if (cb_.on_settled) PetscCall(cb_.on_settled());
  }
  if (!completed_ && diagnosis_.empty()) diagnosis_ = "max_steps reached";
  PetscFunctionReturn(0);
}

PetscErrorCode Strategy::describe_targets() const {
  PetscFunctionBeginUser;
  for (const RecordTarget& t : opt_.record)
    PetscCall(PetscInfo(b_.snes(), "record %s where %s = %g on the branch %s, %s\n", t.label.c_str(),
                        to_string(t.quantity), t.value, to_string(t.branch), to_string(t.side)));
  PetscFunctionReturn(0);
}

PetscErrorCode Strategy::accept(const Candidate& c, bool stable) {
  PetscFunctionBeginUser;
  PathPoint pt;
  pt.step = static_cast<int>(path_.size());
  pt.u = c.u;
  pt.P = c.obs.P;
  pt.a = c.obs.a;
  pt.newton_its = static_cast<int>(spent_its_);
  pt.seconds = spent_seconds_;
  spent_its_ = 0, spent_seconds_ = 0;
  pt.retracting = retracting_;
  pt.stable = stable;
  pt.landed = landing_;
  landing_ = false;
  PetscCall(VecCopy(b_.state(), Xk_));
  path_.push_back(pt);
  if (opt_.progress)
    PetscCall(PetscPrintf(b_.layout().comm, "step %4d  u %+.6f  P %+.6e  a %8.4f  its %2d  %6.2f s  %s\n", pt.step,
                          pt.u, pt.P, pt.a, pt.newton_its, pt.seconds, pt.branch().c_str()));
  PetscCall(cb_.on_point(pt));
  PetscFunctionReturn(0);
}

// The landing is judged again: a step that crossed a limit point or the least load can land on
// the part before the one its end is on. A target met there is not met on its own part later
// (the parts follow each other once), so it is no longer sought.
PetscErrorCode Strategy::record(const RecordTarget* target) {
  PetscFunctionBeginUser;
  if (!target) PetscFunctionReturn(0);
  recorded_[target - opt_.record.data()] = true;
  const Part landed = approach_parts(path_).last();
  if (!on_part(*target, landed)) {
    PetscCall(PetscInfo(b_.snes(), "%s landed on the %s part, not its own: not recorded\n", target->label.c_str(),
                        to_string(landed).c_str()));
    PetscFunctionReturn(0);
  }
  PetscCall(cb_.on_state(*target, path_.back(), Xk_));
  PetscFunctionReturn(0);
}

// The first unrecorded target that the step from the last accepted state to c passes, on the
// approach, with c on the target's part of the path.
const RecordTarget* Strategy::crossed_target(const Candidate& c) const {
  if (retracting_ || path_.empty()) return nullptr;
  const PathPoint& p = path_.back();
  const PathPoint q = next_point(p, c, landing_);
  const Part part = approach_parts(path_).next(q);
  for (size_t i = 0; i < opt_.record.size(); ++i) {
    const RecordTarget& t = opt_.record[i];
    if (recorded_[i] || !on_part(t, part)) continue;
    const double q0 = quantity_of(t, p) - t.value, q1 = quantity_of(t, q) - t.value;
    if (q0 * q1 <= 0 && q0 != q1) return &t;
  }
  return nullptr;
}

// The step of length s1 from the last accepted state crossed `target`: repeat it shorter
// (regula falsi on its length) until the state lands on the target within record_tol.
PetscErrorCode Strategy::land_on(const RecordTarget& target, double s1, const Step& step, Candidate* c, bool* ok) {
  PetscFunctionBeginUser;
  const PathPoint& p = path_.back();
  double s0 = 0, f0 = quantity_of(target, p) - target.value;
  double f1 = quantity_of(target, next_point(p, *c, landing_)) - target.value;
  *ok = std::abs(f1) < opt_.record_tol;
  for (int iter = 0; iter < 20 && !*ok; ++iter) {
    const double s = s0 - f0 * (s1 - s0) / (f1 - f0);
    bool conv;
    PetscCall(step(s, c, &conv));
    if (!conv) PetscFunctionReturn(0);
    const double f = quantity_of(target, next_point(p, *c, landing_)) - target.value;
    if (std::abs(f) < opt_.record_tol) *ok = true;
    else if (f * f1 > 0) s1 = s, f1 = f;
    else s0 = s, f0 = f;
  }
  if (*ok && target.quantity == RecordTarget::Quantity::u && c->u != target.value)
    PetscCall(land_exactly_at_u(target.value, c, ok));
  PetscFunctionReturn(0);
}

PetscErrorCode Strategy::pass_target(const RecordTarget& target, double s, const Step& step, Candidate* c, bool* ok) {
  PetscFunctionBeginUser;
  PetscCall(step(s, c, ok));
  if (!*ok) PetscFunctionReturn(0);
  PetscCall(PetscInfo(b_.snes(), "%s = %g not landed on from the least step %g: passed unrecorded\n", target.label.c_str(),
                      target.value, s));
  if (opt_.monitor)
    PetscCall(PetscPrintf(b_.layout().comm, "  (%s = %g lies in a jump of its quantity: passed unrecorded)\n",
                          target.label.c_str(), target.value));
  PetscFunctionReturn(0);
}

// A target in u is met exactly, as the reports that read the state at u_max assume: the secant
// above lands within record_tol, exactly only where u is linear in the step (along the tangent
// predictor, whose held entry is u); one solve at that u from where it landed puts the state on it.
PetscErrorCode Strategy::land_exactly_at_u(double u, Candidate* c, bool* ok) {
  int its;
  double t0, t1;
  PetscFunctionBeginUser;
  PetscCall(PetscTime(&t0));
  PetscCall(VecCopy(b_.state(), Xpred_));
  PetscCall(b_.solve_at_u(u, Xpred_, &its, ok));
  PetscCall(PetscTime(&t1));
  spent(its, t1 - t0);
  if (!*ok) PetscFunctionReturn(0);
  c->its += its;
  c->seconds += t1 - t0;
  PetscCall(b_.observe(b_.state(), &c->u, &c->obs));
  PetscFunctionReturn(0);
}

// One solve at u of the search for a minimum, from the last state solved (near, at u_near)
// moved along dir.
PetscErrorCode Strategy::solve_near_minimum(double u, double u_near, Vec dir, Vec near, Candidate* e, bool* ok) {
  double t0, t1;
  PetscFunctionBeginUser;
  PetscCall(PetscLogStagePush(b_.stages().step));
  PetscCall(PetscTime(&t0));
  PetscCall(VecWAXPY(Xpred_, u - u_near, dir, near));
  PetscCall(b_.solve_at_u(u, Xpred_, &e->its, ok));
  *ok = *ok && e->its <= opt_.max_iterations;  // (else it may have left the stretch)
  if (*ok) PetscCall(b_.observe(b_.state(), &e->u, &e->obs));
  PetscCall(PetscTime(&t1));
  PetscCall(PetscLogStagePop());
  e->seconds = t1 - t0;
  PetscFunctionReturn(0);
}

// After a state is accepted: if the last three states bracket a local minimum of P on one
// stretch of the path (u monotone, no jump, no turn between them), locate it to minimum_du in u
// by solves at fixed u, each from the last one solved, moved along dX/du (minimum_direction).
// A solve that fails ends the search without a minimum: the states still bound it. The
// bordered system's state is left at the last state.
PetscErrorCode Strategy::locate_minimum() {
  PetscFunctionBeginUser;
  const size_t n = path_.size();
  if (opt_.minimum_du <= 0 || n < 3) PetscFunctionReturn(0);
  const PathPoint &a = path_[n - 3], &b = path_[n - 2], &c = path_[n - 1];
  const bool one_stretch = !b.landed && !c.landed && a.retracting == c.retracting && (a.u - b.u) * (b.u - c.u) > 0;
  if (!one_stretch || !(b.P < a.P && b.P < c.P)) PetscFunctionReturn(0);
  OwnedVec dir, near;
  PetscCall(b_.duplicate(&dir));
  PetscCall(b_.duplicate(&near));
  PetscCall(minimum_direction(dir));
  PetscCall(VecCopy(Xk_, near));
  double u_near = c.u, u;
  BracketedMinimum search(a.u, a.P, b.u, b.P, c.u, c.P, opt_.minimum_du);
  PathPoint best = b;
  best.newton_its = 0, best.seconds = 0;
  bool ok = true;
  constexpr int max_solves = 40;  // golden sections alone reach 1e-8 of the bracket in 40
  while (ok && search.evaluations() < max_solves && search.next(&u)) {
    Candidate e;
    PetscCall(solve_near_minimum(u, u_near, dir, near, &e, &ok));
    best.newton_its += e.its, best.seconds += e.seconds;
    if (!ok) break;
    search.tell(u, e.obs.P);
    PetscCall(VecCopy(b_.state(), near));
    u_near = u;
    if (search.x() == u) best.u = u, best.P = e.obs.P, best.a = e.obs.a;
  }
  ok = ok && !search.next(&u);
  PetscCall(VecCopy(Xk_, b_.state()));
  if (!ok) {
    PetscCall(PetscInfo(b_.snes(), "minimum of P near u %g not located (%d solves)\n", b.u, search.evaluations()));
    PetscFunctionReturn(0);
  }
  minima_.push_back(best);
  if (opt_.progress)
    PetscCall(PetscPrintf(b_.layout().comm, "minimum    u %+.6f  P %+.6e  a %8.4f  its %2d  %6.2f s  (%d solves)\n",
                          best.u, best.P, best.a, best.newton_its, best.seconds, search.evaluations()));
  PetscFunctionReturn(0);
}

// The next step after one of length `step` that took `its` Newton iterations: longer after an
// easy one (up to ds_max), halved after a hard one (down to `shortest`).
double Strategy::next_step(double step, int its, double shortest) const {
  if (its <= opt_.easy_iterations) return std::min(step * opt_.growth, opt_.ds_max);
  if (its > opt_.easy_iterations + 3) return std::max(0.5 * step, shortest);
  return step;
}

bool Strategy::turn_reached(const PathPoint& p) const {
  return !p.retracting && p.stable && (opt_.a_turn > 0 ? p.a >= opt_.a_turn : p.u >= opt_.u_turn);
}

PetscErrorCode Strategy::stop_by_signal(bool* stop) {
  PetscFunctionBeginUser;
  PetscCall(stop_requested(b_.layout().comm, stop));
  if (*stop)
    diagnosis_ = path_.empty() ? "stopped by a signal before the first state"
                               : "stopped by a signal after u = " + std::to_string(path_.back().u);
  PetscFunctionReturn(0);
}

PetscErrorCode Strategy::checkpoint(PathCheckpoint* cp) const {
  PetscFunctionBeginUser;
  PathCheckpoint saved;
  saved.path = path_;
  saved.recorded = recorded_;
  saved.minima = minima_;
  saved.retracting = retracting_;
  saved.completed = completed_;
  saved.u_started = u_started_;
  saved.step = step_;
  saved.residual_floor = b_.residual_floor();
  PetscCall(b_.layout().split(Xk_, &saved.x, &saved.u));
  PetscCall(b_.layout().split(T_, &saved.t, &saved.t_u));
  PetscCall(save(&saved));
  *cp = std::move(saved);
  PetscFunctionReturn(0);
}

PetscErrorCode Strategy::resume(const PathCheckpoint& cp) {
  const BorderedLayout& layout = b_.layout();
  PetscFunctionBeginUser;
  PetscCheck(b_.set_up(), layout.comm, PETSC_ERR_ORDER, "PathFollower::resume: call setup() first");
  PetscCheck(static_cast<PetscInt>(cp.x.size()) == layout.n_local && cp.t.size() == cp.x.size(), PETSC_COMM_SELF,
             PETSC_ERR_ARG_SIZ, "resume: the checkpoint has %d local entries, the system %d", (int)cp.x.size(),
             (int)layout.n_local);
  // (A run may record more targets than the one that wrote cp, appended after its own: a newer
  // app's; they start unrecorded.)
  PetscCheck(!cp.path.empty() && cp.recorded.size() <= opt_.record.size(), layout.comm, PETSC_ERR_ARG_WRONG,
             "resume: the checkpoint has no state, or more record targets than this run");
  PetscCheck(cp.step > 0, layout.comm, PETSC_ERR_ARG_WRONG, "resume: the checkpoint's step must be > 0");
  path_ = cp.path;
  recorded_ = cp.recorded;
  recorded_.resize(opt_.record.size(), false);
  minima_ = cp.minima;
  retracting_ = cp.retracting;
  completed_ = cp.completed;
  u_started_ = cp.u_started;
  step_ = cp.step;
  b_.set_residual_floor(cp.residual_floor);
  PetscCall(layout.join(cp.x, cp.u, Xk_));
  PetscCall(layout.join(cp.t, cp.t_u, T_));
  PetscCall(restore(cp));
  PetscCall(VecCopy(Xk_, b_.state()));
  resumed_ = true;
  PetscFunctionReturn(0);
}

}  // namespace cgc::path
