#include "cgc/model/halfspace.hpp"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_integration.h>
#include <gsl/gsl_sf_ellint.h>

#include <cmath>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cgc/core/math.hpp"

namespace cgc::model::halfspace {

namespace {
constexpr double inf = std::numeric_limits<double>::infinity();

[[noreturn]] void fail(const std::string& what, double value) {
  std::ostringstream s;
  s.precision(17);
  s << "half-space oracle: " << what << ", got " << value;
  throw std::invalid_argument(s.str());
}

// The sag of a sphere of radius R at rho (0 for a flat), exact or parabolic.
double sag(Profile::Shape shape, double R, double rho) {
  if (!std::isfinite(R)) return 0.0;
  if (shape == Profile::Shape::paraboloid) return rho * rho / (2.0 * R);
  // R - sqrt(R^2 - rho^2) without the cancellation of the difference at small rho.
  return rho * rho / (R + std::sqrt((R - rho) * (R + rho)));
}

// GSL's complete elliptic integrals of modulus k (not the parameter m = k^2), errors as codes.
double elliptic(int (*f)(double, gsl_mode_t, gsl_sf_result*), double k) {
  gsl_sf_result r;
  const int status = f(k, GSL_PREC_DOUBLE, &r);
  if (status != GSL_SUCCESS) throw std::runtime_error(std::string("half-space oracle: GSL elliptic integral: ") + gsl_strerror(status));
  return r.val;
}
double ellint_K(double k) { return elliptic(&gsl_sf_ellint_Kcomp_e, k); }
double ellint_E(double k) { return elliptic(&gsl_sf_ellint_Ecomp_e, k); }

// The C1 map s in [0, 1] -> rho of graded_rings: slope m = fine_radius / s_f up to s_f, then
// rho = fine_radius + m (exp(b (s - s_f)) - 1) / b; b solves rho(1) = outer_radius.
struct RingMap {
  double fine_radius, s_f, m, b;
  double operator()(double s) const {
    if (s <= s_f) return m * s;
    const double x = s - s_f;
    return fine_radius + m * (std::abs(b * x) < 1e-12 ? x : std::expm1(b * x) / b);
  }
};

RingMap ring_map(double fine_radius, double outer_radius, double fine_fraction) {
  RingMap map{fine_radius, fine_fraction, fine_radius / fine_fraction, 0.0};
  const double D = 1.0 - fine_fraction, target = outer_radius - fine_radius;
  auto reach = [&](double b) { return map.m * (std::abs(b * D) < 1e-12 ? D : std::expm1(b * D) / b) - target; };
  // reach() grows with b: bracket its root, then bisect (a handful of flops, done once).
  double lo = -1.0, hi = 1.0;
  while (reach(lo) > 0) lo *= 2.0;
  while (reach(hi) < 0) hi *= 2.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (reach(mid) < 0 ? lo : hi) = mid;
  }
  map.b = 0.5 * (lo + hi);
  return map;
}
}  // namespace

double Profile::R() const { return std::isfinite(R2) ? R1 * R2 / (R1 + R2) : R1; }

double Profile::extent() const { return shape == Shape::paraboloid ? inf : std::min(R1, R2); }

double Profile::gap(double rho) const {
  if (!(rho >= 0 && rho <= extent())) fail("the gap needs 0 <= rho <= the profile's extent", rho);
  return sag(shape, R1, rho) + sag(shape, R2, rho);
}

void Profile::validate() const {
  if (!(R1 > 0 && std::isfinite(R1))) fail("R1 must be > 0 and finite", R1);
  if (!(R2 > 0)) fail("R2 must be > 0 (infinity: a flat)", R2);
}

const char* to_string(Profile::Shape shape) { return shape == Profile::Shape::sphere ? "sphere" : "paraboloid"; }

Rings graded_rings(int n, double fine_radius, double outer_radius, double fine_fraction) {
  if (n < 2) fail("the rings need n >= 2", n);
  if (!(fine_fraction > 0 && fine_fraction <= 1)) fail("the rings' fine_fraction must be in (0, 1]", fine_fraction);
  if (!(fine_radius > 0 && std::isfinite(outer_radius) && outer_radius >= fine_radius))
    fail("the rings need 0 < fine_radius <= outer_radius < infinity; outer_radius", outer_radius);
  if (fine_fraction == 1 && outer_radius != fine_radius) fail("with fine_fraction 1 the outer radius is the fine one", outer_radius);
  const RingMap map = fine_fraction < 1 ? ring_map(fine_radius, outer_radius, fine_fraction) : RingMap{fine_radius, 1.0, fine_radius, 0.0};
  Rings rings;
  for (int j = 0; j <= n; ++j) rings.edge.push_back(j == n ? outer_radius : map(double(j) / n));
  for (int j = 0; j < n; ++j) {
    const double lo = rings.edge[j], hi = rings.edge[j + 1];
    rings.centre.push_back(0.5 * (lo + hi));
    rings.area.push_back(pi * (hi - lo) * (hi + lo));
  }
  return rings;
}

double disc_displacement(double rho, double a) {
  if (a == 0) return 0.0;
  if (rho == a) return 4.0 * a / pi;  // both forms: E(1) = 1, and (1 - k^2) K(k) -> 0
  if (rho < a) return 4.0 * a / pi * ellint_E(rho / a);
  const double k = a / rho;
  return 4.0 * rho / pi * (ellint_E(k) - (1.0 - k) * (1.0 + k) * ellint_K(k));
}

