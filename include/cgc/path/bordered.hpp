#pragma once
// The bordered system that SNES solves for the path, [R(x, u); c(x, u)] = 0: the prescribed
// displacement u is an unknown beside x (cgc/path/follower.hpp). c is displacement control,
// c = u - u_target, or a local parametrisation, c = X_j - (prediction)_j on the deformation
// (cgc/path/metric.hpp) with j the entry of the tangent that changes fastest; its row of the
// Jacobian has a single entry (two on the deformation), so the matrix stays as sparse as the
// stiffness. Here too the solver policy: the LU factorisation kept across Newton iterations and
// states while GMRES on it needs few iterations (PathOptions::reuse_its), the sign of the
// bordered determinant where MUMPS factored it, the solves with the last Jacobian (tangents),
// and the damping of a pseudo-transient relaxation.
#include <petscsnes.h>

#include "cgc/assembly/system.hpp"
#include "cgc/core/owned.hpp"
#include "cgc/path/layout.hpp"
#include "cgc/path/metric.hpp"
#include "cgc/path/stages.hpp"

namespace cgc::path {

class BorderedSystem {
public:
  // corrector_atol: the absolute tolerance of the trace's correctors (PathOptions).
  BorderedSystem(assembly::EquilibriumSystem& system, int reuse_its, double corrector_atol);
  BorderedSystem(const BorderedSystem&) = delete;
  BorderedSystem& operator=(const BorderedSystem&) = delete;

  PetscErrorCode setup();  // collective; the solver takes the -snes_*, -ksp_*, -pc_* options
  bool set_up() const { return static_cast<bool>(X_); }
  const BorderedLayout& layout() const { return layout_; }
  Metric& metric() { return metric_; }
  const LogStages& stages() const { return stages_; }
  SNES snes() const { return snes_; }
  // The iterate of the solves, [x; u]: the converged state after a solve that converged.
  Vec state() const { return X_; }
  PetscErrorCode duplicate(OwnedVec* v) const;

  // Displacement control at u; the iterate starts from `guess` at u.
  PetscErrorCode control_displacement(double u, Vec guess);
  // Local parametrisation: the entry of t's deformation that changes fastest is held at its
  // value in `prediction`, where the iterate starts.
  PetscErrorCode control_locally(Vec t, Vec prediction);
  PetscInt control() const { return control_; }  // the entry the constraint holds (N: u)

  // Newton on the iterate from its value; whether it converged, in how many iterations.
  PetscErrorCode solve(int* its, bool* ok);
  PetscErrorCode solve_at_u(double u, Vec guess, int* its, bool* ok);
  // X = the system's initial guess at u.
  PetscErrorCode initial_state(double u, Vec X);
  PetscErrorCode observe(Vec X, double* u, assembly::Observation* obs);
  // F = [R(x, u); c(x, u)] at X, without the damping; false in *defined where an element of X
  // is inverted (F is then not meaningful).
  PetscErrorCode residual(Vec X, Vec F, bool* defined);

  // With the bordered Jacobian A of the last Newton iterate (its factorisation, or GMRES on a
  // kept one), stage "cgc tangent": t = A^-1 e_N, the path's tangent (dR = 0 along it, the
  // constraint row fixes c.t = 1; dX/du under displacement control), and x = A^-1 b. False in
  // *ok where the solve fails or is not finite.
  PetscErrorCode tangent(Vec t, bool* ok);
  PetscErrorCode apply_inverse(Vec b, Vec x, bool* ok);
  // The sign of det A where the last solve factored A with MUMPS, else 0.
  PetscErrorCode determinant_sign(double* sign);
  // Stable under displacement control: det K > 0, which is det A (its constraint row is e_N).
  // Known where the solve factored A; elsewhere assumed, for a short step from a stable state.
  PetscErrorCode stable(bool* stable);

