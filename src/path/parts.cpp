#include "cgc/path/parts.hpp"

#include <algorithm>

namespace cgc::path {

bool on_part(const RecordTarget& t, const Part& part) {
  return (t.branch == RecordTarget::Branch::any || t.branch == part.branch) &&
         (t.side == RecordTarget::Side::any || t.side == part.side);
}

std::string to_string(const Part& part) {
  return std::string(to_string(part.branch)) + ", " + to_string(part.side);
}

Part ApproachParts::next(const PathPoint& p) const {
  using Branch = RecordTarget::Branch;
  Part next = part_;
  if (!started_) return next;
  if (part_.branch == Branch::apart && p.landed) next.branch = Branch::contact;  // (over the unstable branch)
  else if (part_.branch == Branch::apart && !p.stable) next.branch = Branch::unstable;
  else if (part_.branch == Branch::unstable && p.stable) next.branch = Branch::contact;
  if (p.P > P_last_) next.side = RecordTarget::Side::beyond_least_load;
  return next;
}

void ApproachParts::pass(const PathPoint& p) {
  if (started_) limit_points_ += (p.stable != stable_last_ ? 1 : 0) + (p.landed ? 2 : 0);
  part_ = next(p);
  started_ = true;
  P_last_ = p.P;
  stable_last_ = p.stable;
}

ApproachParts approach_parts(const std::vector<PathPoint>& path) {
  ApproachParts parts;
  for (const PathPoint& p : path) {
    if (p.retracting) break;
    parts.pass(p);
  }
  return parts;
}

double quantity_of(const RecordTarget& t, const PathPoint& p) {
  switch (t.quantity) {
    case RecordTarget::Quantity::u: return p.u;
    case RecordTarget::Quantity::P: return p.P;
    case RecordTarget::Quantity::a: break;
  }
  return p.a;
}

std::optional<PathPoint> crossing_on_part(const std::vector<PathPoint>& path, const RecordTarget& t) {
  ApproachParts parts;
  bool before_on_part = false;
  for (size_t k = 0; k < path.size() && !path[k].retracting; ++k) {
    const bool here_on_part = on_part(t, parts.next(path[k]));
    parts.pass(path[k]);
    if (k > 0 && before_on_part && here_on_part) {
      const PathPoint &p = path[k - 1], &q = path[k];
      const double f0 = quantity_of(t, p) - t.value, f1 = quantity_of(t, q) - t.value;
      if (f0 * f1 <= 0 && f0 != f1) {
        const double s = f0 / (f0 - f1);
        PathPoint at = q;
        at.u = p.u + s * (q.u - p.u), at.P = p.P + s * (q.P - p.P), at.a = p.a + s * (q.a - p.a);
        return at;
      }
    }
    before_on_part = here_on_part;
  }
  return std::nullopt;
}

PartRange range_on_part(const std::vector<PathPoint>& path, const RecordTarget& t) {
  PartRange r;
  ApproachParts parts;
  for (const PathPoint& p : path) {
    if (p.retracting) break;
    const bool here = on_part(t, parts.next(p));
    parts.pass(p);
    if (!here) continue;
    const double q = quantity_of(t, p);
    r.lo = r.states ? std::min(r.lo, q) : q;
    r.hi = r.states ? std::max(r.hi, q) : q;
    ++r.states;
  }
  return r;
}

}  // namespace cgc::path
