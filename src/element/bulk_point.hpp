#pragma once
// What the two bulk elements (q1p0.cpp, q2p1.cpp) share at a point: the condensed volumetric
// energy as a function of the element's dilatation theta, and the Cauchy stress from the
// element pressure and the isochoric (or small-strain deviatoric) part. Private to src/element.
#include "cgc/element/q1p0.hpp"
#include "cgc/model/material.hpp"

namespace cgc::element::bulk {

// The volumetric energy density as a function of theta, with its derivatives: finite (E8)
// U(theta); small K/2 (theta - 1)^2.
struct Volumetric {
  double U, dU, d2U;
};

inline Volumetric volumetric(const model::NeoHookean& m, Kinematics kin, double theta) {
  if (kin == Kinematics::finite)
    return {model::volumetric_energy(m, theta), model::volumetric_pressure(m, theta),
            model::volumetric_modulus(m, theta)};
  const double K = m.K(), e = theta - 1.0;
  return {0.5 * K * e * e, K * e, K};
}

// sigma = p I + (mu/J) dev(J^(-2/3) F F^T) (finite) or p I + 2 mu dev(eps) (small).
inline Mat3 point_stress(const model::NeoHookean& m, Kinematics kin, double pressure, const Mat3& F) {
  const Mat3 I = Mat3::Identity();
  if (kin == Kinematics::small) return pressure * I + model::small_strain_deviatoric_stress(m, F - I);
  return pressure * I + model::isochoric_cauchy_stress(m, F);
}

}  // namespace cgc::element::bulk
