#pragma once
// The parts of an S-shaped approach under displacement control (RecordTarget::Branch, Side),
// told apart state by state by the events passed before: the limit points of u (on approach a
// state is unstable where u falls, PathPoint::stable; a jump passes both at once) and the least
// load (P falls from the start through the jump-in and the unstable branch to it, and rises
// beyond). The follower judges its states so where it records them (Strategy), the reports
// judge the finished path so where they say why a target was not met.
//
// Only the order of the events counts: the parts after a third limit point of u (a discrete
// surface snapping node by node) stay the contact branch, and P falling again beyond the least
// load stays beyond it; limit_points() tells how many limit points there were.
#include <optional>
#include <string>
#include <vector>

#include "cgc/path/options.hpp"
#include "cgc/path/record.hpp"

namespace cgc::path {

struct Part {
  RecordTarget::Branch branch = RecordTarget::Branch::apart;
  RecordTarget::Side side = RecordTarget::Side::before_least_load;
};
bool on_part(const RecordTarget& target, const Part& part);  // its branch and side (any: every one)
std::string to_string(const Part& part);                     // e.g. "contact, before the least load"

class ApproachParts {
public:
  // The part of p, the approach state after those passed (the first one: apart, before the
  // least load).
  Part next(const PathPoint& p) const;
  void pass(const PathPoint& p);  // p becomes the last state passed
  const Part& last() const { return part_; }
  int limit_points() const { return limit_points_; }  // of u, passed so far

private:
  Part part_;
  bool started_ = false;
  double P_last_ = 0;
  bool stable_last_ = true;
  int limit_points_ = 0;
};

// The approach states of `path` passed: those before its first retracting state.
ApproachParts approach_parts(const std::vector<PathPoint>& path);

double quantity_of(const RecordTarget& target, const PathPoint& p);  // its u, a or P

// Where `target` is met on the approach of `path`: the first step between two states both on
// the target's part over which its quantity reaches its value, interpolated linearly (u, P and
// a; the other members those of the later state). None where no such step exists.
std::optional<PathPoint> crossing_on_part(const std::vector<PathPoint>& path, const RecordTarget& target);

// The range of the target's quantity over the approach states on its part (states = 0: the
// approach never reaches that part).
struct PartRange {
  int states = 0;
  double lo = 0, hi = 0;
};
PartRange range_on_part(const std::vector<PathPoint>& path, const RecordTarget& target);

}  // namespace cgc::path
