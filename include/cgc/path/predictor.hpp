#pragma once
// The prediction of the next state along a traced path (cgc/path/trace.hpp), in the path's
// metric (cgc/path/metric.hpp). Along the tangent T at the last state X_k, X_k + s T, misses the
// path by its curvature, s^2 kappa / 2. The quadratic prediction adds the parabola through the
// state before, X_b: X_k + s T + s^2 C with C = (X_b - X_k - s_b T) / s_b^2 and s_b = <X_b - X_k,
// T> (where X_b lies along T), so C is normal to T and the prediction is exact to second order
// in the step: it misses the path by (s^3 + s^2 |s_b|) |X'''| / 6. A parabola is only trusted
// where the step before did not turn far from T (|s_b| >= turn_cos |X_b - X_k|): past a sharp
// limit point the state before says nothing about the path ahead.
#include <petscvec.h>

#include "cgc/core/owned.hpp"
#include "cgc/path/metric.hpp"

namespace cgc::path {

class Predictor {
public:
  enum class Kind { tangent, quadratic };

  // Collective; X: a vector of the bordered layout.
  PetscErrorCode setup(Vec X);
  // At a new state Xk with its unit tangent T (in `metric`): the parabola through `before`
  // (nullptr, or kind tangent: none, the prediction is along T).
  PetscErrorCode bend(Kind kind, double turn_cos, Metric& metric, Vec Xk, Vec T, Vec before);
  bool curved() const { return curved_; }
  // out = Xk + s T (+ s^2 C).
  PetscErrorCode predict(double s, Vec Xk, Vec T, Vec out) const;

private:
  OwnedVec C_;
  bool curved_ = false;
};

}  // namespace cgc::path
