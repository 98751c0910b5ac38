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
#include <limits>
#include <string>
#include <vector>

#include "cgc/assembly/system.hpp"

namespace cgc::path {

// A state to record on approach: where `quantity` reaches `value` on the chosen part of the path.
struct RecordTarget {
  enum class Quantity { u, a, P };
  enum class Branch { any, stable, unstable };
  Quantity quantity = Quantity::a;
  double value = 0;
  Branch branch = Branch::any;
  std::string label;
};

struct PathOptions {
  enum class Following { trace, jump };
  Following following = Following::trace;
  double u_start = -2.0;      // first state (bodies apart), in r0
  // Where no equilibrium exists at u_start (strong adhesion: the surfaces jump together at
  // once), the path starts further back, u_start - k start_backoff for k = 1..max_backoff; the
  // experiment starting at u_start then jumps at once, which the traced path shows. 0: off.
  double start_backoff = 0.0;
  int max_backoff = 10;
  double du_first = 0.05;     // first step in u, in r0
  double ds_max = 0.25;       // largest step, in the metric W (jump: in u, r0)
  double ds_min = 1e-5;       // below this the run stops with a diagnosis
  double growth = 1.5;        // step growth after an easy step
  int easy_iterations = 4;    // Newton iterations that count as easy (the step grows) ...
  int max_iterations = 10;    // ... and beyond which a step is repeated shorter (halved
                              // already above easy + 3)
  int max_steps = 5000;
  // A step across a limit point of u is repeated shorter until it is at most this long, so
  // that jumps are located to about limit_ds^2 times the path's curvature there.
  double limit_ds = 0.01;
  // Jump: a step that finds no stable state is repeated shorter down to jump_du (r0); below
  // it the state jumps, so limit points are located to jump_du in u.
  double jump_du = 1e-3;
  // A step is repeated shorter when its secant turns from the tangent by more than
  // acos(turn_cos) (25 degrees): it keeps the steps short where the path bends sharply.
  double turn_cos = 0.9;
  double a_turn = 0.0;        // approach until a >= a_turn (0: until u >= u_turn)
  double u_turn = 1e300;
  double u_stop = -2.0;       // retraction ends at u <= u_stop on a stable branch
  std::vector<RecordTarget> record;  // states to record on approach
  double record_tol = 1e-4;   // tolerance of their values (absolute: r0, or E r0^2 for P)
  bool progress = true;       // print a line per accepted state
  // Linear solves: 0 factors the Jacobian at every Newton iteration (LU, KSPPREONLY). K > 0
  // keeps the preconditioner (the LU of an earlier Jacobian, or whatever -pc_type builds) as
  // long as GMRES on the current Jacobian needs at most K iterations, and rebuilds it at the
  // next Jacobian otherwise, or at once when a linear solve fails.
  int reuse_its = 0;
  // Each local minimum of P that three successive states bracket on one smooth stretch of the
  // path (u monotone, no jump between them: the most attractive force before contact, a
  // pull-off without a jump) is located to this tolerance in u (r0) by solves at fixed u
  // (BracketedMinimum, cgc/minimum.hpp), so that it does not depend on where the states fell.
  // 0: off.
  double minimum_du = 0;

  void validate() const;      // throws std::invalid_argument naming the option
};

// "trace" or "jump" (the option -path); throws std::invalid_argument naming -path otherwise.
PathOptions::Following following_from_name(const std::string& name);

// Reads the path options every app offers (-ds_max, -ds_min, -max_steps, -reuse_its, -path,
// -jump_du, -minimum_du) into p, inside the caller's PetscOptionsBegin/End block; p's values are the defaults.
PetscErrorCode read_path_options(PetscOptionItems* PetscOptionsObject, MPI_Comm comm, PathOptions* p);

struct PathPoint {
  int step = 0;
  double u = 0, P = 0, a = 0;
  int newton_its = 0;
  double seconds = 0;
  bool retracting = false;
  bool stable = true;
  bool landed = false;  // reached by a jump from the previous state (Following::jump)
  // approach / approach-unstable / retract / retract-unstable; approach-jump / retract-jump for
  // the (stable) state a jump landed on.
  std::string branch() const;
};

// A jump of the displacement-controlled experiment: at the limit point u the state leaves
// (P_from, a_from) for the stable state at the same u (P_to, a_to). P_limit: P at the limit
// point itself, extrapolated from the states before it along their softening (Following::jump;
// NaN where the last two states do not extrapolate to a limit point within reach).
struct Jump {
  std::string kind;  // "jump-in" (approach) or "pull-off" (retraction)
  double u = 0, P_from = 0, a_from = 0, P_to = 0, a_to = 0;
  double P_limit = std::numeric_limits<double>::quiet_NaN();
  bool landed = false;  // false if the traced path never came back to u on a stable branch
};

// Limit points of u along a traced path and where the experiment lands after each.
std::vector<Jump> find_jumps(const std::vector<PathPoint>& path);

// Where a follower stands after an accepted state, to go on from there in another run
// (PathFollower::checkpoint and resume; cgc/checkpoint.hpp saves it to a file): the states and
// jumps so far, the step control, and the last state and tangent. x and t are this rank's
// part of them in the system's layout (template_vector), their u entries beside.
struct PathCheckpoint {
  std::vector<PathPoint> path;
  std::vector<Jump> jumps;     // Following::jump
  std::vector<bool> recorded;  // per record target
  std::vector<PathPoint> minima;  // located so far (PathOptions::minimum_du)
  bool retracting = false;
  bool completed = false;
  double u_started = 0;
  double orientation = 0;      // sign of det[J; t^T] along the traced path (0: not known)
  double step = 0;             // the next step: ds (trace) or du (jump)
  bool tangent = false;        // jump: t holds dX/du (trace: t is always the oriented tangent)
  double softness = 0, softness_before = 0;  // jump: lambda_min(K)^2 at the last two states (0: unknown)
  std::vector<double> x, t;
  double u = 0, t_u = 0;
};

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
