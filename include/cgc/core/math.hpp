#pragma once
// The vocabulary every layer shares: 3-vectors and 3x3 tensors (Eigen, fixed size) and pi.
#include <Eigen/Dense>

namespace cgc {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

constexpr double pi = 3.14159265358979323846;

}  // namespace cgc
