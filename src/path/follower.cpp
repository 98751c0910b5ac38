#include "cgc/path/follower.hpp"

#include <petscmat.h>
#include <petscpc.h>
#include <petsctime.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "cgc/core/interrupt.hpp"
#include "cgc/path/minimum.hpp"

namespace cgc::path {

PathFollower::PathFollower(assembly::EquilibriumSystem& system, const PathOptions& options)
    : sys_(system), opt_(options), comm_(system.comm()) {
  opt_.validate();
}

PathFollower::~PathFollower() {
  SNESDestroy(&snes_);
  MatDestroy(&J_);
  for (Vec* v : {&X_, &F_, &Xk_, &T_, &Tc_, &Xpred_, &W_, &D_, &D2_, &G_, &Xretry_, &xview_, &rview_, &Dmp_, &Xanchor_, &Dw_})
    VecDestroy(v);
}

// The log stages of the path (-log_view shows where a run's time goes), registered once per
// process however many followers it makes.
static PetscErrorCode register_stages(PetscLogStage* step, PetscLogStage* relax, PetscLogStage* tangent) {
  static PetscLogStage ids[3];
  static bool registered = false;
  PetscFunctionBeginUser;
  if (!registered) {
    PetscCall(PetscLogStageRegister("cgc path step", &ids[0]));
    PetscCall(PetscLogStageRegister("cgc jump relax", &ids[1]));
    PetscCall(PetscLogStageRegister("cgc tangent", &ids[2]));
    registered = true;
  }
  *step = ids[0], *relax = ids[1], *tangent = ids[2];
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::setup() {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCall(register_stages(&stage_step_, &stage_relax_, &stage_tangent_));
  PetscCallMPI(MPI_Comm_rank(comm_, &rank_));
  PetscCallMPI(MPI_Comm_size(comm_, &size));
  last_ = size - 1;
  Vec tmpl = sys_.template_vector();
  PetscCall(VecGetLocalSize(tmpl, &n_local_));
  PetscCall(VecGetSize(tmpl, &N_));
  PetscCall(VecCreateMPI(comm_, n_local_ + (rank_ == last_ ? 1 : 0), N_ + 1, &X_));
  for (Vec* v : {&F_, &Xk_, &T_, &Tc_, &Xpred_, &W_, &D_, &D2_, &G_, &Xretry_, &Dmp_, &Xanchor_, &Dw_})
    PetscCall(VecDuplicate(X_, v));
  PetscCall(VecCreateMPIWithArray(comm_, 1, n_local_, N_, nullptr, &xview_));
  PetscCall(VecCreateMPIWithArray(comm_, 1, n_local_, N_, nullptr, &rview_));

  // Arclength metric: the system's weights on x, 1 on u.
  PetscScalar* w;
  PetscCall(VecGetArray(W_, &w));
  PetscCall(VecPlaceArray(xview_, w));
  PetscCall(sys_.metric_weights(xview_));
  PetscCall(VecResetArray(xview_));
  if (rank_ == last_) w[n_local_] = 1.0;
  PetscCall(VecRestoreArray(W_, &w));

  // The rigid motion of the driven body per unit u: the guess at u = 1 less the guess at 0.
  Vec g0, g1;
  PetscScalar* g;
  const PetscScalar* dg;
  PetscCall(VecDuplicate(tmpl, &g0));
  PetscCall(VecDuplicate(tmpl, &g1));
  PetscCall(sys_.initial_guess(0.0, g0));
  PetscCall(sys_.initial_guess(1.0, g1));
  PetscCall(VecAXPY(g1, -1.0, g0));
  PetscCall(VecGetArray(G_, &g));
  PetscCall(VecGetArrayRead(g1, &dg));
  for (PetscInt i = 0; i < n_local_; ++i) g[i] = dg[i];
  if (rank_ == last_) g[n_local_] = 0.0;
  PetscCall(VecRestoreArrayRead(g1, &dg));
  PetscCall(VecRestoreArray(G_, &g));
  PetscCall(VecDestroy(&g0));
  PetscCall(VecDestroy(&g1));

  PetscCall(SNESCreate(comm_, &snes_));
  PetscCall(SNESSetFunction(snes_, F_, form_function, this));
  KSP ksp;
  PC pc;
  PetscCall(SNESGetKSP(snes_, &ksp));
  if (opt_.reuse_its > 0) {
    // An old factorisation is a near-exact preconditioner: GMRES converges in a few iterations
    // each of which gains orders of magnitude, so a tight tolerance keeps Newton quadratic.
    PetscCall(KSPSetType(ksp, KSPGMRES));
    PetscCall(KSPGMRESSetRestart(ksp, 3 * opt_.reuse_its));
    PetscCall(KSPSetTolerances(ksp, 1e-10, 1e-50, PETSC_DEFAULT, 3 * opt_.reuse_its));
  } else {
    PetscCall(KSPSetType(ksp, KSPPREONLY));
  }
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCLU));
  PetscCall(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  // Forces are in E r0^2; the roundoff floor of the assembled residual is about 1e-9 on the
  // scene meshes, so the absolute tolerance sits above it (all overridable with -snes_*).
  PetscCall(SNESSetTolerances(snes_, 1e-8, 1e-10, 1e-12, 30, 100000));
  PetscCall(SNESSetFromOptions(snes_));
  // The default test, and the give-up of a stalled Newton (converged); a user's
  // -snes_convergence_test takes the place of both.
  const char* prefix;
  PetscBool user_test;
  PetscCall(SNESGetOptionsPrefix(snes_, &prefix));
  PetscCall(PetscOptionsHasName(nullptr, prefix, "-snes_convergence_test", &user_test));
  if (!user_test) PetscCall(SNESSetConvergenceTest(snes_, converged, this, nullptr));
  PetscCall(SNESGetTolerances(snes_, nullptr, &snes_rtol_, nullptr, &snes_max_its_, nullptr));
  PetscBool split;
  PetscCall(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCFIELDSPLIT, &split));
  if (split) PetscCall(split_border(pc));
  PetscFunctionReturn(0);
}

