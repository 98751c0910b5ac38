#include "cgc/path/bordered.hpp"

#include <petscmat.h>
#include <petscpc.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace cgc::path {

namespace {
// The roundoff floor (BorderedSystem::converged): a residual below floor_margin times it has
// converged; a stalled residual above floor_most times -snes_atol is not taken for the floor.
constexpr double floor_margin = 2.0, floor_most = 100.0;

// f() with `view` showing the x part of X's array (read only).
template <class F>
PetscErrorCode viewing_x(Vec X, Vec view, F&& f) {
  const PetscScalar* x;
  PetscFunctionBeginUser;
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(VecPlaceArray(view, x));
  PetscCall(f());
  PetscCall(VecResetArray(view));
  PetscCall(VecRestoreArrayRead(X, &x));
  PetscFunctionReturn(0);
}

// Row N of the bordered matrix, the derivative of the constraint: 1 at the controlled entry
// and -g there at u (the controlled quantity is x_j - u g_j); u alone under displacement
// control. With `values` false it is the pattern of every entry that can become the
// controlled one (those with a metric weight W, and u).
PetscErrorCode constraint_row(Mat J, PetscInt N, Vec W, PetscInt control, double g, bool values) {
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

// SNES's domain errors are logically collective: every rank reports one where any rank found
// it, or the ranks' line searches part ways (one backtracks, the other moves on: a deadlock).
PetscErrorCode on_every_rank(MPI_Comm comm, bool* flag) {
  int mine = *flag ? 1 : 0, any = 0;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Allreduce(&mine, &any, 1, MPI_INT, MPI_LOR, comm));
  *flag = any != 0;
  PetscFunctionReturn(0);
}

// Whether the user gave `option` to this solver (with its prefix).
PetscErrorCode given(SNES snes, const char* option, bool* has) {
  const char* prefix;
  PetscBool found;
  PetscFunctionBeginUser;
  PetscCall(SNESGetOptionsPrefix(snes, &prefix));
  PetscCall(PetscOptionsHasName(nullptr, prefix, option, &found));
  *has = found;
  PetscFunctionReturn(0);
}
}  // namespace

BorderedSystem::BorderedSystem(assembly::EquilibriumSystem& system, int reuse_its, double corrector_atol)
    : sys_(system), reuse_its_(reuse_its), corrector_atol_(corrector_atol) {
  layout_.comm = system.comm();
}

PetscErrorCode BorderedSystem::setup() {
  PetscFunctionBeginUser;
  PetscCall(log_stages(&stages_));
  Vec tmpl = sys_.template_vector();
  PetscCall(BorderedLayout::around(sys_.comm(), tmpl, &layout_));
  PetscCall(layout_.create(&X_));
  for (OwnedVec* v : {&F_, &retry_, &e_N_, &damped_}) PetscCall(VecDuplicate(X_, v->address()));
  PetscCall(layout_.create_x_view(&xview_));
  PetscCall(layout_.create_x_view(&rview_));
  PetscCall(metric_.setup(layout_, sys_));
  PetscCall(create_solver());
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedSystem::create_solver() {
  KSP ksp;
  PC pc;
  PetscFunctionBeginUser;
  PetscCall(SNESCreate(layout_.comm, snes_.address()));
  PetscCall(SNESSetFunction(snes_, F_, form_function, this));
  PetscCall(SNESGetKSP(snes_, &ksp));
  if (reuse_its_ > 0) {
    // An old factorisation is a near-exact preconditioner: GMRES converges in a few iterations,
    // about one order of magnitude each. A Newton step solved to 1e-6 of its residual leaves
    // Newton's convergence as fast as the residual's 1e-5-1e-8 stopping tests can use: on the
    // 3D film (-refine_h 1 -mesh 4, gamma_W = 1000, each state from a fresh factorisation:
    // Strategy::run) the same 127 states, 357 Newton iterations and P to 10 digits, with 3265
    // triangular solves against 5743 at 1e-10 (bench/results/refinement.md); 1e-4 takes two
    // more states. The tangents keep 1e-10 (apply_inverse).
    PetscCall(KSPSetType(ksp, KSPGMRES));
    PetscCall(KSPGMRESSetRestart(ksp, 3 * reuse_its_));
    PetscCall(KSPSetTolerances(ksp, 1e-6, 1e-50, PETSC_DEFAULT, 3 * reuse_its_));
  } else {
    PetscCall(KSPSetType(ksp, KSPPREONLY));
  }
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PCSetType(pc, PCLU));
  PetscCall(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  PetscCall(skip_mumps_scaling());
  // Forces are in E r0^2; the roundoff floor of the assembled residual is about 1e-9 on the
  // scene meshes, so the absolute tolerance sits above it (all overridable with -snes_*).
  PetscCall(SNESSetTolerances(snes_, 1e-8, 1e-10, 1e-12, 30, 100000));
  SNESLineSearch line_search;
  PetscCall(SNESGetLineSearch(snes_, &line_search));
  PetscCall(SNESLineSearchSetType(line_search, SNESLINESEARCHBT));  // (full_steps switches it)
  PetscCall(SNESSetFromOptions(snes_));
  PetscCall(given(snes_, "-snes_linesearch_type", &user_line_search_));
  PetscCall(given(snes_, "-snes_atol", &user_atol_));
  PetscCall(set_convergence_test());
  PetscCall(SNESGetTolerances(snes_, &snes_atol_, &snes_rtol_, nullptr, &snes_max_its_, nullptr));
  PetscBool split;
  PetscCall(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCFIELDSPLIT, &split));
  if (split) PetscCall(split_border(pc));
  PetscFunctionReturn(0);
}

