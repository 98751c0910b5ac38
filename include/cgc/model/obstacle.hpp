#pragma once
// Rigid obstacles (MODEL.md §1, §4): for a point x, the signed distance r to the obstacle, the
// obstacle's unit outward normal n_p at the closest point, and their derivatives in x. This is
// the pointwise input of the contact traction t = T(r) n_p (E4).
#include <array>

#include <Eigen/Dense>

#include "cgc/core/math.hpp"

namespace cgc::model {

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

// A rigid half-space: the plane through `position` with unit outward normal n; points on the
// normal's side have r = n . (x - position) > 0.
class HalfSpace final : public RigidObstacle {
public:
  HalfSpace(const Vec3& point, const Vec3& normal);  // throws unless |normal| = 1
  Closest closest(const Vec3& x) const override;
  const Vec3& normal() const { return normal_; }

private:
  Vec3 normal_;
};

// A rigid sphere of radius R about `position`: r = |x - c| - R, n_p = (x - c)/|x - c|.
class Sphere final : public RigidObstacle {
public:
  Sphere(const Vec3& centre, double radius);  // throws unless radius > 0
  Closest closest(const Vec3& x) const override;  // throws at x = centre, where n_p is undefined
  double radius() const { return radius_; }

private:
  double radius_;
};

// A rigid four-sided pyramid (MODEL.md §4): tip at `position`, axis +z, the solid above the tip.
// Each face makes `half_angle` with the axis (Vickers: 68 degrees, 136 between opposite faces);
// `azimuth` turns it about the axis (0: face normals in the x-z and y-z planes). Outside, r is
// the distance to the closest feature (face, edge ray or tip) and n_p = (x - x_p)/r; inside,
// r = max over faces of the face-plane signed distance, with that face's normal.
class VickersPyramid final : public RigidObstacle {
public:
  static constexpr double vickers_half_angle = 68.0;  // degrees

  // Angles in degrees: half_angle in (0, 90), azimuth in [-180, 180]; throws otherwise.
  explicit VickersPyramid(const Vec3& tip, double half_angle = vickers_half_angle,
                          double azimuth = 0.0);
  Closest closest(const Vec3& x) const override;

  // Face i has the outward normal normals()[i] (azimuth + 90 i degrees); edge i, the ray from
  // the tip shared by faces i and i + 1 (mod 4), has the unit direction edges()[i].
  const std::array<Vec3, 4>& normals() const { return normals_; }
  const std::array<Vec3, 4>& edges() const { return edges_; }

private:
  Closest outside(const Vec3& y) const;
  Closest inside(const Vec3& y) const;
  std::array<Vec3, 4> normals_;
  std::array<Vec3, 4> edges_;
};

// A rigid circular cone: tip at `position`, axis +z, the solid above the tip, its surface at
// `half_angle` from the axis. Seen in the meridian plane of x (distance rho from the axis), the
// closest point is the tip where x lies behind it (its projection on the generator falls before
// the tip), else the foot on the generator; inside, r < 0 is the distance to the generator. The
// axisymmetric stand-in for the pyramid (indent scene, -indenter cone).
class Cone final : public RigidObstacle {
public:
  // half_angle in degrees, in (0, 90); throws otherwise.
  Cone(const Vec3& tip, double half_angle);
  Closest closest(const Vec3& x) const override;
  // The half-angle of the cone with the same cross-section area at every depth as a four-sided
  // pyramid of face half-angle `pyramid_half_angle` (degrees): pi tan^2 = 4 tan^2 (Vickers
  // 68 -> 70.3 degrees).
  static double equal_area_half_angle(double pyramid_half_angle);

private:
  double sin_, cos_;
};

}  // namespace cgc::model
