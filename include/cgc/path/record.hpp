#pragma once
// What a path produces: its states, the jumps of the displacement-controlled experiment along
// it, and what a follower saves to go on from where it stands (PathCheckpoint).
#include <limits>
#include <string>
#include <vector>

namespace cgc::path {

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
// point itself: in a traced path located between the states either side of it (find_jumps: the
// extremum of u(P) through three neighbouring states), in Following::jump extrapolated from the
// states before it along their softening; NaN where neither reaches it.
struct Jump {
  enum class Kind { jump_in, pull_off };  // on approach, on retraction
  Kind kind = Kind::jump_in;
  double u = 0, P_from = 0, a_from = 0, P_to = 0, a_to = 0;
  double P_limit = std::numeric_limits<double>::quiet_NaN();
  bool landed = false;  // false if the traced path never came back to u on a stable branch
};

const char* to_string(Jump::Kind kind);  // "jump-in", "pull-off"

// Limit points of u along a traced path and where the experiment lands after each.
std::vector<Jump> find_jumps(const std::vector<PathPoint>& path);

// Where a follower stands after an accepted state, to go on from there in another run
// (PathFollower::checkpoint and resume; cgc/path/checkpoint.hpp saves it to a file): the states
// and jumps so far, the step control, and the last state and tangent. x and t are this rank's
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
  double residual_floor = 0;   // the roundoff floor Newton met so far (0: none)
  bool tangent = false;        // jump: t holds dX/du (trace: t is always the oriented tangent)
  double softness = 0, softness_before = 0;  // jump: lambda_min(K)^2 at the last two states (0: unknown)
  std::vector<double> x, t;
  double u = 0, t_u = 0;
  bool before = false;           // trace: the state before the last one is known:
  std::vector<double> x_before;  // (as x)
  double u_before = 0;
};

}  // namespace cgc::path