// MUMPS' scaling of rows and columns (ICNTL(8), automatic by default) took a sixth of each
// numeric factorisation on the sphere scene, where without it the run took the same Newton
// iterations to the same forces (docs/performance.md): the bordered matrix is assembled in one
// set of units (stiffnesses in E r0, the constraint row's entries 1) and MUMPS' threshold
// pivoting stays on. So it is off unless -mat_mumps_icntl_8 is given, set in the options
// database, where PETSc's MUMPS interface reads the controls at each symbolic factorisation.
PetscErrorCode BorderedSystem::skip_mumps_scaling() {
  const char* prefix;
  bool user_scaling = false;
  PetscFunctionBeginUser;
  PetscCall(given(snes_, "-mat_mumps_icntl_8", &user_scaling));
  if (user_scaling) PetscFunctionReturn(0);
  PetscCall(SNESGetOptionsPrefix(snes_, &prefix));
  const std::string name = std::string("-") + (prefix ? prefix : "") + "mat_mumps_icntl_8";
  PetscCall(PetscOptionsSetValue(nullptr, name.c_str(), "0"));
  // Ours, not the user's: queried here so that a run which factorises nothing (resumed at its
  // max_steps) is not warned that it went unused.
  PetscBool set;
  PetscCall(PetscOptionsHasName(nullptr, nullptr, name.c_str(), &set));
  PetscFunctionReturn(0);
}

// The default test, and the give-up of a stalled Newton (converged); a user's
// -snes_convergence_test takes the place of both.
PetscErrorCode BorderedSystem::set_convergence_test() {
  bool user_test = false;
  PetscFunctionBeginUser;
  PetscCall(given(snes_, "-snes_convergence_test", &user_test));
  if (!user_test) PetscCall(SNESSetConvergenceTest(snes_, converged, this, nullptr));
  PetscFunctionReturn(0);
}

