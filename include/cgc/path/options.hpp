#pragma once
// The options of path following (cgc/path/follower.hpp): how the path is followed, its step
// control, where it turns and stops, and the states to record on the way.
#include <petscsys.h>

#include <string>
#include <vector>

namespace cgc::path {

// A state to record on approach: where `quantity` reaches `value` on the chosen part of the
// path (cgc/path/parts.hpp says how the parts are told apart).
struct RecordTarget {
  enum class Quantity { u, a, P };
  // The branches of an S-shaped approach under displacement control, by the limit points of u
  // passed: apart (none: up to the jump-in), unstable (one: u falls), contact (two: from the
  // displacement-controlled pull-off point on).
  enum class Branch { any, apart, unstable, contact };
  // P falls along the approach up to its least load (the load-controlled pull-off) and rises
  // beyond it, so a load is met at most once on each side of it on each branch.
  enum class Side { any, before_least_load, beyond_least_load };
  Quantity quantity = Quantity::a;
  double value = 0;
  Branch branch = Branch::any;
  std::string label;  // its name in the output
  int id = 0;         // the caller's key for it (e.g. an index into its own list), handed back with the state
  Side side = Side::any;  // (last: the brace-initialised targets name the members before it)
};

const char* to_string(RecordTarget::Quantity q);  // "u", "a", "P"
const char* to_string(RecordTarget::Branch b);    // "any", "apart", "unstable", "contact"
const char* to_string(RecordTarget::Side s);      // "any", "before the least load", "beyond the least load"

struct PathOptions {
  // automatic: not chosen yet; the scene chooses from the case (-path auto,
  // scene::chosen_path), and the follower refuses it.
  enum class Following { trace, jump, automatic };
  Following following = Following::trace;
  double u_start = -2.0;      // first state (bodies apart), in r0
  // Where no equilibrium exists at u_start (strong adhesion: the surfaces jump together at
  // once), the path starts further back, u_start - k start_backoff for k = 1..max_backoff; the
  // experiment starting at u_start then jumps at once, which the traced path shows. 0: off.
  double start_backoff = 0.0;
  int max_backoff = 10;
  // trace: the next state predicted along the tangent at the last one, or on the parabola
  // with that tangent through the state before it too (cgc/path/predictor.hpp).
  enum class Prediction { tangent, quadratic };
  Prediction prediction = Prediction::tangent;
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
  // Jump: the relaxations stretch their damped steps along the way down (JumpStrategy::stretch);
  // off, every step is a damped Newton step (the earlier relaxation, for comparison).
  bool stretch_relaxations = true;
  // A step is repeated shorter when its secant turns from the tangent by more than
  // acos(turn_cos) (25 degrees): it keeps the steps short where the path bends sharply.
  double turn_cos = 0.9;
  double a_turn = 0.0;        // approach until a >= a_turn (0: until u >= u_turn)
  double u_turn = 1e300;
  double u_stop = -2.0;       // retraction ends at u <= u_stop on a stable branch
  std::vector<RecordTarget> record;  // states to record on approach
  double record_tol = 1e-4;   // tolerance of their values (absolute: r0, or E r0^2 for P)
  bool progress = true;       // print a line per accepted state
  bool monitor = false;       // trace: and a line per step tried (-path_monitor)
  // Linear solves: 0 factors the Jacobian at every Newton iteration (LU, KSPPREONLY). K > 0
  // keeps the preconditioner (the LU of an earlier Jacobian, or whatever -pc_type builds) as
  // long as GMRES on the current Jacobian needs at most K iterations, and rebuilds it at the
  // next Jacobian otherwise, or at once when a linear solve fails.
  int reuse_its = 0;
  // trace: the absolute tolerance of the correctors' Newton on the residual norm, E r0^2 (every
  // other solve: -snes_atol's, 1e-8 unless given; a -snes_atol given holds for the correctors
  // too). A state's residual r moves its forces by about r: 1e-5 leaves the located pull-off of
  // the sphere scene as at 1e-8 to 1e-8 relative and saves the last iteration of most states
  // (bench/results/path_control.md); 1e-8 lies just above the roundoff of small meshes.
  double corrector_atol = 1e-8;
  // Newton converges where the residual meets the roundoff floor that earlier solves stalled at
  // above -snes_atol (cgc/path/bordered.hpp), not only below -snes_atol. false: as SNES alone.
  bool residual_floor = false;
  // Each local minimum of P that three successive states bracket on one smooth stretch of the
  // path (u monotone, no jump between them: the most attractive force before contact, a
  // pull-off without a jump) is located to this tolerance in u (r0) by solves at fixed u
  // (BracketedMinimum, cgc/path/minimum.hpp), so that it does not depend on where the states
  // fell. 0: off.
  double minimum_du = 0;

  void validate() const;      // throws std::invalid_argument naming the option
};

// Reads the path options every app offers (-ds_max, -ds_min, -max_steps, -reuse_its, -path,
// -jump_du, -minimum_du, -path_monitor, -residual_floor, -corrector_atol, -predictor) into p,
// inside the caller's PetscOptionsBegin/End block; p's values are the defaults. (PETSc itself
// refuses a -path outside its list; comm is the block's.)
PetscErrorCode read_path_options(PetscOptionItems* PetscOptionsObject, MPI_Comm comm, PathOptions* p);

}  // namespace cgc::path
