#include "cgc/path/minimum.hpp"

#include <cmath>
#include <stdexcept>

namespace cgc::path {

namespace {
// The golden section's smaller part: a golden step into the larger half of the bracket shrinks
// it by this fraction at worst.
const double golden = 0.5 * (3.0 - std::sqrt(5.0));
double toward(double magnitude, double direction) { return direction >= 0 ? magnitude : -magnitude; }
}  // namespace

BracketedMinimum::BracketedMinimum(double a, double fa, double x, double fx, double b, double fb, double tol)
    : lo_(std::fmin(a, b)), hi_(std::fmax(a, b)), x_(x), fx_(fx), tol_(tol) {
  if (!(lo_ < x && x < hi_) || !(fx <= fa && fx <= fb) || !(tol > 0))
    throw std::invalid_argument("BracketedMinimum: need a < x < b, f(x) <= f(a), f(b), tol > 0");
  // The ends are the first two other points: the first step can be the parabola through all
  // three, which is all a smooth minimum near the middle needs.
  const bool a_lower = fa <= fb;
  w_ = a_lower ? a : b, fw_ = a_lower ? fa : fb;
  v_ = a_lower ? b : a, fv_ = a_lower ? fb : fa;
  older_step_ = hi_ - lo_;
}

bool BracketedMinimum::next(double* t) {
  const double mid = 0.5 * (lo_ + hi_);
  // (tol grows with |x| so that it stays above roundoff of x itself)
  const double tol1 = tol_ + 1e-10 * std::abs(x_), tol2 = 2 * tol1;
  if (std::abs(x_ - mid) <= tol2 - 0.5 * (hi_ - lo_)) return false;
  bool parabolic = false;
  if (std::abs(older_step_) > tol1) {
    // The vertex of the parabola through x, w, v, as x + p/q.
    const double r = (x_ - w_) * (fx_ - fv_);
    double q = (x_ - v_) * (fx_ - fw_);
    double p = (x_ - v_) * q - (x_ - w_) * r;
    q = 2 * (q - r);
    if (q > 0) p = -p;
    q = std::abs(q);
    // Trusted if it falls inside the bracket and moves less than half the step before last:
    // otherwise the parabola's steps would not shrink the bracket.
    const double before_last = older_step_;
    if (std::abs(p) < std::abs(0.5 * q * before_last) && p > q * (lo_ - x_) && p < q * (hi_ - x_)) {
      older_step_ = step_;
      step_ = p / q;
      const double u = x_ + step_;
      if (u - lo_ < tol2 || hi_ - u < tol2) step_ = toward(tol1, mid - x_);
      parabolic = true;
    }
  }
  if (!parabolic) {
    older_step_ = x_ >= mid ? lo_ - x_ : hi_ - x_;
    step_ = golden * older_step_;
  }
  // Never closer to x than the tolerance: the two values would differ by roundoff only.
  *t = std::abs(step_) >= tol1 ? x_ + step_ : x_ + toward(tol1, step_);
  return true;
}

void BracketedMinimum::tell(double t, double ft) {
  ++evaluations_;
  if (ft <= fx_) {
    (t >= x_ ? lo_ : hi_) = x_;
    v_ = w_, fv_ = fw_;
    w_ = x_, fw_ = fx_;
    x_ = t, fx_ = ft;
    return;
  }
  (t < x_ ? lo_ : hi_) = t;
  if (ft <= fw_ || w_ == x_) {
    v_ = w_, fv_ = fw_;
    w_ = t, fw_ = ft;
  } else if (ft <= fv_ || v_ == x_ || v_ == w_) {
    v_ = t, fv_ = ft;
  }
}

}  // namespace cgc::path
