#pragma once
// Path following for displacement-controlled contact (MODEL.md §3-4): the prescribed
// displacement u becomes an unknown of a bordered system that SNES solves, [R(x,u); c(x,u)] = 0.
// c is either u - u_target (plain displacement control) or, to pass limit points of u, a local
// parametrisation (Rheinboldt): the entry j of X = [x; u] that changes fastest along the path's
// tangent t (from the factored bordered Jacobian) holds its predicted value,
// c = X_j - (X_k + ds t)_j. Near a limit point of u some surface displacement takes over from u,
// so S-shaped P(u) curves are traced with their unstable parts; the bordered row has a single
// entry, so the matrix stays as sparse as the stiffness.
// Candidates for j and the step length ds use a diagonal metric W (the system's weights on x,
// 1 on u) on the deformation: a change of state less the rigid motion of the driven body that
// the change of u implies (the system's initial guess per unit u), so that a body translating
// far from contact counts through u alone and the local deformation at contact is not diluted.
// Stability along the traced path (under displacement control) changes at each limit point of
// u; the physical quasi-static path then jumps at those points to the stable branch at the
// same u. docs/theory.md gives the reasons.
// The tangent is oriented like the secant of the step (steps whose end tangent turns from the
// secant are repeated shorter), and by the sign of the bordered determinant where even a
// shortest step cannot tell. The LU factorisation can be kept across Newton iterations and
// states (reuse_its): docs/performance.md.
// Instead of tracing, the path can be followed as the displacement-controlled experiment goes
// (Following::jump): stable states only, and at a limit point the state relaxes at fixed u to
// the stable state a damped motion reaches (pseudo-transient continuation), reported as a jump.
// Where the traced path is a cascade of small snaps (a coarse surface snapping ring by ring
// onto a strongly adhesive indenter) this avoids tracing every unstable part.
#include <petscsnes.h>

#include <functional>
#include <string>
#include <vector>

#include "cgc/assembly/system.hpp"
#include "cgc/path/options.hpp"
#include "cgc/path/record.hpp"

namespace cgc::path {

class PathFollower {
public:
  using PointCallback = std::function<PetscErrorCode(const PathPoint&)>;
  using StateCallback = std::function<PetscErrorCode(const RecordTarget&, const PathPoint&, Vec x)>;
  using SettledCallback = std::function<PetscErrorCode()>;

  PathFollower(assembly::EquilibriumSystem& system, const PathOptions& options);
  ~PathFollower();
  PathFollower(const PathFollower&) = delete;
  PathFollower& operator=(const PathFollower&) = delete;

