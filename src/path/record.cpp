#include "cgc/path/record.hpp"

#include <limits>

namespace cgc::path {

std::string PathPoint::branch() const {
  return std::string(retracting ? "retract" : "approach") + (landed ? "-jump" : stable ? "" : "-unstable");
}

const char* to_string(Jump::Kind kind) { return kind == Jump::Kind::pull_off ? "pull-off" : "jump-in"; }

namespace {
// The first state after `from` where the path crosses u on a stable branch; its index in *at.
bool landing(const std::vector<PathPoint>& path, size_t from, double u, Jump* j, size_t* at) {
  for (size_t k = from + 1; k < path.size(); ++k) {
    const PathPoint &p = path[k - 1], &q = path[k];
    if (!q.stable || !p.stable || (p.u - u) * (q.u - u) > 0 || p.u == q.u) continue;
    const double t = (u - p.u) / (q.u - p.u);
    j->P_to = p.P + t * (q.P - p.P);
    j->a_to = p.a + t * (q.a - p.a);
    j->landed = true;
    *at = k;
    return true;
  }
  return false;
}

// The load at the limit point of u between the last stable state path[k - 1] and the first
// unstable one path[k]: the extremum of the parabola u(P) through three neighbouring states
// (P changes monotonically through a limit point of u, where u turns), from the two triples
// holding both states, the first whose extremum falls within its span. Its error is the
// parabola's, second order in the states' spacing in P (tests/mpi/test_path.cpp: 10-100x below the
// sampled P_from). NaN if neither triple holds it (states missing, a retraction turn among them).
double located_limit_force(const std::vector<PathPoint>& path, size_t k) {
  for (size_t first : {k - 2, k - 1}) {
    if (first > k - 1 || first + 2 >= path.size()) continue;  // (k - 2 wraps below 0 for k = 1)
    const PathPoint &a = path[first], &b = path[first + 1], &c = path[first + 2];
    if (a.retracting != c.retracting || a.P == b.P || b.P == c.P || a.P == c.P) continue;
    const double f_ab = (b.u - a.u) / (b.P - a.P), f_bc = (c.u - b.u) / (c.P - b.P);
    const double curvature = (f_bc - f_ab) / (c.P - a.P);
    if (curvature == 0) continue;
    const double P_star = (curvature * (a.P + b.P) - f_ab) / (2 * curvature);
    if ((P_star - a.P) * (P_star - c.P) <= 0) return P_star;
  }
  return std::numeric_limits<double>::quiet_NaN();
}
}  // namespace

// The experiment follows the stable branch to a limit point, jumps to the first stable state at
// the same u further along the traced path, and goes on from there: limit points in the part it
// jumped over (a discrete surface snapping node by node makes small ones) are never met.
std::vector<Jump> find_jumps(const std::vector<PathPoint>& path) {
  std::vector<Jump> jumps;
  size_t k = 1;
  while (k < path.size()) {
    const PathPoint &p = path[k - 1], &q = path[k];
    if (!(p.stable && !q.stable && p.retracting == q.retracting)) {
      ++k;
      continue;
    }
    Jump j;
    j.kind = p.retracting ? Jump::Kind::pull_off : Jump::Kind::jump_in;
    j.u = p.u;
    j.P_from = p.P;
    j.a_from = p.a;
    j.P_limit = located_limit_force(path, k);
    size_t at = path.size();
    landing(path, k, j.u, &j, &at);
    jumps.push_back(j);
    k = at + 1;
  }
  return jumps;
}

}  // namespace cgc::path
