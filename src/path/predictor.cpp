#include "cgc/path/predictor.hpp"

#include <cmath>

namespace cgc::path {

PetscErrorCode Predictor::setup(Vec X) {
  PetscFunctionBeginUser;
  PetscCall(VecDuplicate(X, C_.address()));
  curved_ = false;
  PetscFunctionReturn(0);
}

PetscErrorCode Predictor::bend(Kind kind, double turn_cos, Metric& metric, Vec Xk, Vec T, Vec before) {
  double s_b, h;
  PetscFunctionBeginUser;
  curved_ = false;
  if (kind == Kind::tangent || !before) PetscFunctionReturn(0);
  PetscCall(VecWAXPY(C_, -1.0, Xk, before));
  PetscCall(metric.norm(C_, &h));
  PetscCall(metric.dot(C_, T, &s_b));
  if (!(h > 0 && std::abs(s_b) >= turn_cos * h)) PetscFunctionReturn(0);
  PetscCall(VecAXPBY(C_, -1.0 / s_b, 1.0 / (s_b * s_b), T));  // C = (X_b - X_k - s_b T) / s_b^2
  curved_ = true;
  PetscFunctionReturn(0);
}

PetscErrorCode Predictor::predict(double s, Vec Xk, Vec T, Vec out) const {
  PetscFunctionBeginUser;
  PetscCall(VecWAXPY(out, s, T, Xk));
  if (curved_) PetscCall(VecAXPY(out, s * s, C_));
  PetscFunctionReturn(0);
}

}  // namespace cgc::path