  PetscErrorCode setup();
  // Traces the path; every accepted state goes to on_point, recorded states to on_state.
  // Returns normally (with completed() false and a diagnosis) when the step falls below
  // ds_min, max_steps is reached or a stop signal came (cgc/interrupt.hpp); the last
  // converged state stays in state(). on_settled, if given, is called after each accepted
  // state once the follower is ready for the next step: where checkpoint() can be taken.
  PetscErrorCode run(const PointCallback& on_point, const StateCallback& on_state,
                     const SettledCallback& on_settled = nullptr);
  // The follower's state at its last accepted state: in on_settled, or after run() returned.
  PetscErrorCode checkpoint(PathCheckpoint* cp) const;
  // After setup(): the next run() goes on from cp (of the same system and options, on any
  // number of ranks) instead of starting at u_start. max_steps counts cp's states too.
  PetscErrorCode resume(const PathCheckpoint& cp);
  const std::vector<PathPoint>& path() const { return path_; }
  // The local minima of P located between states (PathOptions::minimum_du), in path order;
  // each one's step is that of the state it refines, its newton_its and seconds what locating
  // it took.
  const std::vector<PathPoint>& minima() const { return minima_; }
  bool completed() const { return completed_; }
  const std::string& diagnosis() const { return diagnosis_; }
  double u_started() const { return u_started_; }  // u_start, or where the back-off found a state
  // The jumps of the experiment: found along the traced path (find_jumps), or as they happened
  // (Following::jump; a jump at u_start means no equilibrium near the initial guess there).
  std::vector<Jump> jumps() const;
  Vec state() const { return X_; }  // the last converged [x; u]

private:
  enum class Mode { displacement, local };
  struct Candidate {  // a converged state not yet accepted
    double u = 0;
    assembly::Observation obs;
    int its = 0;
    double seconds = 0;
    bool tangent = false;    // the tangent at the state is in Tc_, unoriented, with:
    double cos_secant = 0;   // its cosine with the secant from the last accepted state
    double det_sign = 0;     // the sign of the bordered determinant (0: unknown)
  };
  static PetscErrorCode form_function(SNES, Vec X, Vec F, void* ctx);
  static PetscErrorCode form_jacobian(SNES, Vec X, Mat J, Mat P, void* ctx);
  static PetscErrorCode converged(SNES snes, PetscInt it, PetscReal xnorm, PetscReal step, PetscReal fnorm,
                                  SNESConvergedReason* reason, void* ctx);
  PetscErrorCode choose_rebuild();
  PetscErrorCode determinant_sign(KSP ksp, double* sign);
  PetscErrorCode function(Vec X, Vec F);
  PetscErrorCode jacobian(Vec X, Mat J);
  PetscErrorCode get_u(Vec X, double* u) const;
  PetscErrorCode set_u(Vec X, double u) const;
  PetscErrorCode observe_state(Vec X, double* u, assembly::Observation* obs);
  PetscErrorCode build_matrix(Vec X);
  PetscErrorCode solve(Vec X, int* its, bool* ok);
  PetscErrorCode control_displacement(double u, Vec guess);
  PetscErrorCode solve_at_u(double u, Vec guess, int* its, bool* ok);
  PetscErrorCode parametrised_step(double ds, int* its, bool* ok);
  PetscErrorCode weighted_norm(Vec d, double* norm) const;
  PetscErrorCode component(Vec X, PetscInt i, double* value) const;
  PetscErrorCode choose_control();
  PetscErrorCode deformation(Vec d, Vec out) const;
  PetscErrorCode metric_dot(Vec a, Vec b, double* out) const;
  PetscErrorCode border_solve(Vec t, bool* ok);
  PetscErrorCode bordered_solve(Vec b, Vec x, bool* ok);
  PetscErrorCode raw_tangent(Candidate* c);
  PetscErrorCode orient_tangent(const Candidate& c);
  PetscErrorCode try_step(double ds, Candidate* c, bool* ok);
  using Step = std::function<PetscErrorCode(double s, Candidate* c, bool* ok)>;
  PetscErrorCode land_on(const RecordTarget& target, double s1, const Step& step, Candidate* c, bool* ok);
  const RecordTarget* crossed_target(const Candidate& c) const;
  PetscErrorCode accept(const Candidate& c, const PointCallback& on_point);
  PetscErrorCode accept_recording(const Candidate& c, const RecordTarget* target, const PointCallback& on_point,
                                  const StateCallback& on_state);
  double next_step(double step, int its, double shortest) const;
  PetscErrorCode start(const PointCallback& on_point, bool* ok);
  PetscErrorCode initial_state(double u, Vec X);
  PetscErrorCode solve_from_guess(double u, Vec guess, const PointCallback& on_point, bool* ok);
  PetscErrorCode split_border(PC pc);
  // Following::jump (src/path_jump.cpp).
  PetscErrorCode run_jumps(const PointCallback& on_point, const StateCallback& on_state,
                           const SettledCallback& on_settled);
  PetscErrorCode start_jumps(const PointCallback& on_point, bool* ok);
  PetscErrorCode relaxation_damping();
  PetscErrorCode static_step(double u, int max_its, Candidate* c, bool* ok);
  PetscErrorCode relax(double u, Vec from, Candidate* c, bool* ok);
  enum class PseudoStep { full, shortened, failed };
  PetscErrorCode pseudo_step(double tau, PseudoStep* outcome);
  PetscErrorCode keep_on_surface(Vec d) const;
  PetscErrorCode stable_state(bool* stable);
  PetscErrorCode record_jump(const PathPoint& from, const Candidate& to);
  PetscErrorCode track_softening(bool smooth);
  double limit_point_distance() const;
  double limit_point_force() const;
  bool turn_reached(const PathPoint& p) const;
  PetscErrorCode stop_by_signal(bool* stop);  // sets the diagnosis (cgc/interrupt.hpp)
  bool crosses_limit(const Candidate& c) const;
  PetscErrorCode locate_minimum();

