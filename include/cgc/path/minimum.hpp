#pragma once
// The minimum of a function of one variable inside a bracket [a, b] whose interior point x is
// lower than both ends, to an absolute tolerance in x: Brent's method (parabolic steps through
// the three best points, golden-section steps where a parabola is not trustworthy), so that a
// smooth minimum is found in a few evaluations and a kinked one no slower than by bisection.
// Asked and told rather than given a callback: each evaluation is a collective nonlinear solve
// whose errors the caller propagates (the path follower locating the least force P(u)).
//
//   BracketedMinimum m(a, fa, x, fx, b, fb, tol);
//   double t;
//   while (m.next(&t)) m.tell(t, f(t));   // m.x(), m.fx(): the minimum
namespace cgc::path {

class BracketedMinimum {
public:
  // a < x < b (or b < x < a) with fx <= fa and fx <= fb; tol > 0.
  BracketedMinimum(double a, double fa, double x, double fx, double b, double fb, double tol);
  // The next point to evaluate, or false when the minimum is located: within 2 tol of x().
  bool next(double* t);
  void tell(double t, double ft);
  double x() const { return x_; }
  double fx() const { return fx_; }
  int evaluations() const { return evaluations_; }

private:
  double lo_, hi_;              // the bracket
  double x_, fx_, w_, fw_, v_, fv_;  // the best point, the second best, the one before it
  double step_ = 0, older_step_ = 0;  // the last two steps: a parabola must halve their length
  double tol_;
  int evaluations_ = 0;
};

}  // namespace cgc::path
