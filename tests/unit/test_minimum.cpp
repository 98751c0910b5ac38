// Tests of the bracketed minimiser (cgc/minimum.hpp) against minima known in closed form: it
// must land within its promise (2 tol of the true minimum) on smooth, kinked and lopsided
// functions, in about as few evaluations as its method allows.
#include "cgc/path/minimum.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <stdexcept>

namespace {

struct Located {
  double x, fx;
  int evaluations;
};

Located minimise(const std::function<double(double)>& f, double a, double x, double b, double tol) {
  cgc::path::BracketedMinimum m(a, f(a), x, f(x), b, f(b), tol);
  double t;
  while (m.next(&t) && m.evaluations() < 200) m.tell(t, f(t));
  UNSCOPED_INFO("evaluations " << m.evaluations() << " x " << m.x());
  return {m.x(), m.fx(), m.evaluations()};
}

}  // namespace

TEST_CASE("bracketed minimum: a parabola in one step, then only the tolerance checks", "[minimum]") {
  const auto f = [](double x) { return 3 * (x - 0.3) * (x - 0.3) - 1; };
  const Located m = minimise(f, -1, 0.1, 2, 1e-8);
  // The first parabola through the bracket's ends and middle is f itself: its vertex is exact to
  // roundoff (1e-15); the steps after it only confirm it by tol on either side.
  CHECK(std::abs(m.x - 0.3) < 1e-12);
  CHECK(m.evaluations <= 4);
}

TEST_CASE("bracketed minimum: smooth functions to the tolerance, superlinearly", "[minimum]") {
  const double tol = 1e-7;
  const auto f1 = [](double x) { return std::exp(x) - 2 * x; };          // minimum at ln 2
  const auto f2 = [](double x) { return std::pow(x - 0.7, 4) + (x - 0.7) * (x - 0.7); };  // at 0.7
  const Located m1 = minimise(f1, -1, 0.2, 3, tol), m2 = minimise(f2, 0, 0.5, 1, tol);
  CHECK(std::abs(m1.x - std::log(2.0)) <= 2 * tol);
  CHECK(std::abs(m2.x - 0.7) <= 2 * tol);
  // Golden sections alone would need log(4 / 1e-7) / log(1.618) = 36 evaluations on [-1, 3]:
  // parabolic steps take a third of that on a smooth minimum.
  CHECK(m1.evaluations < 15);
  CHECK(m2.evaluations < 15);
}

TEST_CASE("bracketed minimum: a kink and a lopsided minimum, no slower than golden sections", "[minimum]") {
  const double tol = 1e-6;
  // |x - 0.41|: no parabola fits; golden steps alone shrink the bracket by 0.618 each,
  // log(1 / 1e-6) / log(1.618) = 29 evaluations (16 measured: some parabolic steps still help).
  const Located kink = minimise([](double x) { return std::abs(x - 0.41); }, 0, 0.5, 1, tol);
  CHECK(std::abs(kink.x - 0.41) <= 2 * tol);
  CHECK(kink.evaluations <= 30);
  // Like the pull-off: a steep rise on one side (the contact's last ring releasing), a slow one
  // on the other; smooth, minimum at x = 1 where f = -1: f = -1 + (x - 1)^2 (1 + 50 H(x - 1) (x - 1)).
  const auto lopsided = [](double x) {
    const double d = x - 1;
    return -1 + d * d * (1 + (d > 0 ? 50 * d : 0));
  };
  const Located lop = minimise(lopsided, 0.2, 1.1, 1.5, tol);
  CHECK(std::abs(lop.x - 1) <= 2 * tol);
  CHECK(std::abs(lop.fx + 1) <= 8 * tol * tol);  // f - f_min <= (2 tol)^2 (1 + 100 tol)
  CHECK(lop.evaluations <= 29);  // (11 measured)
}

TEST_CASE("bracketed minimum: a bracket the method cannot trust is refused", "[minimum]") {
  CHECK_THROWS_AS(cgc::path::BracketedMinimum(0, 1, 2, 0, 1, 1, 1e-6), std::invalid_argument);   // x outside
  CHECK_THROWS_AS(cgc::path::BracketedMinimum(0, 1, 0.5, 2, 1, 1, 1e-6), std::invalid_argument); // x not lowest
  CHECK_THROWS_AS(cgc::path::BracketedMinimum(0, 1, 0.5, 0, 1, 1, 0), std::invalid_argument);    // tol
  // Reversed ends are the same bracket.
  cgc::path::BracketedMinimum m(1, 1, 0.5, 0, 0, 1, 1e-6);
  double t;
  REQUIRE(m.next(&t));
  CHECK(t > 0);
  CHECK(t < 1);
}
