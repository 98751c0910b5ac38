#include "cgc/model/halfspace_path.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cgc::model::halfspace {

namespace {

// A linear constraint <c, x> = target on x = (h, u): fixed u (c = e_u) or Keller's hyperplane.
struct Constraint {
  Eigen::VectorXd c_h;
  double c_u = 0, target = 0;
};

// The path metric's weight of a gap component (halfspace_path.hpp).
double gap_weight(const HalfSpace& s) { return 1.0 / s.size(); }

// [J 1; c_h^T c_u]: the Jacobian of F bordered by the constraint.
Eigen::MatrixXd bordered(const HalfSpace& s, const Eigen::VectorXd& h, const Constraint& c) {
  const int n = s.size();
  Eigen::MatrixXd M(n + 1, n + 1);
  M.topLeftCorner(n, n) = s.jacobian(h);
  M.topRightCorner(n, 1).setOnes();
  M.bottomLeftCorner(1, n) = c.c_h.transpose();
  M(n, n) = c.c_u;
  return M;
}

// The product of the bordered Jacobian with z, at the cost of one product with C.
Eigen::VectorXd bordered_times(const HalfSpace& s, const Eigen::VectorXd& h, const Constraint& c, const Eigen::VectorXd& z) {
  const int n = s.size();
  Eigen::VectorXd y(n + 1);
  y.head(n) = z.head(n) - s.influence() * s.traction_slope(h).cwiseProduct(z.head(n));
  y.head(n).array() += z(n);
  y(n) = c.c_h.dot(z.head(n)) + c.c_u * z(n);
  return y;
}

// The LU of the bordered Jacobian at a nearby state, kept across iterations and steps: the
// factorisation is the cost (n^3/3 against n^2 for a product with C), and one a step old still
// serves the corrector as a chord and the tangent as a preconditioner.
struct Factorisation {
  Eigen::PartialPivLU<Eigen::MatrixXd> lu;
  bool valid = false;
  int count = 0;
  void factor(const HalfSpace& s, const Eigen::VectorXd& h, const Constraint& c) {
    lu.compute(bordered(s, h, c));
    valid = true;
    ++count;
  }
};

struct Solved {
  Eigen::VectorXd h;
  double u;
  int its;
  bool converged;
};

// Newton on [F(h, u); <c, x> - target] = 0 from (h, u), refactoring only when the kept
// factorisation fails to halve the residual in an iteration. A step may lower no gap by more
// than half: the repulsive wall grows as h^-9 and an undamped step through it lands at h <= 0.
Solved correct(const HalfSpace& s, Eigen::VectorXd h, double u, const Constraint& c, double tolerance, int max_its,
               Factorisation* f, bool give_up = true) {
  const int n = s.size();
  Eigen::VectorXd G(n + 1);
  double last = std::numeric_limits<double>::infinity();
  bool fresh = false;  // factored at the last iterate
  for (int it = 0;; ++it) {
    G.head(n) = s.residual(h, u);
    G(n) = c.c_h.dot(h) + c.c_u * u - c.target;
    const double norm = G.lpNorm<Eigen::Infinity>();
    if (!std::isfinite(norm) || it > max_its) return {h, u, it, false};
    if (G.head(n).lpNorm<Eigen::Infinity>() <= tolerance && std::abs(G(n)) <= tolerance) return {h, u, it, true};
    if (!f->valid || norm > 0.5 * last) {
      // A residual that doubles under a Jacobian of the last iterate: the step is too long for
      // Newton (the trace halves it). Located events insist: their steps are within a trace's.
      if (fresh && norm > 2 * last && give_up) return {h, u, it, false};
      f->factor(s, h, c);
      fresh = true;
    } else {
      fresh = false;
    }
    last = norm;
    const Eigen::VectorXd dx = f->lu.solve(-G);
    double alpha = 1.0;
    for (int i = 0; i < n; ++i)
      if (dx(i) < 0) alpha = std::min(alpha, 0.5 * h(i) / -dx(i));
    h += alpha * dx.head(n);
    u += alpha * dx(n);
  }
}

// The solution t of [J 1; c^T] t = e_{n+1} at h, by iterative refinement on the kept
// factorisation (refactored at h if that does not converge): the tangent must be exact, since
// its u component locates the limit points.
Eigen::VectorXd tangent_direction(const HalfSpace& s, const Eigen::VectorXd& h, const Constraint& c, Factorisation* f) {
  const int n = s.size();
  Eigen::VectorXd e = Eigen::VectorXd::Zero(n + 1);
  e(n) = 1.0;
  if (f->valid) {
    Eigen::VectorXd t = f->lu.solve(e);
    double last = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 60; ++k) {
      const Eigen::VectorXd r = e - bordered_times(s, h, c, t);
      const double norm = r.lpNorm<Eigen::Infinity>();
      if (norm <= 1e-13 * t.lpNorm<Eigen::Infinity>()) return t;
      if (!(norm < 0.7 * last)) break;
      last = norm;
      t += f->lu.solve(r);
    }
  }
  f->factor(s, h, c);
  return f->lu.solve(e);
}

