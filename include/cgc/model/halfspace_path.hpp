#pragma once
// The equilibrium path of the half-space oracle (halfspace.hpp) through its limit points:
// pseudo-arclength continuation in x = (h, u) (Keller), Newton on the bordered system
//   [ F(h, u)             ]       [ I - C diag(T')   1   ]
//   [ <t, x - x_k> - sigma ] = 0,  [ t_h^T / n        t_u ]  its Jacobian,
// with the metric <x, y> = (1/n) sum_i x_h,i y_h,i + x_u y_u (n rings: a rigid shift of every
// gap by du counts as du). Eigen's dense LU is enough at a few hundred rings; a factorisation
// is kept as a chord across iterations and steps while it contracts the residual, and the
// tangent is refined on it to round-off, so a state costs one or two LUs.
//
// The linear elastic problem is reversible: approach and retraction follow the same curve, so
// one pass from the bodies apart into contact holds every state of both (jump-in, the unstable
// branch, the pull-off points); which way the experiment goes only decides where it jumps.
// The events along the path (limit points of u, minima of P, where a or P or u reach a value)
// are located afterwards between two states by a root search in sigma, each trial a corrector
// solve, so they are as precise as the Newton tolerance and do not depend on the step size.
#include <Eigen/Dense>

#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "cgc/model/halfspace.hpp"

namespace cgc::model::halfspace {

// A state of the path with its unit tangent dx/ds in the path metric.
struct PathState {
  Eigen::VectorXd h, dh;  // gaps at the collocation radii and their tangent
  double u = 0, du = 0;   // approach and its tangent
  double P = 0, dP = 0;   // load and dP/ds
  double a = 0;           // contact radius (HalfSpace::contact_radius)
  int folds = 0;          // limit points of u passed before it: odd = unstable under displacement control
  int newton_its = 0;      // corrector iterations that reached it
  int factorisations = 0;  // LU factorisations they and its tangent took
  double ds = 0;          // the step from it to the next state of its trace (0: the last)
  bool stable() const { return folds % 2 == 0; }
};

struct TraceOptions {
  double u_start = -5.0;    // first state (bodies apart), in r0; solved at fixed u
  double ds_first = 0.05;   // first step, in the path metric (r0)
  double ds_max = 0.25;
  double ds_min = 1e-6;     // below it the trace stops with a diagnosis
  double growth = 1.5;      // step growth after a step of at most easy_factorisations LUs
  int easy_factorisations = 2;  // (the corrector's and the tangent's)
  int max_iterations = 25;  // a corrector that needs more is repeated with half the step
  // A step is repeated shorter when the tangent turns by more than acos(turn_cos) over it, so
  // that the bends of the S-curve are resolved.
  double turn_cos = 0.9;
  double a_end = std::numeric_limits<double>::infinity();  // stop at a >= a_end on a stable branch ...
  double u_end = std::numeric_limits<double>::infinity();  // ... or at u >= u_end
  int max_steps = 5000;
  double tolerance = 1e-10;  // |F|_inf at convergence, in the unit of h (r0)
  void validate() const;     // throws std::invalid_argument naming the option
};

struct Trace {
  std::vector<PathState> states;  // in order along the path
  bool completed = false;         // reached a_end or u_end
  std::string diagnosis;          // why not, if not
  int newton_iterations = 0;      // all corrector iterations, rejected steps included
  int factorisations = 0;         // all LU factorisations
};

// Throws std::invalid_argument on bad options, std::runtime_error if no state exists at u_start.
Trace trace_path(const HalfSpace& system, const TraceOptions& options);

// The state at pseudo-arclength sigma past `from` along its tangent (the corrector of a step
// sigma), with its tangent; std::nullopt if Newton does not converge.
std::optional<PathState> advance(const HalfSpace& system, const PathState& from, double sigma, double tolerance);

// Where f changes sign between states k and k+1 of the trace (f(states[k]) and
// f(states[k+1]) of opposite signs, or zero at one of them), located to |sigma| <= 1e-12 r0.
// Throws std::runtime_error if a corrector fails inside the step.
using StateFunction = std::function<double(const PathState&)>;
PathState locate(const HalfSpace& system, const Trace& trace, int k, const StateFunction& f, double tolerance);

// Every state where f changes sign along the trace, in order, the first one first.
std::vector<PathState> crossings(const HalfSpace& system, const Trace& trace, const StateFunction& f, double tolerance);
// The first one on a branch that `accept` takes (judged by the state before the crossing).
std::optional<PathState> first_crossing(const HalfSpace& system, const Trace& trace, const StateFunction& f,
                                        const std::function<bool(const PathState&)>& accept, double tolerance);

// The limit points of u (du = 0), in order along the trace.
std::vector<PathState> limit_points(const HalfSpace& system, const Trace& trace, double tolerance);
// The least load along the trace: the lowest local minimum of P (dP/ds from < 0 to > 0,
// located) or an end state, whichever is lower.
PathState least_load(const HalfSpace& system, const Trace& trace, double tolerance);

}  // namespace cgc::model::halfspace