  assembly::EquilibriumSystem& sys_;
  PathOptions opt_;
  MPI_Comm comm_;
  PetscMPIInt rank_ = 0, last_ = 0;
  PetscInt n_local_ = 0, N_ = 0;  // x dofs on this rank; global index of u
  SNES snes_ = nullptr;
  Mat J_ = nullptr;
  bool rebuild_ = true;  // rebuild the preconditioner at the next Jacobian (reuse_its > 0)
  bool factored_this_step_ = true;  // the preconditioner was built during the last solve()
  PetscInt fresh_its_ = -1;  // linear iterations right after the last rebuild (-1: not yet)
  double orientation_ = 0;  // sign of det[J; t^T] along the path (0: not known yet)
  Vec X_ = nullptr, F_ = nullptr, Xk_ = nullptr, T_ = nullptr, Xpred_ = nullptr, W_ = nullptr;
  Vec D_ = nullptr, D2_ = nullptr;  // work vectors
  Vec Tc_ = nullptr;  // tangent at the candidate state (raw_tangent)
  Vec G_ = nullptr;  // rigid motion of the driven body per unit u (0 at u)
  Vec Xretry_ = nullptr;  // start of a Newton solve, for its retry with a fresh preconditioner
  Vec xview_ = nullptr, rview_ = nullptr;
  // Pseudo-transient damping of relax(): F += damping_ Dmp_ (X - Xanchor_), J += damping_ Dmp_;
  // Dmp_ the stiffness diagonal at the first state (elastic only: the bodies apart) on the
  // contact surface dofs, 0 elsewhere and on u.
  double damping_ = 0;
  Vec Dmp_ = nullptr, Xanchor_ = nullptr, Dw_ = nullptr;
  bool give_up_stalled_ = false;  // converged(): stalled Newton fails (static steps)
  PetscReal last_fnorm_ = 0;
  PetscInt snes_max_its_ = 30;  // SNES's own limits (as set up and by -snes_*), restored after relax()
  PetscReal snes_rtol_ = 1e-8;
  std::vector<Jump> jumps_;  // Following::jump
  bool landing_ = false;     // the next accepted state is where the last jump landed
  PetscLogStage stage_step_ = 0, stage_relax_ = 0, stage_tangent_ = 0;  // -log_view
  Mode mode_ = Mode::displacement;
  bool retracting_ = false;
  double u_started_ = 0;
  double last_ds_ = 0;  // weighted length of the last accepted step
  double step_ = 0;     // the next step: ds (trace) or du (jump)
  bool tangent_known_ = false;  // jump: T_ holds dX/du at the last state
  // jump: the squared least eigenvalue of the stiffness at the last state and at the one before
  // it on the same branch (0: unknown), which extrapolate to the limit point ahead
  // (track_softening, limit_point_distance).
  double softness_ = 0, softness_before_ = 0;
  bool resumed_ = false;        // run() goes on from a checkpoint (resume)
  double u_target_ = 0;
  PetscInt control_ = -1;  // the entry of X held fixed in a local-parametrisation step
  double g_control_ = 0;   // G at that entry
  std::vector<PathPoint> path_;
  std::vector<bool> recorded_;  // per record target
  std::vector<PathPoint> minima_;
  bool completed_ = false;
  std::string diagnosis_;
};

}  // namespace cgc::path