double metric_dot(const HalfSpace& s, const Eigen::VectorXd& h1, double u1, const Eigen::VectorXd& h2, double u2) {
  return gap_weight(s) * h1.dot(h2) + u1 * u2;
}

// The state at a solution (h, u): the unit tangent from [J 1; c^T] t = [0; 1] (c^T t = 1 orients
// it along the previous one, whose weighted copy c is), the load, the contact radius.
PathState complete(const HalfSpace& s, const Solved& x, const Constraint& c, int folds_before, double du_before,
                   Factorisation* f) {
  const int n = s.size();
  const int count = f->count;
  const Eigen::VectorXd t = tangent_direction(s, x.h, c, f);
  PathState st;
  st.h = x.h;
  st.u = x.u;
  const double norm = std::sqrt(metric_dot(s, t.head(n), t(n), t.head(n), t(n)));
  st.dh = t.head(n) / norm;
  st.du = t(n) / norm;
  st.P = s.load(x.h);
  st.dP = s.load_gradient(x.h).dot(st.dh);
  st.a = s.contact_radius(x.h);
  st.folds = folds_before + (st.du * du_before < 0 ? 1 : 0);
  st.newton_its = x.its;
  st.factorisations = f->count - count;
  return st;
}

Constraint keller(const HalfSpace& s, const PathState& from, double sigma) {
  Constraint c{gap_weight(s) * from.dh, from.du, 0.0};
  c.target = c.c_h.dot(from.h) + c.c_u * from.u + sigma;
  return c;
}

// advance() with the corrector's iteration limit, the kept factorisation and the cost counts.
std::optional<PathState> step(const HalfSpace& s, const PathState& from, double sigma, double tolerance, int max_its,
                              Factorisation* f, Trace* cost, bool give_up = true) {
  const Constraint c = keller(s, from, sigma);
  const int count = f->count;
  const Solved x = correct(s, from.h + sigma * from.dh, from.u + sigma * from.du, c, tolerance, max_its, f, give_up);
  cost->newton_iterations += x.its;
  std::optional<PathState> st;
  if (x.converged) st = complete(s, x, c, from.folds, from.du, f);
  else f->valid = false;  // (factored at an iterate that went astray)
  cost->factorisations += f->count - count;
  if (st) st->factorisations = f->count - count;
  return st;
}

PathState start(const HalfSpace& s, const TraceOptions& o, Factorisation* f, Trace* cost) {
  const Constraint fixed_u{Eigen::VectorXd::Zero(s.size()), 1.0, o.u_start};
  const Solved x = correct(s, s.undeformed_gap(o.u_start), o.u_start, fixed_u, o.tolerance, 50, f);
  cost->newton_iterations += x.its;
  if (!x.converged) {
    std::ostringstream m;
    m << "half-space oracle: no equilibrium found at u_start = " << o.u_start << " (start further apart)";
    throw std::runtime_error(m.str());
  }
  PathState st = complete(s, x, fixed_u, 0, 1.0, f);
  cost->factorisations += f->count;
  return st;
}

bool sign_changes(double f0, double f1) { return (f0 > 0) != (f1 > 0); }
}  // namespace

void TraceOptions::validate() const {
  auto check = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("half-space path: ") + what);
  };
  check(std::isfinite(u_start), "u_start must be finite");
  check(ds_min > 0 && ds_first >= ds_min && ds_max >= ds_first, "steps must satisfy 0 < ds_min <= ds_first <= ds_max");
  check(growth >= 1, "growth must be >= 1");
  check(easy_factorisations >= 1 && max_iterations >= 1, "need easy_factorisations >= 1 and max_iterations >= 1");
  check(turn_cos > -1 && turn_cos < 1, "turn_cos must be in (-1, 1)");
  check(max_steps >= 1, "max_steps must be >= 1");
  check(tolerance > 0, "tolerance must be > 0");
  check(a_end < std::numeric_limits<double>::infinity() || u_end < std::numeric_limits<double>::infinity(),
        "a_end or u_end must be finite: the path needs an end");
}

