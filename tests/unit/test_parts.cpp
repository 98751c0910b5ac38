// The parts of an S-shaped approach (cgc/path/parts.hpp) on sampled curves whose events are
// known in closed form, and Maugis' part of his curve (scene::maugis_part) against the signs of
// his slopes.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include "cgc/model/law.hpp"
#include "cgc/model/maugis.hpp"
#include "cgc/path/parts.hpp"
#include "cgc/scene/sphere_scene.hpp"

namespace {
using cgc::path::PathPoint;
using T = cgc::path::RecordTarget;

// An S-curve in closed form, s its parameter: u = s^3 - 4.5 s^2 + 6 s has its limit points at
// s = 1 (a maximum: the jump-in) and s = 2 (a minimum), P = (s - 2.5)^2 its least load at
// s = 2.5; a = s.
double u_of(double s) { return s * s * s - 4.5 * s * s + 6 * s; }
double P_of(double s) { return (s - 2.5) * (s - 2.5); }

// Traced at steps ds from s = 0 to 3.5, the stability judged as the tracer does (u grows).
std::vector<PathPoint> traced(double ds) {
  std::vector<PathPoint> path;
  for (int k = 0; k * ds <= 3.5; ++k) {
    const double s = k * ds;
    PathPoint p;
    p.step = static_cast<int>(path.size());
    p.u = u_of(s), p.P = P_of(s), p.a = s;
    p.stable = path.empty() || p.u > path.back().u;
    path.push_back(p);
  }
  return path;
}

T target(T::Quantity q, double value, T::Branch b, T::Side side) {
  T t{q, value, b, "t", 0};
  t.side = side;
  return t;
}
}  // namespace

TEST_CASE("path parts: each state of a traced S-curve on the part its parameter says", "[parts]") {
  const double ds = 0.07;  // (no sample on an event)
  const std::vector<PathPoint> path = traced(ds);
  cgc::path::ApproachParts parts;
  for (const PathPoint& p : path) {
    parts.pass(p);
    const double s = p.a;
    CAPTURE(s);
    // Where the step to p passes an event the secant cannot tell which side p is on.
    const auto near = [&](double event) { return s > event && s - ds < event; };
    if (near(1.0) || near(2.0) || near(2.5)) continue;
    const T::Branch branch = s < 1 ? T::Branch::apart : s < 2 ? T::Branch::unstable : T::Branch::contact;
    CHECK(parts.last().branch == branch);
    CHECK(parts.last().side == (s < 2.5 ? T::Side::before_least_load : T::Side::beyond_least_load));
  }
  CHECK(parts.limit_points() == 2);
  CHECK(cgc::path::approach_parts(path).limit_points() == 2);
}

TEST_CASE("path parts: a load met on several parts is found on the one named, or not at all", "[parts]") {
  const std::vector<PathPoint> path = traced(0.01);
  // P = 0.36 at s = 1.9 (unstable) and s = 3.1 (contact, beyond the least load); the contact
  // branch before the least load (2 < s < 2.5) spans P in (0, 0.25) only.
  const double P = 0.36;
  const auto unstable = cgc::path::crossing_on_part(path, target(T::Quantity::P, P, T::Branch::unstable, T::Side::any));
  const auto beyond = cgc::path::crossing_on_part(path, target(T::Quantity::P, P, T::Branch::contact, T::Side::beyond_least_load));
  const T before = target(T::Quantity::P, P, T::Branch::contact, T::Side::before_least_load);
  REQUIRE(unstable);
  REQUIRE(beyond);
  // Linear interpolation over steps of 0.01 in s: a within 1e-3 of the crossing.
  CHECK(unstable->a == Approx(1.9).margin(1e-3));
  CHECK(beyond->a == Approx(3.1).margin(1e-3));
  CHECK_FALSE(cgc::path::crossing_on_part(path, before));
  // What the part spans instead: P from the second limit point (0.25) down to the least load.
  const cgc::path::PartRange r = cgc::path::range_on_part(path, before);
  CHECK(r.states == 50);  // (s = 2.01 .. 2.50)
  CHECK(r.lo == Approx(0).margin(1e-4));
  CHECK(r.hi == Approx(P_of(2.01)).epsilon(1e-12));
  // A branch the approach never reaches has no states.
  std::vector<PathPoint> apart(path.begin(), path.begin() + 50);
  CHECK(cgc::path::range_on_part(apart, before).states == 0);
  // u = u(2.2) on the contact branch, where u is met on all three branches.
  const double u = u_of(2.2);
  const auto on_contact = cgc::path::crossing_on_part(path, target(T::Quantity::u, u, T::Branch::contact, T::Side::any));
  REQUIRE(on_contact);
  CHECK(on_contact->a == Approx(2.2).margin(1e-3));
}

TEST_CASE("path parts: a jump passes both limit points", "[parts]") {
  // The experiment under displacement control: stable states only, the jump-in from s = 0.95
  // lands on the contact branch (s = 2.35, where u is nearly the same) and goes on from there.
  std::vector<PathPoint> path;
  for (double s : {0.0, 0.3, 0.6, 0.95, 2.35, 2.45, 2.6, 2.9}) {
    PathPoint p;
    p.u = u_of(s), p.P = P_of(s), p.a = s;
    p.landed = s == 2.35;
    path.push_back(p);
  }
  cgc::path::ApproachParts parts;
  for (size_t k = 0; k < path.size(); ++k) {
    parts.pass(path[k]);
    CAPTURE(path[k].a);
    CHECK(parts.last().branch == (k < 4 ? T::Branch::apart : T::Branch::contact));
    CHECK(parts.last().side == (k < 6 ? T::Side::before_least_load : T::Side::beyond_least_load));
  }
  CHECK(parts.limit_points() == 2);
}

TEST_CASE("maugis part: the branch and side of the least load by the signs of Maugis' slopes", "[parts]") {
  namespace mg = cgc::model::maugis;
  for (double lambda : {0.5, 1.3, 3.0}) {
    mg::Parameters p;
    p.R = 52.5;
    p.E_star = 2.0 / 3;
    p.dgamma = cgc::model::work_of_adhesion(cgc::model::InteractionLaw{});
    p.lambda = lambda;
    const mg::Model m(p);
    // His approach delta(a) falls from the contact edge (the edge is his jump-in) to his
    // displacement-controlled pull-off and rises beyond; at lambda = 0.5 it rises throughout
    // (no instability: one branch). P(a) falls to his least load and rises beyond.
    const mg::JumpIn in = mg::displacement_control_jump_in(lambda);
    REQUIRE(in.where == (lambda < 1 ? mg::Where::none : mg::Where::contact_edge));
    for (int k = 1; k < 300; ++k) {
      const double a = 0.6 * p.R * k / 300, A = a / m.length_scale();
      const mg::Slope sl = mg::slope(lambda, A);
      // (Not beside a stationary point, which maugis_part places by Brent to 1e-13.)
      if (std::abs(sl.dDbar_dA) < 1e-6 || std::abs(sl.dPbar_dA) < 1e-6) continue;
      CAPTURE(lambda, a);
      const cgc::path::Part part = cgc::scene::maugis_part(m, a);
      const T::Branch branch = lambda < 1 ? T::Branch::any : sl.dDbar_dA > 0 ? T::Branch::contact : T::Branch::unstable;
      CHECK(part.branch == branch);
      CHECK(part.side == (sl.dPbar_dA < 0 ? T::Side::before_least_load : T::Side::beyond_least_load));
    }
  }
}
