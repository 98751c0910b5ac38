#include "cgc/path/record.hpp"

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
    size_t at = path.size();
    landing(path, k, j.u, &j, &at);
    jumps.push_back(j);
    k = at + 1;
  }
  return jumps;
}

}  // namespace cgc::path