std::optional<PathState> advance(const HalfSpace& system, const PathState& from, double sigma, double tolerance) {
  Trace cost;
  Factorisation f;
  return step(system, from, sigma, tolerance, 60, &f, &cost, false);
}

Trace trace_path(const HalfSpace& s, const TraceOptions& o) {
  o.validate();
  Trace trace;
  Factorisation f;
  trace.states.push_back(start(s, o, &f, &trace));
  double ds = o.ds_first;
  while (static_cast<int>(trace.states.size()) <= o.max_steps) {
    PathState& last = trace.states.back();
    if ((last.stable() && last.a >= o.a_end) || last.u >= o.u_end) {
      trace.completed = true;
      return trace;
    }
    std::optional<PathState> next = step(s, last, ds, o.tolerance, o.max_iterations, &f, &trace);
    if (!next || metric_dot(s, next->dh, next->du, last.dh, last.du) < o.turn_cos) {
      ds *= 0.5;
      if (ds < o.ds_min) {
        std::ostringstream m;
        m << "the step fell below ds_min = " << o.ds_min << " at u = " << last.u << ", a = " << last.a;
        trace.diagnosis = m.str();
        return trace;
      }
      continue;
    }
    last.ds = ds;
    if (next->factorisations <= o.easy_factorisations) ds = std::min(ds * o.growth, o.ds_max);
    trace.states.push_back(std::move(*next));
  }
  trace.diagnosis = "max_steps reached";
  return trace;
}

PathState locate(const HalfSpace& s, const Trace& trace, int k, const StateFunction& f, double tolerance) {
  const PathState& from = trace.states.at(k);
  double lo = 0, hi = from.ds, f_lo = f(from), f_hi = f(trace.states.at(k + 1));
  if (f_lo == 0) return from;
  if (f_hi == 0) return trace.states[k + 1];
  // Illinois regula falsi: the secant's speed, with the bracket of bisection.
  PathState best = from;
  int side = 0;
  for (int it = 0; it < 200 && hi - lo > 1e-12; ++it) {
    const double sigma = std::clamp((lo * f_hi - hi * f_lo) / (f_hi - f_lo), lo, hi);
    std::optional<PathState> st = advance(s, from, sigma, tolerance);
    if (!st) throw std::runtime_error("half-space path: a corrector failed while locating an event");
    best = std::move(*st);
    const double f_s = f(best);
    if (f_s == 0) break;
    if ((f_s > 0) == (f_hi > 0)) {
      if (hi - sigma < 1e-14) break;  // (the secant stalls at the bracket's end)
      hi = sigma, f_hi = f_s;
      if (side == -1) f_lo *= 0.5;
      side = -1;
    } else {
      if (sigma - lo < 1e-14) break;
      lo = sigma, f_lo = f_s;
      if (side == +1) f_hi *= 0.5;
      side = +1;
    }
  }
  best.ds = 0;  // (not a state of the trace)
  return best;
}

std::vector<PathState> crossings(const HalfSpace& s, const Trace& trace, const StateFunction& f, double tolerance) {
  std::vector<PathState> found;
  for (size_t k = 0; k + 1 < trace.states.size(); ++k)
    if (sign_changes(f(trace.states[k]), f(trace.states[k + 1]))) found.push_back(locate(s, trace, int(k), f, tolerance));
  return found;
}

std::optional<PathState> first_crossing(const HalfSpace& s, const Trace& trace, const StateFunction& f,
                                        const std::function<bool(const PathState&)>& accept, double tolerance) {
  for (size_t k = 0; k + 1 < trace.states.size(); ++k)
    if (accept(trace.states[k]) && sign_changes(f(trace.states[k]), f(trace.states[k + 1])))
      return locate(s, trace, int(k), f, tolerance);
  return std::nullopt;
}

std::vector<PathState> limit_points(const HalfSpace& s, const Trace& trace, double tolerance) {
  return crossings(s, trace, [](const PathState& st) { return st.du; }, tolerance);
}

PathState least_load(const HalfSpace& s, const Trace& trace, double tolerance) {
  PathState least = trace.states.front().P <= trace.states.back().P ? trace.states.front() : trace.states.back();
  const StateFunction slope = [](const PathState& st) { return st.dP; };
  for (size_t k = 0; k + 1 < trace.states.size(); ++k)
    if (trace.states[k].dP < 0 && trace.states[k + 1].dP >= 0) {
      PathState m = locate(s, trace, int(k), slope, tolerance);
      if (m.P < least.P) least = std::move(m);
    }
  return least;
}

}  // namespace cgc::model::halfspace
