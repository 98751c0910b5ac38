#pragma once
// The relative error with which the material (test_material.cpp) and Q1P0 element
// (test_element.cpp) tests compare their derivatives and symmetries.
#include <algorithm>
#include <cmath>

namespace cgc::fixtures {

// |a - b| / max(|b|, scale): scale is the size below which b counts as zero.
template <class A, class B>
double rel_error(const A& a, const B& b, double scale) {
  return (a - b).norm() / std::max(b.norm(), scale);
}
inline double rel_error(double a, double b, double scale) {
  return std::abs(a - b) / std::max(std::abs(b), scale);
}

}  // namespace cgc::fixtures