// For -pc_type fieldsplit: the path parameter u as split "u" (first: its row is the path
// constraint, which in displacement control fixes u outright) and the displacements as split
// "x", carrying the system's near-nullspace for an algebraic multigrid on the stiffness.
PetscErrorCode PathFollower::split_border(PC pc) {
  PetscInt start;
  IS is_u, is_x;
  MatNullSpace modes;
  PetscFunctionBeginUser;
  PetscCall(VecGetOwnershipRange(X_, &start, nullptr));
  PetscCall(ISCreateStride(comm_, rank_ == last_ ? 1 : 0, N_, 1, &is_u));
  PetscCall(ISCreateStride(comm_, n_local_, start, 1, &is_x));
  PetscCall(sys_.near_nullspace(&modes));
  if (modes) PetscCall(PetscObjectCompose(reinterpret_cast<PetscObject>(is_x), "nearnullspace",
                                          reinterpret_cast<PetscObject>(modes)));
  PetscCall(PCFieldSplitSetIS(pc, "u", is_u));
  PetscCall(PCFieldSplitSetIS(pc, "x", is_x));
  PetscCall(MatNullSpaceDestroy(&modes));
  PetscCall(ISDestroy(&is_u));
  PetscCall(ISDestroy(&is_x));
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::get_u(Vec X, double* u) const {
  PetscFunctionBeginUser;
  double value = 0;
  if (rank_ == last_) {
    const PetscScalar* x;
    PetscCall(VecGetArrayRead(X, &x));
    value = PetscRealPart(x[n_local_]);
    PetscCall(VecRestoreArrayRead(X, &x));
  }
  PetscCallMPI(MPI_Bcast(&value, 1, MPI_DOUBLE, last_, comm_));
  *u = value;
  PetscFunctionReturn(0);
}

// Every rank gets and restores the array, though only the last one holds u: restoring it
// discards the vector's cached norms on each rank, which a VecNorm after it would otherwise
// return on the other ranks without joining the last one's reduction (a VecCopy carries the
// cached norms over).
PetscErrorCode PathFollower::set_u(Vec X, double u) const {
  PetscScalar* x;
  PetscFunctionBeginUser;
  PetscCall(VecGetArray(X, &x));
  if (rank_ == last_) x[n_local_] = u;
  PetscCall(VecRestoreArray(X, &x));
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::form_function(SNES, Vec X, Vec F, void* ctx) {
  return static_cast<PathFollower*>(ctx)->function(X, F);
}

PetscErrorCode PathFollower::form_jacobian(SNES, Vec X, Mat J, Mat, void* ctx) {
  auto* self = static_cast<PathFollower*>(ctx);
  PetscFunctionBeginUser;
  PetscCall(self->jacobian(X, J));
  if (self->opt_.reuse_its > 0) PetscCall(self->choose_rebuild());
  PetscFunctionReturn(0);
}

// SNES consults the lag right after the Jacobian callback: -2 rebuilds the preconditioner once,
// -1 keeps it. It is kept while GMRES needs at most reuse_its iterations more than it did right
// after the last rebuild (an approximate factorisation, e.g. block low-rank, needs a few anyway).
PetscErrorCode PathFollower::choose_rebuild() {
  KSP ksp;
  PetscInt its;
  PetscFunctionBeginUser;
  PetscCall(SNESGetKSP(snes_, &ksp));
  PetscCall(KSPGetIterationNumber(ksp, &its));
  if (fresh_its_ < 0) fresh_its_ = its;
  if (its > fresh_its_ + opt_.reuse_its) rebuild_ = true;
  PetscCall(SNESSetLagPreconditioner(snes_, rebuild_ ? -2 : -1));
  if (rebuild_) fresh_its_ = -1, factored_this_step_ = true;
  rebuild_ = false;
  PetscFunctionReturn(0);
}

// SNES's own test, and with give_up_stalled_ (the static steps of Following::jump) Newton gives
// up once it stalls: from the third iteration on, a residual that fell by less than half in one
// iteration is not converging quadratically, and the step is repeated shorter or jumps anyway,
// so the iterations up to max_iterations would be spent for nothing.
PetscErrorCode PathFollower::converged(SNES snes, PetscInt it, PetscReal xnorm, PetscReal step, PetscReal fnorm,
                                       SNESConvergedReason* reason, void* ctx) {
  auto* self = static_cast<PathFollower*>(ctx);
  PetscFunctionBeginUser;
  PetscCall(SNESConvergedDefault(snes, it, xnorm, step, fnorm, reason, nullptr));
  if (*reason == SNES_CONVERGED_ITERATING && self->give_up_stalled_ && it >= 3 && fnorm > 0.5 * self->last_fnorm_)
    *reason = SNES_DIVERGED_DTOL;
  self->last_fnorm_ = fnorm;
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::function(Vec X, Vec F) {
  double u, c = 0;
  bool domain_error = false;
  PetscFunctionBeginUser;
  PetscCall(get_u(X, &u));
  if (mode_ == Mode::displacement) {
    c = u - u_target_;
  } else {
    double x_j, pred_j, pred_u;
    PetscCall(component(X, control_, &x_j));
    PetscCall(component(Xpred_, control_, &pred_j));
    PetscCall(component(Xpred_, N_, &pred_u));
    c = control_ == N_ ? x_j - pred_j : (x_j - u * g_control_) - (pred_j - pred_u * g_control_);
  }
  const PetscScalar* x;
  PetscScalar* f;
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(VecGetArray(F, &f));
  PetscCall(VecPlaceArray(xview_, x));
  PetscCall(VecPlaceArray(rview_, f));
  PetscCall(sys_.residual(xview_, u, rview_, &domain_error));
  PetscCall(VecResetArray(xview_));
  PetscCall(VecResetArray(rview_));
  if (rank_ == last_) f[n_local_] = c;
  PetscCall(VecRestoreArray(F, &f));
  PetscCall(VecRestoreArrayRead(X, &x));
  if (damping_ > 0) {
    PetscCall(VecWAXPY(Dw_, -1.0, Xanchor_, X));
    PetscCall(VecPointwiseMult(Dw_, Dw_, Dmp_));
    PetscCall(VecAXPY(F, damping_, Dw_));
  }
  if (domain_error) PetscCall(SNESSetFunctionDomainError(snes_));
  PetscFunctionReturn(0);
}

// Row N of the bordered matrix, the derivative of the constraint: 1 at the controlled entry
// and -g there at u (the controlled quantity is x_j - u g_j); u alone under displacement
// control. With `values` false it is the pattern of every entry that can become the
// controlled one.
static PetscErrorCode constraint_row(Mat J, PetscInt N, Vec W, PetscInt control, double g, bool values) {
  PetscInt lo, hi;
  const PetscScalar* w;
  PetscFunctionBeginUser;
  PetscCall(VecGetOwnershipRange(W, &lo, &hi));
  if (values) {
    if (control >= lo && control < hi) PetscCall(MatSetValue(J, N, control, 1.0, ADD_VALUES));
    if (control != N && N >= lo && N < hi) PetscCall(MatSetValue(J, N, N, -g, ADD_VALUES));
    PetscFunctionReturn(0);
  }
  PetscCall(VecGetArrayRead(W, &w));
  for (PetscInt i = lo; i < hi; ++i)
    if (i == N || w[i - lo] != 0.0) PetscCall(MatSetValue(J, N, i, 0.0, ADD_VALUES));
  PetscCall(VecRestoreArrayRead(W, &w));
  PetscFunctionReturn(0);
}

// Entry i of a vector of the bordered layout, on every rank.
PetscErrorCode PathFollower::component(Vec X, PetscInt i, double* value) const {
  PetscInt lo, hi;
  double mine = 0;
  PetscFunctionBeginUser;
  PetscCall(VecGetOwnershipRange(X, &lo, &hi));
  if (i >= lo && i < hi) {
    const PetscScalar* x;
    PetscCall(VecGetArrayRead(X, &x));
    mine = PetscRealPart(x[i - lo]);
    PetscCall(VecRestoreArrayRead(X, &x));
  }
  PetscCallMPI(MPI_Allreduce(&mine, value, 1, MPI_DOUBLE, MPI_SUM, comm_));
  PetscFunctionReturn(0);
}

// d - d_N G: the part of a change of state that is not the rigid motion of the driven body.
PetscErrorCode PathFollower::deformation(Vec d, Vec out) const {
  double d_u;
  PetscFunctionBeginUser;
  PetscCall(component(d, N_, &d_u));
  PetscCall(VecWAXPY(out, -d_u, G_, d));
  PetscFunctionReturn(0);
}

// The metric of the path: W-weighted over the deformation parts of a and b (u has weight 1).
PetscErrorCode PathFollower::metric_dot(Vec a, Vec b, double* out) const {
  PetscScalar s;
  PetscFunctionBeginUser;
  PetscCall(deformation(a, D_));
  PetscCall(deformation(b, D2_));
  PetscCall(VecPointwiseMult(D_, D_, W_));
  PetscCall(VecDot(D_, D2_, &s));
  *out = PetscRealPart(s);
  PetscFunctionReturn(0);
}

// The entry of the tangent's deformation that changes fastest (among those with a metric
// weight, u included): the parameter of the next step.
PetscErrorCode PathFollower::choose_control() {
  PetscInt lo, hi;
  const PetscScalar *t, *w;
  struct {
    double value;
    int index;
  } mine = {-1.0, -1}, best;
  PetscFunctionBeginUser;
  PetscCall(deformation(T_, D_));
  PetscCall(VecGetOwnershipRange(D_, &lo, &hi));
  PetscCall(VecGetArrayRead(D_, &t));
  PetscCall(VecGetArrayRead(W_, &w));
  for (PetscInt i = lo; i < hi; ++i)
    if (PetscRealPart(w[i - lo]) > 0 && std::abs(PetscRealPart(t[i - lo])) > mine.value)
      mine = {std::abs(PetscRealPart(t[i - lo])), static_cast<int>(i)};
  PetscCall(VecRestoreArrayRead(W_, &w));
  PetscCall(VecRestoreArrayRead(D_, &t));
  PetscCallMPI(MPI_Allreduce(&mine, &best, 1, MPI_DOUBLE_INT, MPI_MAXLOC, comm_));
  control_ = best.index;
  PetscCall(component(G_, control_, &g_control_));
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::jacobian(Vec X, Mat J) {
  double u;
  bool domain_error = false;
  PetscFunctionBeginUser;
  PetscCall(get_u(X, &u));
  PetscCall(MatZeroEntries(J));
  const PetscScalar* x;
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(VecPlaceArray(xview_, x));
  PetscCall(sys_.jacobian(xview_, u, J, N_, &domain_error));
  PetscCall(VecResetArray(xview_));
  PetscCall(VecRestoreArrayRead(X, &x));
  PetscCall(constraint_row(J, N_, W_, mode_ == Mode::displacement ? N_ : control_, g_control_, true));
  PetscCall(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
  if (damping_ > 0) {
    PetscCall(VecAXPBY(Dw_, damping_, 0.0, Dmp_));
    PetscCall(MatDiagonalSet(J, Dw_, ADD_VALUES));
  }
  if (domain_error) PetscCall(SNESSetJacobianDomainError(snes_));
  PetscFunctionReturn(0);
}

// The Jacobian's pattern from the contact pairs of the first state; pairs that appear later add
// their entries as they come (the factorisation's symbolic phase reruns only then).
PetscErrorCode PathFollower::build_matrix(Vec X) {
  double u;
  Mat pre;
  PetscInt n;
  PetscFunctionBeginUser;
  PetscCall(get_u(X, &u));
  PetscCall(VecGetLocalSize(X, &n));
  PetscCall(MatCreate(comm_, &pre));
  PetscCall(MatSetType(pre, MATPREALLOCATOR));
  PetscCall(MatSetSizes(pre, n, n, N_ + 1, N_ + 1));
  PetscCall(MatSetUp(pre));
  const PetscScalar* x;
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(VecPlaceArray(xview_, x));
  PetscCall(sys_.pattern(xview_, u, pre, N_));
  PetscCall(VecResetArray(xview_));
  PetscCall(VecRestoreArrayRead(X, &x));
  PetscCall(constraint_row(pre, N_, W_, N_, 0.0, false));
  PetscCall(MatAssemblyBegin(pre, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(pre, MAT_FINAL_ASSEMBLY));
  PetscCall(MatDestroy(&J_));
  PetscCall(MatCreate(comm_, &J_));
  PetscCall(MatSetType(J_, MATAIJ));
  PetscCall(MatSetSizes(J_, n, n, N_ + 1, N_ + 1));
  PetscCall(MatPreallocatorPreallocate(pre, PETSC_TRUE, J_));
  PetscCall(MatDestroy(&pre));
  PetscCall(MatSetOption(J_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE));
  PetscCall(SNESSetJacobian(snes_, J_, J_, form_jacobian, this));
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::solve(Vec X, int* its, bool* ok) {
  SNESConvergedReason reason;
  PetscInt n;
  PetscFunctionBeginUser;
  if (!J_) PetscCall(build_matrix(X));
  factored_this_step_ = opt_.reuse_its == 0;
  if (opt_.reuse_its > 0) PetscCall(VecCopy(X, Xretry_));
  PetscCall(SNESSolve(snes_, nullptr, X));
  PetscCall(SNESGetConvergedReason(snes_, &reason));
  if (reason == SNES_DIVERGED_LINEAR_SOLVE && opt_.reuse_its > 0) {
    // The kept preconditioner no longer serves this Jacobian: once more with a fresh one.
    rebuild_ = true;
    PetscCall(VecCopy(Xretry_, X));
    PetscCall(SNESSolve(snes_, nullptr, X));
    PetscCall(SNESGetConvergedReason(snes_, &reason));
  }
  PetscCall(SNESGetIterationNumber(snes_, &n));
  *its = static_cast<int>(n);
  *ok = reason > 0;
  PetscFunctionReturn(0);
}

// Displacement control at u: the constraint row holds u itself; X_ starts from `guess` at u.
PetscErrorCode PathFollower::control_displacement(double u, Vec guess) {
  PetscFunctionBeginUser;
  mode_ = Mode::displacement;
  u_target_ = u;
  control_ = N_;
  g_control_ = 0;
  PetscCall(VecCopy(guess, X_));
  PetscCall(set_u(X_, u));
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::solve_at_u(double u, Vec guess, int* its, bool* ok) {
  PetscFunctionBeginUser;
  PetscCall(control_displacement(u, guess));
  PetscCall(solve(X_, its, ok));
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::weighted_norm(Vec d, double* norm) const {
  double s;
  PetscFunctionBeginUser;
  PetscCall(metric_dot(d, d, &s));
  *norm = std::sqrt(s);
  PetscFunctionReturn(0);
}

// One step of length ds from the last accepted state Xk along T, with the fastest-changing
// entry of T held at its predicted value.
PetscErrorCode PathFollower::parametrised_step(double ds, int* its, bool* ok) {
  PetscFunctionBeginUser;
  mode_ = Mode::local;
  PetscCall(choose_control());
  PetscCall(VecWAXPY(Xpred_, ds, T_, Xk_));
  PetscCall(VecCopy(Xpred_, X_));
  PetscCall(solve(X_, its, ok));
  // A corrector that needs many iterations has usually left the branch it started on.
  if (!*ok || *its > opt_.max_iterations) {
    PetscCall(PetscInfo(snes_, "step ds %g failed: converged %d after %d iterations\n", ds, (int)*ok, *its));
    *ok = false;
    PetscFunctionReturn(0);
  }
  Vec d;
  double norm, along;
  PetscCall(VecDuplicate(X_, &d));
  PetscCall(VecWAXPY(d, -1.0, Xk_, X_));
  PetscCall(weighted_norm(d, &norm));
  PetscCall(metric_dot(d, T_, &along));
  PetscCall(VecDestroy(&d));
  // along/norm is the cosine of the turn from the tangent at Xk: it goes to 1 with ds on a
  // smooth path, so a large turn means the step was too long for the path's curvature there
  // (a sharp limit point), and a corrector that fell onto another part of the path turns it
  // even further or lands far from the predictor.
  *ok = norm > 0 && along > opt_.turn_cos * norm && norm < 3 * ds;
  if (!*ok) PetscCall(PetscInfo(snes_, "step ds %g rejected: length %g, along the tangent %g\n", ds, norm, along));
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::observe_state(Vec X, double* u, assembly::Observation* obs) {
  PetscFunctionBeginUser;
  PetscCall(get_u(X, u));
  const PetscScalar* x;
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(VecPlaceArray(xview_, x));
  PetscCall(sys_.observe(xview_, *u, obs));
  PetscCall(VecResetArray(xview_));
  PetscCall(VecRestoreArrayRead(X, &x));
  PetscFunctionReturn(0);
}

// Records X_ as the next point of the path and turns the secant into the new tangent.
PetscErrorCode PathFollower::accept(const Candidate& c, const PointCallback& on_point) {
  PetscFunctionBeginUser;
  PathPoint pt;
  pt.step = static_cast<int>(path_.size());
  pt.u = c.u;
  pt.P = c.obs.P;
  pt.a = c.obs.a;
  pt.newton_its = c.its;
  pt.seconds = c.seconds;
  pt.retracting = retracting_;
  pt.landed = landing_;
  landing_ = false;
  // Under displacement control a branch is stable where u moves in the direction of travel;
  // stability changes at every limit point of u. Following::jump accepts stable states only.
  pt.stable = path_.empty() || opt_.following == PathOptions::Following::jump ||
              (retracting_ ? c.u < path_.back().u : c.u > path_.back().u);
  if (!path_.empty() && opt_.following == PathOptions::Following::trace) {
    double norm;
    PetscCall(VecWAXPY(T_, -1.0, Xk_, X_));
    PetscCall(weighted_norm(T_, &norm));
    PetscCall(VecScale(T_, 1.0 / norm));
    last_ds_ = norm;
    Candidate t = c;
    if (c.its > 0 && !c.tangent) PetscCall(raw_tangent(&t));  // states not reached by try_step
    if (t.tangent) PetscCall(orient_tangent(t));
  }
  PetscCall(VecCopy(X_, Xk_));
  path_.push_back(pt);
  if (opt_.progress)
    PetscCall(PetscPrintf(comm_, "step %4d  u %+.6f  P %+.6e  a %8.4f  its %2d  %6.2f s  %s\n", pt.step,
                        pt.u, pt.P, pt.a, pt.newton_its, pt.seconds, pt.branch().c_str()));
  PetscCall(on_point(pt));
  PetscFunctionReturn(0);
}

// The tangent of the path at the converged state in X_, unoriented, into Tc_: the inverse of
// the bordered Jacobian A of the last Newton iterate (its factorisation, or GMRES on a kept one
// with reuse_its > 0) applied to e_N: dR = 0 along the path and the constraint row c fixes the
// scale, c.t = 1. Also the sign of det A when this step factored A, and the cosine of t with the
// secant from the last accepted state. False in c->tangent if the solve fails.
PetscErrorCode PathFollower::raw_tangent(Candidate* c) {
  KSP ksp;
  bool solved;
  PetscFunctionBeginUser;
  c->tangent = false;
  PetscCall(SNESGetKSP(snes_, &ksp));
  PetscCall(border_solve(Tc_, &solved));
  double norm = 0, along, secant_norm;
  if (solved) PetscCall(weighted_norm(Tc_, &norm));
  if (!(solved && norm > 0)) PetscFunctionReturn(0);
  PetscCall(VecScale(Tc_, 1.0 / norm));
  PetscCall(determinant_sign(ksp, &c->det_sign));
  Vec secant;  // (metric_dot works in D_ and D2_)
  PetscCall(VecDuplicate(X_, &secant));
  PetscCall(VecWAXPY(secant, -1.0, Xk_, X_));
  PetscCall(weighted_norm(secant, &secant_norm));
  PetscCall(metric_dot(Tc_, secant, &along));
  PetscCall(VecDestroy(&secant));
  c->cos_secant = secant_norm > 0 ? along / secant_norm : 0.0;
  c->tangent = secant_norm > 0;
  PetscFunctionReturn(0);
}

// t = A^-1 e_N with the bordered Jacobian A of the last Newton iterate (its factorisation, or
// GMRES on a kept one): dR = 0 along t and the constraint row fixes c.t = 1, so t is the path's
// tangent (dX/du under displacement control). False in *ok if the solve fails.
PetscErrorCode PathFollower::border_solve(Vec t, bool* ok) {
  PetscFunctionBeginUser;
  PetscCall(VecZeroEntries(D_));
  PetscCall(set_u(D_, 1.0));
  PetscCall(bordered_solve(D_, t, ok));
  PetscFunctionReturn(0);
}

// x = A^-1 b with the last bordered Jacobian's solver (stage cgc tangent); ok: it converged to
// a finite x.
PetscErrorCode PathFollower::bordered_solve(Vec b, Vec x, bool* ok) {
  KSP ksp;
  KSPConvergedReason reason;
  PetscReal norm;
  PetscFunctionBeginUser;
  PetscCall(PetscLogStagePush(stage_tangent_));
  PetscCall(SNESGetKSP(snes_, &ksp));
  PetscCall(KSPSolve(ksp, b, x));
  PetscCall(KSPGetConvergedReason(ksp, &reason));
  PetscCall(VecNorm(x, NORM_2, &norm));
  *ok = reason > 0 && std::isfinite(norm);
  PetscCall(PetscLogStagePop());
  PetscFunctionReturn(0);
}

// Orients the candidate's tangent Tc_ into T_ (which holds the unit secant): like the secant,
// which steps ending at a tangent that turns from it (rejected in try_step) make reliable,
// except in a step already at limit_ds with the tangent nearly perpendicular to the secant. Then
// by the determinant: det[J; t^T] = det(A) |t|^2 (matrix determinant lemma), and the sign of
// det[J; t^T] is constant along the path between bifurcation points, so the sign of t follows
// sign(det A) (MUMPS reports it). Without it, the way the last controlled entry was driven.
PetscErrorCode PathFollower::orient_tangent(const Candidate& c) {
  double sign;
  PetscFunctionBeginUser;
  if (std::abs(c.cos_secant) > 0.2) {
    sign = c.cos_secant < 0 ? -1.0 : 1.0;
  } else if (c.det_sign != 0 && orientation_ != 0) {
    sign = orientation_ * c.det_sign;
  } else {
    double t_j, secant_j;
    PetscCall(deformation(Tc_, D2_));
    PetscCall(component(D2_, control_, &t_j));
    PetscCall(deformation(T_, D2_));
    PetscCall(component(D2_, control_, &secant_j));
    sign = t_j * secant_j < 0 ? -1.0 : 1.0;
  }
  orientation_ = c.det_sign * sign;
  PetscCall(VecAXPBY(T_, sign, 0.0, Tc_));
  PetscFunctionReturn(0);
}

// The sign of the determinant of the factored bordered Jacobian, 0 where the solver does not
// give it. MUMPS computes it (ICNTL(33)) from the factorisations after the first.
PetscErrorCode PathFollower::determinant_sign(KSP ksp, double* sign) {
  PC pc;
  PetscBool lu;
  MatSolverType type;
  Mat F;
  PetscFunctionBeginUser;
  *sign = 0;
  if (!factored_this_step_) PetscFunctionReturn(0);  // a kept factorisation: another state's sign
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCLU, &lu));
  if (!lu) PetscFunctionReturn(0);
  PetscCall(PCFactorGetMatSolverType(pc, &type));
  if (!type || std::string(type) != MATSOLVERMUMPS) PetscFunctionReturn(0);
  PetscCall(PCFactorGetMatrix(pc, &F));
  PetscInt wanted;
  PetscCall(MatMumpsGetIcntl(F, 33, &wanted));
  if (wanted) {
    PetscReal mantissa;
    PetscCall(MatMumpsGetRinfog(F, 12, &mantissa));
    *sign = mantissa > 0 ? 1.0 : mantissa < 0 ? -1.0 : 0.0;
  } else {
    PetscCall(MatMumpsSetIcntl(F, 33, 1));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::try_step(double ds, Candidate* c, bool* ok) {
  double t0, t1;
  PetscFunctionBeginUser;
  PetscCall(PetscLogStagePush(stage_step_));
  PetscCall(PetscTime(&t0));
  PetscCall(parametrised_step(ds, &c->its, ok));
  if (*ok) PetscCall(observe_state(X_, &c->u, &c->obs));
  // The tangent at the end of the step must agree with the secant as the one at its start does
  // (parametrised_step): otherwise the path turned sharply near the end, and the secant would
  // not orient the new tangent. Steps already at limit_ds go through (orient_tangent copes).
  if (*ok && c->its > 0) {
    PetscCall(raw_tangent(c));
    if (c->tangent && std::abs(c->cos_secant) < opt_.turn_cos && ds > opt_.limit_ds) {
      PetscCall(PetscInfo(snes_, "step ds %g rejected: the tangent at its end turns %g from it\n", ds, c->cos_secant));
      *ok = false;
    }
  }
  PetscCall(PetscTime(&t1));
  c->seconds = t1 - t0;
  PetscCall(PetscLogStagePop());
  PetscFunctionReturn(0);
}

namespace {
double quantity_of(const RecordTarget& t, double u, const assembly::Observation& obs) {
  switch (t.quantity) {
    case RecordTarget::Quantity::u: return u;
    case RecordTarget::Quantity::P: return obs.P;
    default: return obs.a;
  }
}
assembly::Observation observed(const PathPoint& p) { return assembly::Observation{p.P, p.a}; }
}  // namespace

// The first unrecorded target that the step from the last accepted state to c passes, on the
// approach and on the target's part of the path.
const RecordTarget* PathFollower::crossed_target(const Candidate& c) const {
  if (retracting_ || path_.empty()) return nullptr;
  const PathPoint& p = path_.back();
  const bool stable = c.u > p.u;
  for (size_t i = 0; i < opt_.record.size(); ++i) {
    const RecordTarget& t = opt_.record[i];
    if (recorded_[i]) continue;
    if (t.branch != RecordTarget::Branch::any && (t.branch == RecordTarget::Branch::stable) != stable) continue;
    const double q0 = quantity_of(t, p.u, observed(p)) - t.value, q1 = quantity_of(t, c.u, c.obs) - t.value;
    if (q0 * q1 <= 0 && q0 != q1) return &t;
  }
  return nullptr;
}

// The step of length s1 from the last accepted state crossed `target`: repeat it shorter
// (regula falsi on its length) until the state lands on the target within record_tol.
PetscErrorCode PathFollower::land_on(const RecordTarget& target, double s1, const Step& step, Candidate* c,
                                     bool* ok) {
  PetscFunctionBeginUser;
  const PathPoint& p = path_.back();
  double s0 = 0, f0 = quantity_of(target, p.u, observed(p)) - target.value;
  double f1 = quantity_of(target, c->u, c->obs) - target.value;
  *ok = std::abs(f1) < opt_.record_tol;
  for (int iter = 0; iter < 20 && !*ok; ++iter) {
    const double s = s0 - f0 * (s1 - s0) / (f1 - f0);
    bool conv;
    PetscCall(step(s, c, &conv));
    if (!conv) PetscFunctionReturn(0);
    const double f = quantity_of(target, c->u, c->obs) - target.value;
    if (std::abs(f) < opt_.record_tol) *ok = true;
    else if (f * f1 > 0) s1 = s, f1 = f;
    else s0 = s, f0 = f;
  }
  PetscFunctionReturn(0);
}

// Two states at fixed u start the path; their secant is the first tangent. The first one backs
// off from u_start while no equilibrium is found there (start_backoff > 0).
PetscErrorCode PathFollower::start(const PointCallback& on_point, bool* ok) {
  PetscFunctionBeginUser;
  Vec guess;
  PetscCall(VecDuplicate(X_, &guess));
  const int tries = opt_.start_backoff > 0 ? opt_.max_backoff + 1 : 1;
  *ok = false;
  for (int k = 0; k < tries && !*ok; ++k) {
    u_started_ = opt_.u_start - k * opt_.start_backoff;
    PetscCall(solve_from_guess(u_started_, guess, on_point, ok));
    if (!*ok && k + 1 < tries)
      PetscCall(PetscPrintf(comm_, "path: no equilibrium at u = %g, starting further back\n", u_started_));
  }
  if (*ok && u_started_ != opt_.u_start)
    PetscCall(PetscPrintf(comm_, "path: the state at u = %g jumps at once; the path starts at u = %g\n",
                          opt_.u_start, u_started_));
  if (*ok) PetscCall(solve_from_guess(u_started_ + opt_.du_first, guess, on_point, ok));
  if (!*ok)
    diagnosis_ = "no equilibrium found at the starting displacement u = " + std::to_string(u_started_) +
                 " (start further apart: a larger negative u_start)";
  PetscCall(VecDestroy(&guess));
  PetscFunctionReturn(0);
}

// The system's initial guess at u into X = [x; u].
PetscErrorCode PathFollower::initial_state(double u, Vec X) {
  PetscScalar* g;
  PetscFunctionBeginUser;
  PetscCall(VecGetArray(X, &g));
  PetscCall(VecPlaceArray(xview_, g));
  PetscCall(sys_.initial_guess(u, xview_));
  PetscCall(VecResetArray(xview_));
  PetscCall(VecRestoreArray(X, &g));
  PetscCall(set_u(X, u));
  PetscFunctionReturn(0);
}

// A state at fixed u from the system's initial guess; accepted (and reported) if it converges.
PetscErrorCode PathFollower::solve_from_guess(double u, Vec guess, const PointCallback& on_point, bool* ok) {
  PetscFunctionBeginUser;
  PetscCall(initial_state(u, guess));
  Candidate c;
  double t0, t1;
  PetscCall(PetscTime(&t0));
  PetscCall(solve_at_u(u, guess, &c.its, ok));
  PetscCall(PetscTime(&t1));
  if (!*ok) PetscFunctionReturn(0);
  c.seconds = t1 - t0;
  PetscCall(observe_state(X_, &c.u, &c.obs));
  PetscCall(accept(c, on_point));
  PetscFunctionReturn(0);
}

// Whether accepting c would leave the stable part for an unstable one (a limit point of u).
bool PathFollower::crosses_limit(const Candidate& c) const {
  if (path_.size() < 2) return false;
  const PathPoint& p = path_.back();
  const bool stable = retracting_ ? c.u < p.u : c.u > p.u;
  return stable != p.stable;
}

// After a state is accepted: if the last three states bracket a local minimum of P on one
// stretch of the path (u monotone, no jump, no turn between them), locate it to minimum_du in u
// by solves at fixed u, each from the last one solved, moved along dX/du (the tangent at the
// last state; a static step's tangent or, unknown, the rigid motion). A solve that fails ends
// the search without a minimum: the states still bound it. X_ is left at the last state.
PetscErrorCode PathFollower::locate_minimum() {
  PetscFunctionBeginUser;
  const size_t n = path_.size();
  if (opt_.minimum_du <= 0 || n < 3) PetscFunctionReturn(0);
  const PathPoint &a = path_[n - 3], &b = path_[n - 2], &c = path_[n - 1];
  const bool one_stretch = !b.landed && !c.landed && a.retracting == c.retracting && (a.u - b.u) * (b.u - c.u) > 0;
  if (!one_stretch || !(b.P < a.P && b.P < c.P)) PetscFunctionReturn(0);
  Vec dir, near;
  PetscCall(VecDuplicate(X_, &dir));
  PetscCall(VecDuplicate(X_, &near));
  if (opt_.following == PathOptions::Following::trace) {
    double t_u;
    PetscCall(get_u(T_, &t_u));
    PetscCall(VecAXPBY(dir, 1.0 / t_u, 0.0, T_));  // (t_u != 0: u is monotone here)
  } else {
    PetscCall(VecCopy(tangent_known_ ? T_ : G_, dir));
  }
  PetscCall(VecCopy(Xk_, near));
  double u_near = c.u, u;
  BracketedMinimum search(a.u, a.P, b.u, b.P, c.u, c.P, opt_.minimum_du);
  PathPoint best = b;
  best.newton_its = 0, best.seconds = 0;
  bool ok = true;
  constexpr int max_solves = 40;  // golden sections alone reach 1e-8 of the bracket in 40
  while (ok && search.evaluations() < max_solves && search.next(&u)) {
    Candidate e;
    double t0, t1;
    PetscCall(PetscLogStagePush(stage_step_));
    PetscCall(PetscTime(&t0));
    PetscCall(VecWAXPY(Xpred_, u - u_near, dir, near));
    PetscCall(solve_at_u(u, Xpred_, &e.its, &ok));
    ok = ok && e.its <= opt_.max_iterations;  // (else it may have left the stretch)
    if (ok) PetscCall(observe_state(X_, &e.u, &e.obs));
    PetscCall(PetscTime(&t1));
    PetscCall(PetscLogStagePop());
    best.newton_its += e.its, best.seconds += t1 - t0;
    if (!ok) break;
    search.tell(u, e.obs.P);
    PetscCall(VecCopy(X_, near));
    u_near = u;
    if (search.x() == u) best.u = u, best.P = e.obs.P, best.a = e.obs.a;
  }
  ok = ok && !search.next(&u);
  PetscCall(VecDestroy(&dir));
  PetscCall(VecDestroy(&near));
  PetscCall(VecCopy(Xk_, X_));
  if (!ok) {
    PetscCall(PetscInfo(snes_, "minimum of P near u %g not located (%d solves)\n", b.u, search.evaluations()));
    PetscFunctionReturn(0);
  }
  minima_.push_back(best);
  if (opt_.progress)
    PetscCall(PetscPrintf(comm_, "minimum    u %+.6f  P %+.6e  a %8.4f  its %2d  %6.2f s  (%d solves)\n", best.u,
                          best.P, best.a, best.newton_its, best.seconds, search.evaluations()));
  PetscFunctionReturn(0);
}

bool PathFollower::turn_reached(const PathPoint& p) const {
  return !p.retracting && p.stable && (opt_.a_turn > 0 ? p.a >= opt_.a_turn : p.u >= opt_.u_turn);
}

// Accepts c (accept) and, if it landed on `target`, hands the state to on_state.
PetscErrorCode PathFollower::accept_recording(const Candidate& c, const RecordTarget* target,
                                              const PointCallback& on_point, const StateCallback& on_state) {
  PetscFunctionBeginUser;
  PetscCall(accept(c, on_point));
  if (target) {
    recorded_[target - opt_.record.data()] = true;
    PetscCall(on_state(*target, path_.back(), Xk_));
  }
  PetscFunctionReturn(0);
}

// The next step after one of length `step` that took `its` Newton iterations: longer after an
// easy one (up to ds_max), halved after a hard one (down to `shortest`).
double PathFollower::next_step(double step, int its, double shortest) const {
  if (its <= opt_.easy_iterations) return std::min(step * opt_.growth, opt_.ds_max);
  if (its > opt_.easy_iterations + 3) return std::max(0.5 * step, shortest);
  return step;
}

std::vector<Jump> PathFollower::jumps() const {
  return opt_.following == PathOptions::Following::jump ? jumps_ : find_jumps(path_);
}

PetscErrorCode PathFollower::stop_by_signal(bool* stop) {
  PetscFunctionBeginUser;
  PetscCall(stop_requested(comm_, stop));
  if (*stop)
    diagnosis_ = path_.empty() ? "stopped by a signal before the first state"
                               : "stopped by a signal after u = " + std::to_string(path_.back().u);
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::run(const PointCallback& on_point, const StateCallback& on_state,
                                 const SettledCallback& on_settled) {
  PetscFunctionBeginUser;
  if (completed_) PetscFunctionReturn(0);  // (resumed from a run that had completed)
  if (opt_.following == PathOptions::Following::jump) {
    PetscCall(run_jumps(on_point, on_state, on_settled));
    PetscFunctionReturn(0);
  }
  bool ok;
  if (!resumed_) {
    PetscCall(start(on_point, &ok));
    if (!ok) PetscFunctionReturn(0);
    recorded_.assign(opt_.record.size(), false);
    step_ = last_ds_;
  }
  for (const RecordTarget& t : opt_.record)
    PetscCall(PetscInfo(snes_, "record %s where %s = %g on the %s part\n", t.label.c_str(),
                        to_string(t.quantity), t.value, to_string(t.branch)));
  double& ds = step_;
  while (static_cast<int>(path_.size()) < opt_.max_steps) {
    bool stop;
    PetscCall(stop_by_signal(&stop));
    if (stop) break;
    Candidate c;
    PetscCall(try_step(ds, &c, &ok));
    if (!ok) {
      ds *= 0.5;
      if (ds < opt_.ds_min) {
        diagnosis_ = "step size fell below ds_min = " + std::to_string(opt_.ds_min) +
                     " after u = " + std::to_string(path_.back().u) + ": no converged state beyond it";
        PetscCall(VecCopy(Xk_, X_));
        break;
      }
      continue;
    }
    if (crosses_limit(c) && ds > opt_.limit_ds) {
      PetscCall(PetscInfo(snes_, "step ds %g crosses a limit point: shortened\n", ds));
      ds = std::max(0.25 * ds, opt_.limit_ds);
      continue;
    }
    bool record = false;
    const RecordTarget* target = crossed_target(c);
    if (target) {
      PetscCall(land_on(*target, ds, [this](double s, Candidate* cs, bool* conv) { return try_step(s, cs, conv); },
                        &c, &record));
      if (!record) {  // no landing: retry from a shorter step
        PetscCall(PetscInfo(snes_, "landing on %s failed from ds %g\n", target->label.c_str(), ds));
        ds *= 0.5;
        continue;
      }
    }
    PetscCall(accept_recording(c, record ? target : nullptr, on_point, on_state));
    ds = next_step(ds, c.its, opt_.ds_min);
    PetscCall(locate_minimum());
    // Back below the start on the approach: the corrector turned onto the part already traced
    // (a tangent oriented the wrong way at a sharp limit point). Stop rather than retrace it.
    if (!retracting_ && path_.back().u < u_started_) {
      diagnosis_ = "the path turned back below its start (u = " + std::to_string(path_.back().u) +
                   ") before reaching the turn: a limit point too sharp for the step control";
      break;
    }
    if (turn_reached(path_.back())) {
      retracting_ = true;
      PetscCall(VecScale(T_, -1.0));
      orientation_ = -orientation_;
    } else if (retracting_ && path_.back().stable && path_.back().u <= opt_.u_stop) {
      completed_ = true;
      break;
    }
    if (on_settled) PetscCall(on_settled());
  }
  if (!completed_ && diagnosis_.empty()) diagnosis_ = "max_steps reached";
  PetscFunctionReturn(0);
}

// This rank's x entries of X = [x; u] (join_state: back, with u on the last rank).
static PetscErrorCode split_state(Vec X, PetscInt n_local, std::vector<double>* x) {
  const PetscScalar* a;
  PetscFunctionBeginUser;
  PetscCall(VecGetArrayRead(X, &a));
  x->resize(n_local);
  for (PetscInt i = 0; i < n_local; ++i) (*x)[i] = PetscRealPart(a[i]);
  PetscCall(VecRestoreArrayRead(X, &a));
  PetscFunctionReturn(0);
}

static PetscErrorCode join_state(const std::vector<double>& x, double u, PetscInt n_local, bool has_u, Vec X) {
  PetscScalar* a;
  PetscFunctionBeginUser;
  PetscCall(VecGetArray(X, &a));
  for (PetscInt i = 0; i < n_local; ++i) a[i] = x[i];
  if (has_u) a[n_local] = u;
  PetscCall(VecRestoreArray(X, &a));
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::checkpoint(PathCheckpoint* cp) const {
  PetscFunctionBeginUser;
  cp->path = path_;
  cp->jumps = jumps_;
  cp->recorded = recorded_;
  cp->minima = minima_;
  cp->retracting = retracting_;
  cp->completed = completed_;
  cp->u_started = u_started_;
  cp->orientation = orientation_;
  cp->step = step_;
  cp->tangent = tangent_known_;
  cp->softness = softness_, cp->softness_before = softness_before_;
  PetscCall(split_state(Xk_, n_local_, &cp->x));
  PetscCall(split_state(T_, n_local_, &cp->t));
  PetscCall(get_u(Xk_, &cp->u));
  PetscCall(get_u(T_, &cp->t_u));
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::resume(const PathCheckpoint& cp) {
  PetscFunctionBeginUser;
  PetscCheck(X_, comm_, PETSC_ERR_ORDER, "PathFollower::resume: call setup() first");
  PetscCheck(static_cast<PetscInt>(cp.x.size()) == n_local_ && cp.t.size() == cp.x.size(), PETSC_COMM_SELF,
             PETSC_ERR_ARG_SIZ, "resume: the checkpoint has %d local entries, the system %d", (int)cp.x.size(),
             (int)n_local_);
  // (A run may record more targets than the one that wrote cp, appended after its own: a newer
  // app's; they start unrecorded.)
  PetscCheck(!cp.path.empty() && cp.recorded.size() <= opt_.record.size(), comm_, PETSC_ERR_ARG_WRONG,
             "resume: the checkpoint has no state, or more record targets than this run");
  PetscCheck(cp.step > 0, comm_, PETSC_ERR_ARG_WRONG, "resume: the checkpoint's step must be > 0");
  path_ = cp.path;
  jumps_ = cp.jumps;
  recorded_ = cp.recorded;
  recorded_.resize(opt_.record.size(), false);
  minima_ = cp.minima;
  retracting_ = cp.retracting;
  completed_ = cp.completed;
  u_started_ = cp.u_started;
  orientation_ = cp.orientation;
  step_ = cp.step;
  tangent_known_ = cp.tangent;
  softness_ = cp.softness, softness_before_ = cp.softness_before;
  PetscCall(join_state(cp.x, cp.u, n_local_, rank_ == last_, Xk_));
  PetscCall(join_state(cp.t, cp.t_u, n_local_, rank_ == last_, T_));
  if (opt_.following == PathOptions::Following::jump) PetscCall(relaxation_damping());
  PetscCall(VecCopy(Xk_, X_));
  resumed_ = true;
  PetscFunctionReturn(0);
}

}  // namespace cgc::path