Eigen::MatrixXd influence_matrix(const Rings& rings, double E_star) {
  const int n = rings.size();
  Eigen::MatrixXd C(n, n);
  for (int i = 0; i < n; ++i) {
    double inside = 0.0;  // the disc of radius edge[j], carried from ring j - 1
    for (int j = 0; j < n; ++j) {
      const double outside = disc_displacement(rings.centre[i], rings.edge[j + 1]);
      C(i, j) = (outside - inside) / E_star;
      inside = outside;
    }
  }
  return C;
}

HalfSpace::HalfSpace(const Profile& profile, const InteractionLaw& law, double E_star, Rings rings)
    : profile_(profile), law_(law), E_star_(E_star), rings_(std::move(rings)) {
  profile_.validate();
  law_.validate();
  if (!(E_star > 0 && std::isfinite(E_star))) fail("E* must be > 0 and finite", E_star);
  if (rings_.size() < 2 || !(rings_.edge.back() <= profile_.extent()))
    fail("the rings must end within the profile's extent; outer radius", rings_.edge.empty() ? 0.0 : rings_.edge.back());
  g_.resize(size());
  for (int i = 0; i < size(); ++i) g_(i) = profile_.gap(rings_.centre[i]);
  C_ = influence_matrix(rings_, E_star_);
}

Eigen::VectorXd HalfSpace::undeformed_gap(double u) const { return g_.array() - u; }

Eigen::VectorXd HalfSpace::residual(const Eigen::VectorXd& h, double u) const {
  return h - undeformed_gap(u) - C_ * traction(h);
}

Eigen::MatrixXd HalfSpace::jacobian(const Eigen::VectorXd& h) const {
  Eigen::MatrixXd J = -C_ * traction_slope(h).asDiagonal();
  J.diagonal().array() += 1.0;
  return J;
}

Eigen::VectorXd HalfSpace::traction(const Eigen::VectorXd& h) const {
  Eigen::VectorXd t(size());
  for (int i = 0; i < size(); ++i) t(i) = surface_traction(law_, h(i)).value;
  return t;
}

Eigen::VectorXd HalfSpace::traction_slope(const Eigen::VectorXd& h) const {
  Eigen::VectorXd t(size());
  for (int i = 0; i < size(); ++i) t(i) = surface_traction(law_, h(i)).derivative;
  return t;
}

double HalfSpace::load(const Eigen::VectorXd& h) const {
  return traction(h).dot(Eigen::Map<const Eigen::VectorXd>(rings_.area.data(), size()));
}

Eigen::VectorXd HalfSpace::load_gradient(const Eigen::VectorXd& h) const {
  return traction_slope(h).cwiseProduct(Eigen::Map<const Eigen::VectorXd>(rings_.area.data(), size()));
}

double HalfSpace::contact_radius(const Eigen::VectorXd& h) const {
  const Eigen::VectorXd t = traction(h);
  for (int i = size() - 1; i >= 0; --i)
    if (t(i) > 0) {
      if (i == size() - 1) return rings_.centre[i];
      const double r = rings_.centre[i], r1 = rings_.centre[i + 1];
      return r + (r1 - r) * t(i) / (t(i) - t(i + 1));
    }
  return 0.0;
}

double HalfSpace::load_beyond(const Eigen::VectorXd& h, double rho) const {
  const Eigen::VectorXd t = traction(h);
  double P = 0.0;
  for (int i = 0; i < size(); ++i)
    if (rings_.centre[i] > rho) P += t(i) * rings_.area[i];
  return P;
}

double tabor_parameter(const InteractionLaw& law, double R, double E_star) {
  const double dgamma = work_of_adhesion(law), z0 = equilibrium_gap(law);
  return std::cbrt(R * dgamma * dgamma / (E_star * E_star * z0 * z0 * z0));
}

double truncated_load(const HalfSpace& system, double u) {
  const double from = system.rings().edge.back(), to = system.profile().extent();
  if (!(to > from)) return 0.0;
  std::function<double(double)> f = [&](double rho) {
    return 2.0 * pi * rho * surface_traction(system.law(), system.profile().gap(rho) - u).value;
  };
  gsl_function fn{[](double x, void* p) { return (*static_cast<std::function<double(double)>*>(p))(x); }, &f};
  gsl_error_handler_t* previous = gsl_set_error_handler_off();
  std::unique_ptr<gsl_integration_workspace, decltype(&gsl_integration_workspace_free)> ws(
      gsl_integration_workspace_alloc(1000), &gsl_integration_workspace_free);
  double value = 0, error = 0;
  const int status = std::isfinite(to) ? gsl_integration_qags(&fn, from, to, 0.0, 1e-8, 1000, ws.get(), &value, &error)
                                       : gsl_integration_qagiu(&fn, from, 0.0, 1e-8, 1000, ws.get(), &value, &error);
  gsl_set_error_handler(previous);
  if (status != GSL_SUCCESS) throw std::runtime_error(std::string("half-space oracle: truncated load: ") + gsl_strerror(status));
  return value;
}

}  // namespace cgc::model::halfspace
