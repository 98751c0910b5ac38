#pragma once
// Rigid obstacles (MODEL.md §1, §4): for a point x, the signed distance r to the obstacle, the
// obstacle's unit outward normal n_p at the closest point, and their derivatives in x. This is
// the pointwise input of the contact traction t = T(r) n_p (E4).
#include <Eigen/Dense>

namespace cgc {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

// The closest point of a neighbour surface, seen from a query point x.
struct Closest {
  double r = 0;      // signed distance, positive outside the obstacle
  Vec3 n_p;          // unit outward normal of the obstacle at the closest point
  Vec3 dr_dx;        // d r / d x
  Mat3 dn_dx;        // d n_p / d x  (row i: component i of n_p)
};

class RigidObstacle {
public:
  virtual ~RigidObstacle() = default;
  // `position` is the obstacle's reference point in the current configuration: the plane's
  // point, the sphere's centre, the pyramid's tip. The path controller moves it.
  virtual Closest closest(const Vec3& x) const = 0;
  Vec3 position = Vec3::Zero();
};

}  // namespace cgc