  // For relaxations: the diagonal of the Jacobian at `at` under displacement control at u.
  PetscErrorCode stiffness_diagonal(double u, Vec at, Vec diagonal);
  // While coefficient > 0: F += coefficient weights (X - anchor), J += coefficient weights.
  // The vectors stay the caller's.
  void damp(double coefficient, Vec weights, Vec anchor);
  // A Newton that stalls gives up (converged()).
  void give_up_stalled(bool on) { give_up_stalled_ = on; }
  // Full Newton steps (PETSc's basic line search) where the iterate starts near the path (the
  // trace's correctors), else the backtracking line search; a -snes_linesearch_type given
  // holds for every solve.
  PetscErrorCode full_steps(bool on);
  // The corrector's absolute tolerance (PathOptions::corrector_atol) for the solves to come,
  // or SNES's own (-snes_atol, 1e-8 unless given) again.
  PetscErrorCode corrector_tolerance(bool on);
  // Newton converges at the residual's roundoff floor, as earlier solves met it (converged());
  // the floor so far (0: not met), for a checkpoint, and set back from one.
  void converge_at_floor(bool on) { use_floor_ = on; }
  double residual_floor() const { return floor_; }
  // The residual norm the last solve started from (at its prediction).
  double first_residual() const { return first_fnorm_; }
  void set_residual_floor(double floor) { floor_ = floor; }
  void refactor_next() { rebuild_ = true; }  // the next Jacobian is factored afresh
  // SNES's iteration limit (its relative tolerance as set up); max_iterations(): as set up.
  PetscErrorCode limit_iterations(PetscInt max_its);
  PetscInt max_iterations() const { return snes_max_its_; }

private:
  enum class Mode { displacement, local };
  static PetscErrorCode form_function(SNES, Vec X, Vec F, void* ctx);
  static PetscErrorCode form_jacobian(SNES, Vec X, Mat J, Mat P, void* ctx);
  PetscErrorCode accept_at_floor(SNESConvergedReason* reason);
  PetscErrorCode backtrack_from_stall(SNESConvergedReason* reason, PetscInt* its_before);
  bool stalled(PetscInt it, PetscReal fnorm) const;  // (converged(), give_up_stalled)
  static PetscErrorCode converged(SNES snes, PetscInt it, PetscReal xnorm, PetscReal step, PetscReal fnorm,
                                  SNESConvergedReason* reason, void* ctx);
  PetscErrorCode create_solver();
  PetscErrorCode set_convergence_test();
  PetscErrorCode skip_mumps_scaling();
  PetscErrorCode split_border(PC pc);
  PetscErrorCode function(Vec X, Vec F);
  PetscErrorCode constraint(Vec X, double u, double* c);
  PetscErrorCode jacobian(Vec X, Mat J);
  PetscErrorCode build_matrix(Vec X);
  PetscErrorCode choose_rebuild();

  assembly::EquilibriumSystem& sys_;
  const int reuse_its_;
  const double corrector_atol_;
  bool user_atol_ = false;  // -snes_atol given: it holds for every solve
  BorderedLayout layout_;
  Metric metric_;
  LogStages stages_;
  OwnedSNES snes_;
  OwnedMat J_;
  OwnedVec X_, F_;
  OwnedVec xview_, rview_;  // the x parts of X and F, for the system
  OwnedVec retry_;  // start of a Newton solve, for its retry with a fresh preconditioner
  OwnedVec e_N_, damped_;  // right-hand side of tangent(); the damping term
  // The constraint: the entry held (N: u), G there, and the value held (u_target, or the
  // prediction's, on the deformation but for u).
  Mode mode_ = Mode::displacement;
  PetscInt control_ = -1;
  double g_control_ = 0, held_ = 0;
  // Factorisation reuse (reuse_its > 0).
  bool rebuild_ = true;  // rebuild the preconditioner at the next Jacobian
  bool factored_this_step_ = true;  // the preconditioner was built during the last solve()
  PetscInt fresh_its_ = -1;  // linear iterations right after the last rebuild (-1: not yet)
  double damping_ = 0;
  Vec damping_weights_ = nullptr, anchor_ = nullptr;  // (not owned)
  bool give_up_stalled_ = false;
  bool full_steps_ = false, user_line_search_ = false;
  bool full_step_stalled_ = false;  // the last solve's full step met the floor (converged())
  PetscReal last_fnorm_ = 0, first_fnorm_ = 0;
  PetscInt snes_max_its_ = 30;  // SNES's own limits (as set up and by -snes_*)
  PetscReal snes_rtol_ = 1e-8, snes_atol_ = 1e-8;
  bool use_floor_ = false;
  double floor_ = 0;
};

}  // namespace cgc::path
