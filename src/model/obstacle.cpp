#include "cgc/model/obstacle.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cgc::model {

namespace {
constexpr double degree = pi / 180.0;

void require(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

// The closest point is a single point p (edge or tip) seen from y at distance |y - p| > 0:
// n_p = (y - p)/r, and dn/dx = P/r with P the projector onto the directions that move n_p
// (I - n n^T at the tip; minus e e^T as well along an edge, where p slides with x).
Closest from_point(const Vec3& offset, const Mat3& projector) {
  Closest c;
  c.r = offset.norm();
  c.n_p = offset / c.r;
  c.dr_dx = c.n_p;
  c.dn_dx = (projector - c.n_p * c.n_p.transpose()) / c.r;
  return c;
}

// The closest point lies on a plane with unit normal n at signed distance s: n_p is constant.
Closest from_plane(double s, const Vec3& n) {
  Closest c;
  c.r = s;
  c.n_p = n;
  c.dr_dx = n;
  c.dn_dx.setZero();
  return c;
}
}  // namespace

HalfSpace::HalfSpace(const Vec3& point, const Vec3& normal) : normal_(normal) {
  require(std::abs(normal.norm() - 1.0) <= 1e-12,
          "HalfSpace: normal must be a unit vector (| |normal| - 1 | <= 1e-12), got |normal| = " +
              std::to_string(normal.norm()));
  position = point;
}

Closest HalfSpace::closest(const Vec3& x) const {
  return from_plane(normal_.dot(x - position), normal_);
}

Sphere::Sphere(const Vec3& centre, double radius) : radius_(radius) {
  require(radius > 0 && std::isfinite(radius),
          "Sphere: radius must be finite and > 0, got " + std::to_string(radius));
  position = centre;
}

Closest Sphere::closest(const Vec3& x) const {
  const Vec3 d = x - position;
  const double rho = d.norm();
  require(rho > 0, "Sphere::closest: x must differ from the centre, where n_p is undefined");
  Closest c;
  c.r = rho - radius_;
  c.n_p = d / rho;
  c.dr_dx = c.n_p;
  // n_p = d/|d| turns about the centre, so its derivative has the lever |x - c|, not r.
  c.dn_dx = (Mat3::Identity() - c.n_p * c.n_p.transpose()) / rho;
  return c;
}

VickersPyramid::VickersPyramid(const Vec3& tip, double half_angle, double azimuth) {
  require(half_angle > 0 && half_angle < 90,
          "VickersPyramid: half_angle must be in (0, 90) degrees, got " +
              std::to_string(half_angle));
  require(azimuth >= -180 && azimuth <= 180,
          "VickersPyramid: azimuth must be in [-180, 180] degrees, got " + std::to_string(azimuth));
  position = tip;
  // A face holds the axis direction tilted by half_angle towards its azimuth theta, so its
  // outward normal is that direction turned by 90 degrees away from the axis.
  const double a = half_angle * degree;
  for (int i = 0; i < 4; ++i) {
    const double theta = azimuth * degree + i * 0.5 * pi;
    normals_[i] = Vec3(std::cos(a) * std::cos(theta), std::cos(a) * std::sin(theta), -std::sin(a));
  }
  for (int i = 0; i < 4; ++i) {
    // The edge lies in both face planes; in this order its z component is cos^2(a) > 0, so
    // it opens upward with the solid.
    edges_[i] = normals_[i].cross(normals_[(i + 1) % 4]).normalized();
  }
}

Closest VickersPyramid::closest(const Vec3& x) const {
  const Vec3 y = x - position;
  for (const Vec3& n : normals_)
    if (n.dot(y) > 0) return outside(y);
  return inside(y);
}

// The pyramid is a convex cone, so the distance from an outside point is the least distance to
// its closed faces: a face plane where the foot lies on the face, else an edge ray or the tip.
Closest VickersPyramid::outside(const Vec3& y) const {
  enum class Feature { tip, edge, face } feature = Feature::tip;
  int which = 0;
  double best = y.norm();
  for (int j = 0; j < 4; ++j) {
    const double t = edges_[j].dot(y);
    const double d = (y - t * edges_[j]).norm();
    if (t > 0 && d < best) {
      best = d;
      feature = Feature::edge;
      which = j;
    }
  }
  for (int i = 0; i < 4; ++i) {
    const double s = normals_[i].dot(y);
    const Vec3 foot = y - s * normals_[i];
    const bool on_face =
        normals_[(i + 3) % 4].dot(foot) <= 0 && normals_[(i + 1) % 4].dot(foot) <= 0;
    if (s > 0 && on_face && s <= best) {
      best = s;
      feature = Feature::face;
      which = i;
    }
  }
  switch (feature) {
    case Feature::face:
      return from_plane(best, normals_[which]);
    case Feature::edge: {
      const Vec3& e = edges_[which];
      return from_point(y - e.dot(y) * e, Mat3::Identity() - e * e.transpose());
    }
    case Feature::tip:
      break;
  }
  return from_point(y, Mat3::Identity());
}

// Inside a convex polyhedron the nearest boundary point is the foot on the nearest face plane.
Closest VickersPyramid::inside(const Vec3& y) const {
  int nearest = 0;
  for (int i = 1; i < 4; ++i)
    if (normals_[i].dot(y) > normals_[nearest].dot(y)) nearest = i;
  return from_plane(normals_[nearest].dot(y), normals_[nearest]);
}

Cone::Cone(const Vec3& tip, double half_angle) {
  require(half_angle > 0 && half_angle < 90,
          "Cone: half_angle must be in (0, 90) degrees, got " + std::to_string(half_angle));
  position = tip;
  sin_ = std::sin(half_angle * degree);
  cos_ = std::cos(half_angle * degree);
}

double Cone::equal_area_half_angle(double pyramid_half_angle) {
  return std::atan(2 * std::tan(pyramid_half_angle * degree) / std::sqrt(pi)) / degree;
}

Closest Cone::closest(const Vec3& x) const {
  const Vec3 y = x - position;
  const double rho = std::hypot(y(0), y(1));
  Closest c;
  if (rho * sin_ + y(2) * cos_ <= 0) {  // behind the tip: the tip is the closest point
    const double d = y.norm();
    require(d > 0, "Cone::closest: x must differ from the tip, where n_p is undefined");
    c.r = d;
    c.n_p = c.dr_dx = y / d;
    c.dn_dx = (Mat3::Identity() - c.n_p * c.n_p.transpose()) / d;
    return c;
  }
  // The generator's outward normal cos e_rho - sin e_z; it turns with the azimuth of x only,
  // at the rate cos / rho. On the axis (inside, above the tip) e_rho is any direction: take e_x
  // there and no turning (a point of a body there has gone through the cone's tip).
  const Vec3 e_rho = rho > 0 ? Vec3(y(0) / rho, y(1) / rho, 0) : Vec3(1, 0, 0);
  c.r = rho * cos_ - y(2) * sin_;
  c.n_p = c.dr_dx = cos_ * e_rho - sin_ * Vec3::UnitZ();
  c.dn_dx.setZero();
  if (rho > 0) {
    const Vec3 e_phi(-e_rho(1), e_rho(0), 0);
    c.dn_dx = (cos_ / rho) * e_phi * e_phi.transpose();
  }
  return c;
}

}  // namespace cgc::model