// For -pc_type fieldsplit: the path parameter u as split "u" (first: its row is the path
// constraint, which in displacement control fixes u outright) and the displacements as split
// "x", carrying the system's near-nullspace for an algebraic multigrid on the stiffness.
PetscErrorCode BorderedSystem::split_border(PC pc) {
  PetscInt start;
  OwnedIS is_u, is_x;
  OwnedNullSpace modes;
  PetscFunctionBeginUser;
  PetscCall(VecGetOwnershipRange(X_, &start, nullptr));
  PetscCall(ISCreateStride(layout_.comm, layout_.holds_u() ? 1 : 0, layout_.N, 1, is_u.address()));
  PetscCall(ISCreateStride(layout_.comm, layout_.n_local, start, 1, is_x.address()));
  PetscCall(sys_.near_nullspace(modes.address()));
  if (modes) PetscCall(PetscObjectCompose(reinterpret_cast<PetscObject>(is_x.get()), "nearnullspace",
                                          reinterpret_cast<PetscObject>(modes.get())));
  PetscCall(PCFieldSplitSetIS(pc, "u", is_u));
  PetscCall(PCFieldSplitSetIS(pc, "x", is_x));
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedSystem::duplicate(OwnedVec* v) const {
  PetscFunctionBeginUser;
  PetscCall(VecDuplicate(X_, v->address()));
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedSystem::form_function(SNES, Vec X, Vec F, void* ctx) {
  return static_cast<BorderedSystem*>(ctx)->function(X, F);
}

PetscErrorCode BorderedSystem::form_jacobian(SNES, Vec X, Mat J, Mat, void* ctx) {
  auto* self = static_cast<BorderedSystem*>(ctx);
  PetscFunctionBeginUser;
  PetscCall(self->jacobian(X, J));
  if (self->reuse_its_ > 0) PetscCall(self->choose_rebuild());
  PetscFunctionReturn(0);
}

// SNES consults the lag right after the Jacobian callback: -2 rebuilds the preconditioner once,
// -1 keeps it. It is kept while GMRES needs at most reuse_its iterations more than it did right
// after the last rebuild (an approximate factorisation, e.g. block low-rank, needs a few anyway).
PetscErrorCode BorderedSystem::choose_rebuild() {
  KSP ksp;
  PetscInt its;
  PetscFunctionBeginUser;
  PetscCall(SNESGetKSP(snes_, &ksp));
  PetscCall(KSPGetIterationNumber(ksp, &its));
  if (fresh_its_ < 0) fresh_its_ = its;
  if (its > fresh_its_ + reuse_its_) rebuild_ = true;
  PetscCall(SNESSetLagPreconditioner(snes_, rebuild_ ? -2 : -1));
  if (rebuild_) fresh_its_ = -1, factored_this_step_ = true;
  rebuild_ = false;
  PetscFunctionReturn(0);
}

// SNES's own test, and with give_up_stalled (the static steps of Following::jump) Newton gives
// up once it stalls (stalled()): a residual that falls by less than half per iteration is not
// converging quadratically, and the step is repeated shorter or jumps anyway, so the iterations
// up to max_iterations would be spent for nothing.
// With the floor on, a residual within floor_margin of the roundoff floor converges too: the
// floor is the residual of solves that ended at SNES's step tolerance above its absolute one
// (their corrections at roundoff, the residual no longer falling). On large meshes of nearly
// incompressible bodies it lies above -snes_atol (4-5e-8 E r0^2 on the sphere scene's default
// mesh: the bulk modulus times roundoff of the dilatation, times the outer cells' volumes), and
// without it Newton spends one or two iterations per state at it. Full steps (full_steps) have
// no line search to fail where the residual meets the floor: a full step that does not lower a
// residual already within floor_most of -snes_atol ends the solve, and solve() goes on from the
// iterate before it with the backtracking line search (backtrack_from_stall).
PetscErrorCode BorderedSystem::converged(SNES snes, PetscInt it, PetscReal xnorm, PetscReal step, PetscReal fnorm,
                                         SNESConvergedReason* reason, void* ctx) {
  auto* self = static_cast<BorderedSystem*>(ctx);
  PetscFunctionBeginUser;
  PetscCall(SNESConvergedDefault(snes, it, xnorm, step, fnorm, reason, nullptr));
  if (*reason == SNES_CONVERGED_ITERATING && self->give_up_stalled_ && self->stalled(it, fnorm))
    *reason = SNES_DIVERGED_DTOL;
  if (self->use_floor_) {
    if (*reason == SNES_CONVERGED_ITERATING && it > 0 && fnorm < floor_margin * self->floor_)
      *reason = SNES_CONVERGED_FNORM_ABS;
    const bool undecided = *reason == SNES_CONVERGED_ITERATING || *reason == SNES_CONVERGED_SNORM_RELATIVE;
    if (undecided && self->full_steps_ && it > 0 && fnorm >= self->last_fnorm_ && fnorm < floor_most * self->snes_atol_) {
      self->full_step_stalled_ = true;
      *reason = SNES_DIVERGED_LINE_SEARCH;
    }
    if (*reason == SNES_CONVERGED_SNORM_RELATIVE && fnorm > self->snes_atol_ && fnorm < floor_most * self->snes_atol_)
      self->floor_ = std::max(self->floor_, static_cast<double>(fnorm));
  }
  self->last_fnorm_ = fnorm;
  if (it == 0) self->first_fnorm_ = fnorm;
  PetscFunctionReturn(0);
}

// Stalled: from the third iteration on, one that lowered the residual by less than half; at the
// second, where both did. Measured on the static steps of the cone's and the refined 3D film's
// gamma_W = 2.17 runs (-info): of 320 steps that failed, 255 had fallen by less than half in
// both of their first two iterations; of 270 solves that converged in three or more, one had
// (the cone: 0.89 and 0.79, then converging in six), so the second test saves an iteration at
// most failed steps and costs a halving rarely.
bool BorderedSystem::stalled(PetscInt it, PetscReal fnorm) const {
  const bool slow = fnorm > 0.5 * last_fnorm_;
  if (it == 2) return slow && last_fnorm_ > 0.5 * first_fnorm_;
  return it >= 3 && slow;
}

// A line search that cannot lower a residual within floor_most of -snes_atol has met the
// roundoff floor before it was learned (the first solves of a run, where SNES's step test did not
// end them: small strain at nu = 0.499 stalls at 4e-8 E r0^2 with atol 1e-8): the residual of the
// state it left is the floor.
PetscErrorCode BorderedSystem::accept_at_floor(SNESConvergedReason* reason) {
  Vec F;
  PetscReal fnorm;
  PetscFunctionBeginUser;
  PetscCall(SNESGetFunction(snes_, &F, nullptr, nullptr));
  PetscCall(SNESComputeFunction(snes_, X_, F));
  PetscCall(VecNorm(F, NORM_2, &fnorm));
  if (fnorm > snes_atol_ && fnorm < floor_most * snes_atol_) {
    floor_ = std::max(floor_, static_cast<double>(fnorm));
    *reason = SNES_CONVERGED_FNORM_ABS;
  }
  PetscFunctionReturn(0);
}

// c(X): u - u_target, or the held entry of the deformation less its predicted value.
PetscErrorCode BorderedSystem::constraint(Vec X, double u, double* c) {
  PetscFunctionBeginUser;
  if (mode_ == Mode::displacement) {
    *c = u - held_;
    PetscFunctionReturn(0);
  }
  double x_j;
  PetscCall(layout_.component(X, control_, &x_j));
  *c = control_ == layout_.N ? x_j - held_ : (x_j - u * g_control_) - held_;
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedSystem::function(Vec X, Vec F) {
  bool defined;
  PetscFunctionBeginUser;
  PetscCall(residual(X, F, &defined));
  if (damping_ > 0) {
    PetscCall(VecWAXPY(damped_, -1.0, anchor_, X));
    PetscCall(VecPointwiseMult(damped_, damped_, damping_weights_));
    PetscCall(VecAXPY(F, damping_, damped_));
  }
  if (!defined) PetscCall(SNESSetFunctionDomainError(snes_));
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedSystem::residual(Vec X, Vec F, bool* defined) {
  double u, c;
  bool domain_error = false;
  const PetscScalar* x;
  PetscScalar* f;
  PetscFunctionBeginUser;
  PetscCall(layout_.get_u(X, &u));
  PetscCall(constraint(X, u, &c));
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(VecGetArray(F, &f));
  PetscCall(VecPlaceArray(xview_, x));
  PetscCall(VecPlaceArray(rview_, f));
  PetscCall(sys_.residual(xview_, u, rview_, &domain_error));
  PetscCall(VecResetArray(xview_));
  PetscCall(VecResetArray(rview_));
  if (layout_.holds_u()) f[layout_.n_local] = c;
  PetscCall(VecRestoreArray(F, &f));
  PetscCall(VecRestoreArrayRead(X, &x));
  PetscCall(on_every_rank(layout_.comm, &domain_error));
  *defined = !domain_error;
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedSystem::jacobian(Vec X, Mat J) {
  double u;
  bool domain_error = false;
  const PetscInt N = layout_.N;
  PetscFunctionBeginUser;
  PetscCall(layout_.get_u(X, &u));
  PetscCall(MatZeroEntries(J));
  PetscCall(viewing_x(X, xview_, [&] { return sys_.jacobian(xview_, u, J, N, &domain_error); }));
  PetscCall(constraint_row(J, N, metric_.weights(), mode_ == Mode::displacement ? N : control_, g_control_, true));
  PetscCall(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
  if (damping_ > 0) {
    PetscCall(VecAXPBY(damped_, damping_, 0.0, damping_weights_));
    PetscCall(MatDiagonalSet(J, damped_, ADD_VALUES));
  }
  PetscCall(on_every_rank(layout_.comm, &domain_error));
  if (domain_error) PetscCall(SNESSetJacobianDomainError(snes_));
  PetscFunctionReturn(0);
}

// The Jacobian's pattern from the contact pairs of the first state; pairs that appear later add
// their entries as they come (the factorisation's symbolic phase reruns only then).
PetscErrorCode BorderedSystem::build_matrix(Vec X) {
  double u;
  OwnedMat pre;
  PetscInt n;
  const PetscInt N = layout_.N;
  PetscFunctionBeginUser;
  PetscCall(layout_.get_u(X, &u));
  PetscCall(VecGetLocalSize(X, &n));
  PetscCall(MatCreate(layout_.comm, pre.address()));
  PetscCall(MatSetType(pre, MATPREALLOCATOR));
  PetscCall(MatSetSizes(pre, n, n, N + 1, N + 1));
  PetscCall(MatSetUp(pre));
  PetscCall(viewing_x(X, xview_, [&] { return sys_.pattern(xview_, u, pre, N); }));
  PetscCall(constraint_row(pre, N, metric_.weights(), N, 0.0, false));
  PetscCall(MatAssemblyBegin(pre, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(pre, MAT_FINAL_ASSEMBLY));
  PetscCall(MatCreate(layout_.comm, J_.address()));
  PetscCall(MatSetType(J_, MATAIJ));
  PetscCall(MatSetSizes(J_, n, n, N + 1, N + 1));
  PetscCall(MatPreallocatorPreallocate(pre, PETSC_TRUE, J_));
  PetscCall(MatSetOption(J_, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_FALSE));
  PetscCall(SNESSetJacobian(snes_, J_, J_, form_jacobian, this));
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedSystem::solve(int* its, bool* ok) {
  SNESConvergedReason reason;
  PetscInt n;
  PetscFunctionBeginUser;
  if (!J_) PetscCall(build_matrix(X_));
  factored_this_step_ = reuse_its_ == 0;
  full_step_stalled_ = false;
  if (reuse_its_ > 0) PetscCall(VecCopy(X_, retry_));
  PetscCall(SNESSolve(snes_, nullptr, X_));
  PetscCall(SNESGetConvergedReason(snes_, &reason));
  if (reason == SNES_DIVERGED_LINEAR_SOLVE && reuse_its_ > 0) {
    // The kept preconditioner no longer serves this Jacobian: once more with a fresh one.
    rebuild_ = true;
    PetscCall(VecCopy(retry_, X_));
    PetscCall(SNESSolve(snes_, nullptr, X_));
    PetscCall(SNESGetConvergedReason(snes_, &reason));
  }
  PetscInt its_before = 0;
  if (full_step_stalled_) PetscCall(backtrack_from_stall(&reason, &its_before));
  if (reason == SNES_DIVERGED_LINE_SEARCH && use_floor_) PetscCall(accept_at_floor(&reason));
  PetscCall(SNESGetIterationNumber(snes_, &n));
  *its = static_cast<int>(its_before + n);
  *ok = reason > 0;
  PetscFunctionReturn(0);
}

// A full step stalled near the roundoff floor (converged()): back to the iterate before it (X +
// Y: the basic line search took X - Y) and on from there, within the iterations left, with the
// backtracking line search, which meets the floor as every other solve does (its line search
// fails there, accept_at_floor). The residual at the prediction stays the first solve's.
PetscErrorCode BorderedSystem::backtrack_from_stall(SNESConvergedReason* reason, PetscInt* its_before) {
  Vec update;
  PetscInt max_its;
  const double first = first_fnorm_;
  PetscFunctionBeginUser;
  PetscCall(SNESGetIterationNumber(snes_, its_before));
  PetscCall(SNESGetSolutionUpdate(snes_, &update));
  PetscCall(VecAXPY(X_, 1.0, update));
  PetscCall(SNESGetTolerances(snes_, nullptr, nullptr, nullptr, &max_its, nullptr));
  PetscCall(limit_iterations(std::max<PetscInt>(1, max_its - *its_before)));
  PetscCall(full_steps(false));
  PetscCall(SNESSolve(snes_, nullptr, X_));
  PetscCall(full_steps(true));
  PetscCall(limit_iterations(max_its));
  PetscCall(SNESGetConvergedReason(snes_, reason));
  first_fnorm_ = first;
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedSystem::control_displacement(double u, Vec guess) {
  PetscFunctionBeginUser;
  mode_ = Mode::displacement;
  held_ = u;
  control_ = layout_.N;
  g_control_ = 0;
  PetscCall(VecCopy(guess, X_));
  PetscCall(layout_.set_u(X_, u));
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedSystem::control_locally(Vec t, Vec prediction) {
  double pred_j, pred_u;
  PetscFunctionBeginUser;
  mode_ = Mode::local;
  PetscCall(metric_.fastest_entry(t, &control_, &g_control_));
  PetscCall(layout_.component(prediction, control_, &pred_j));
  PetscCall(layout_.component(prediction, layout_.N, &pred_u));
  held_ = control_ == layout_.N ? pred_j : pred_j - pred_u * g_control_;
  PetscCall(VecCopy(prediction, X_));
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedSystem::solve_at_u(double u, Vec guess, int* its, bool* ok) {
  PetscFunctionBeginUser;
  PetscCall(control_displacement(u, guess));
  PetscCall(solve(its, ok));
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedSystem::initial_state(double u, Vec X) {
  PetscScalar* g;
  PetscFunctionBeginUser;
  PetscCall(VecGetArray(X, &g));
  PetscCall(VecPlaceArray(xview_, g));
  PetscCall(sys_.initial_guess(u, xview_));
  PetscCall(VecResetArray(xview_));
  PetscCall(VecRestoreArray(X, &g));
  PetscCall(layout_.set_u(X, u));
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedSystem::observe(Vec X, double* u, assembly::Observation* obs) {
  PetscFunctionBeginUser;
  PetscCall(layout_.get_u(X, u));
  PetscCall(viewing_x(X, xview_, [&] { return sys_.observe(xview_, *u, obs); }));
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedSystem::tangent(Vec t, bool* ok) {
  PetscFunctionBeginUser;
  PetscCall(VecZeroEntries(e_N_));
  PetscCall(layout_.set_u(e_N_, 1.0));
  PetscCall(apply_inverse(e_N_, t, ok));
  PetscFunctionReturn(0);
}

// The tangent places the next state (a Newton step's error is undone by the next iteration, a
// tangent's is not): it is solved to 1e-10 whatever the Newton steps' tolerance, so that the
// states it places do not move with the kept factorisation it is solved on (docs/performance.md).
PetscErrorCode BorderedSystem::apply_inverse(Vec b, Vec x, bool* ok) {
  KSP ksp;
  KSPConvergedReason reason;
  PetscReal norm, rtol, abstol, dtol;
  PetscInt max_its;
  PetscFunctionBeginUser;
  PetscCall(PetscLogStagePush(stages_.tangent));
  PetscCall(SNESGetKSP(snes_, &ksp));
  PetscCall(KSPGetTolerances(ksp, &rtol, &abstol, &dtol, &max_its));
  PetscCall(KSPSetTolerances(ksp, std::min(rtol, 1e-10), abstol, dtol, max_its));
  PetscCall(KSPSolve(ksp, b, x));
  PetscCall(KSPSetTolerances(ksp, rtol, abstol, dtol, max_its));
  PetscCall(KSPGetConvergedReason(ksp, &reason));
  PetscCall(VecNorm(x, NORM_2, &norm));
  *ok = reason > 0 && std::isfinite(norm);
  PetscCall(PetscLogStagePop());
  PetscFunctionReturn(0);
}

// MUMPS computes the determinant (ICNTL(33)) from the factorisations after the first.
PetscErrorCode BorderedSystem::determinant_sign(double* sign) {
  KSP ksp;
  PC pc;
  PetscBool lu;
  MatSolverType type;
  Mat F;
  PetscInt wanted;
  PetscFunctionBeginUser;
  *sign = 0;
  if (!factored_this_step_) PetscFunctionReturn(0);  // a kept factorisation: another state's sign
  PetscCall(SNESGetKSP(snes_, &ksp));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PetscObjectTypeCompare(reinterpret_cast<PetscObject>(pc), PCLU, &lu));
  if (!lu) PetscFunctionReturn(0);
  PetscCall(PCFactorGetMatSolverType(pc, &type));
  if (!type || std::string(type) != MATSOLVERMUMPS) PetscFunctionReturn(0);
  PetscCall(PCFactorGetMatrix(pc, &F));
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

PetscErrorCode BorderedSystem::stable(bool* stable) {
  double sign;
  PetscFunctionBeginUser;
  PetscCall(determinant_sign(&sign));
  *stable = sign >= 0;
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedSystem::stiffness_diagonal(double u, Vec at, Vec diagonal) {
  PetscFunctionBeginUser;
  if (!J_) PetscCall(build_matrix(at));
  PetscCall(control_displacement(u, at));
  PetscCall(jacobian(at, J_));
  PetscCall(MatGetDiagonal(J_, diagonal));
  PetscFunctionReturn(0);
}

void BorderedSystem::damp(double coefficient, Vec weights, Vec anchor) {
  damping_ = coefficient;
  damping_weights_ = weights;
  anchor_ = anchor;
}

// A corrector that starts near the path and needs the backtracking line search has left its
// branch, and is repeated shorter whatever the line search does; backtracking costs residual
// evaluations at every iteration even where it takes the full step (about a third more
// residuals on the sphere scene: bench/results/path_control.md). A solve from a guess far from
// equilibrium (the start, the experiment's static steps and relaxations) needs it.
PetscErrorCode BorderedSystem::full_steps(bool on) {
  SNESLineSearch line_search;
  PetscFunctionBeginUser;
  if (user_line_search_ || on == full_steps_) PetscFunctionReturn(0);
  PetscCall(SNESGetLineSearch(snes_, &line_search));
  PetscCall(SNESLineSearchSetType(line_search, on ? SNESLINESEARCHBASIC : SNESLINESEARCHBT));
  full_steps_ = on;
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedSystem::corrector_tolerance(bool on) {
  PetscFunctionBeginUser;
  const double atol = on && !user_atol_ ? corrector_atol_ : snes_atol_;
  PetscCall(SNESSetTolerances(snes_, atol, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT));
  PetscFunctionReturn(0);
}

PetscErrorCode BorderedSystem::limit_iterations(PetscInt max_its) {
  PetscFunctionBeginUser;
  PetscCall(SNESSetTolerances(snes_, PETSC_DEFAULT, snes_rtol_, PETSC_DEFAULT, max_its, PETSC_DEFAULT));
  PetscFunctionReturn(0);
}

}  // namespace cgc::path
