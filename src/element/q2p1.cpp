#include "cgc/element/q2p1.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "bulk_point.hpp"

#include "cgc/element/shape_q2.hpp"

namespace cgc::element {

namespace {
using bulk::point_stress;
using bulk::volumetric;
using bulk::Volumetric;

using Shape = BiquadraticQuad;
using Coords = AxisymQ2Coords;
using Vector = AxisymQ2Vector;
using Matrix = AxisymQ2Matrix;
constexpr int nodes = Shape::nodes, ngauss = 9;

constexpr double gauss_abscissa = 0.77459666924148337704;  // sqrt(3/5): 3-point Gauss-Legendre
constexpr double gauss_weight(int s) { return s == 0 ? 8.0 / 9.0 : 5.0 / 9.0; }

constexpr int flat(int i, int j) { return 3 * i + j; }

// The P1 basis (1, (R - Rc)/L, (Z - Zc)/L) at a point; L, the element's size, only scales the
// Gram matrix towards the identity (its span is that of {1, R, Z}).
using Modes = Eigen::Vector3d;

struct ModesFrame {
  Eigen::Vector2d centre;  // (Rc, Zc): the centre node
  double size;             // L: the sum of the diagonals
};

ModesFrame modes_frame(const Coords& X) {
  return {X.col(8), (X.col(2) - X.col(0)).norm() + (X.col(3) - X.col(1)).norm()};
}

Modes basis_at(const Eigen::Vector2d& centre, double size, const Eigen::Vector2d& X) {
  const Eigen::Vector2d d = (X - centre) / size;
  return Modes(1.0, d(0), d(1));
}

// One Gauss point of the reference element: g rows dN_a/dR, dN_a/dZ, N_a/R; dV the weighted
// reference volume 2 pi R det(dX/dxi) w; X the reference position.
struct Point {
  Eigen::Matrix<double, 3, nodes> g;
  double dV;
  Eigen::Vector2d X;
};

bool reference_point(const Coords& X, int q, Point& p) {
  const Shape::Point xi = gauss_abscissa * Shape::node(q);
  const Shape::Gradients dN_dxi = Shape::gradients(xi);
  const Eigen::Matrix2d J0 = X * dN_dxi.transpose();
  const double det = J0.determinant();
  const Shape::Values N = Shape::values(xi);
  p.X = X * N;
  if (!(det > 0) || !(p.X(0) > 0)) return false;
  p.g.topRows<2>() = J0.inverse().transpose() * dN_dxi;
  p.g.row(2) = N.transpose() / p.X(0);
  const double w = gauss_weight(Shape::coordinate(q, 0)) * gauss_weight(Shape::coordinate(q, 1));
  p.dV = 2 * pi * p.X(0) * det * w;
  return true;
}

Mat3 deformation(const Coords& x, const Point& p) {
  Mat3 F = Mat3::Zero();
  F.topLeftCorner<2, 2>() = x * p.g.topRows<2>().transpose();
  F(2, 2) = x.row(0).dot(p.g.row(2));
  return F;
}

// The nonzero components of vec(F) (material.hpp's order): F_rR, F_rZ, F_zR, F_zZ, F_tt.
constexpr int active[5] = {flat(0, 0), flat(0, 1), flat(1, 0), flat(1, 1), flat(2, 2)};
using Operator = Eigen::Matrix<double, 5, 2 * nodes>;
using Active = Eigen::Matrix<double, 5, 1>;

// B = d(active components of F) / d(dofs).
Operator gradient_operator(const Point& p) {
  Operator B = Operator::Zero();
  for (int b = 0; b < nodes; ++b) {
    B(0, 2 * b) = B(2, 2 * b + 1) = p.g(0, b);
    B(1, 2 * b) = B(3, 2 * b + 1) = p.g(1, b);
    B(4, 2 * b) = p.g(2, b);
  }
  return B;
}

Active active_part(const Mat3& P) { return Active(P(0, 0), P(0, 1), P(1, 0), P(1, 1), P(2, 2)); }

Eigen::Matrix<double, 5, 5> active_part(const model::Mat9& A) {
  Eigen::Matrix<double, 5, 5> A5;
  for (int r = 0; r < 5; ++r)
    for (int c = 0; c < 5; ++c) A5(r, c) = A(active[r], active[c]);
  return A5;
}

// Reference geometry, deformation and the dilatation J (finite det F, small 1 + tr(grad u)) at
// the Gauss points, the P1 basis there and the inverse of its Gram matrix M.
struct State {
  std::array<Point, ngauss> points;
  std::array<Mat3, ngauss> F;
  std::array<double, ngauss> J;
  std::array<Modes, ngauss> phi;
  ModesFrame frame;
  Eigen::Matrix3d M_inv;
};

void set_modes(const Coords& X, State& s) {
  s.frame = modes_frame(X);
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (int q = 0; q < ngauss; ++q) {
    s.phi[q] = basis_at(s.frame.centre, s.frame.size, s.points[q].X);
    M.noalias() += s.points[q].dV * s.phi[q] * s.phi[q].transpose();
  }
  s.M_inv = M.inverse();  // M is positive definite: 9 points, not collinear, dV > 0
}

ElementStatus kinematics(Kinematics kin, const Coords& X, const Coords& x, State& s) {
  for (int q = 0; q < ngauss; ++q) {
    if (!reference_point(X, q, s.points[q])) return ElementStatus::degenerate_reference;
    const Mat3& F = s.F[q] = deformation(x, s.points[q]);
    if (kin == Kinematics::small) {
      s.J[q] = F.trace() - 2.0;
      continue;
    }
    s.J[q] = F.determinant();
    if (!(F(2, 2) > 0) || !(s.J[q] > 0)) return ElementStatus::inverted;
  }
  set_modes(X, s);
  return ElementStatus::ok;
}

// The P1 coefficients of Pr(v) for the values v at the Gauss points: M^-1 int phi v dV.
Modes projection(const State& s, const std::array<double, ngauss>& v) {
  Modes moment = Modes::Zero();
  for (int q = 0; q < ngauss; ++q) moment += s.points[q].dV * v[q] * s.phi[q];
  return s.M_inv * moment;
}

// The condensed volumetric part: theta = Pr(J) at the points, the energy int U(theta) dV, the
// multiplier p = Pr(U'(theta)) at the points and H = int U''(theta) phi phi^T dV.
struct Condensed {
  double energy = 0;
  std::array<double, ngauss> pressure;
  Modes pressure_modes;
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
};

bool condense(const model::NeoHookean& m, Kinematics kin, const State& s, Condensed& c) {
  const Modes theta_modes = projection(s, s.J);
  std::array<double, ngauss> dU;
  for (int q = 0; q < ngauss; ++q) {
    const double theta = s.phi[q].dot(theta_modes);
    if (kin == Kinematics::finite && !(theta > 0)) return false;
    const Volumetric vol = volumetric(m, kin, theta);
    const double dV = s.points[q].dV;
    c.energy += dV * vol.U;
    dU[q] = vol.dU;
    c.H.noalias() += dV * vol.d2U * s.phi[q] * s.phi[q].transpose();
  }
  c.pressure_modes = projection(s, dU);
  for (int q = 0; q < ngauss; ++q) c.pressure[q] = s.phi[q].dot(c.pressure_modes);
  return true;
}

// The pointwise part at a Gauss point: the isochoric (finite) or deviatoric (small) energy
// density W, its stress P = dW/dF, dJ/dF, and the tangent dP/dF + p d2J/dF2.
struct Pointwise {
  double W;
  Mat3 P, dJ;
  model::Mat9 A;
};

Pointwise pointwise(const model::NeoHookean& m, Kinematics kin, const Mat3& F, double p,
                    bool tangent) {
  Pointwise w;
  if (kin == Kinematics::finite) {
    w = {model::isochoric_energy(m, F), model::isochoric_piola(m, F),
         model::determinant_gradient(F), model::Mat9::Zero()};
    if (tangent) w.A = model::isochoric_tangent(m, F) + p * model::determinant_hessian(F);
    return w;
  }
  const Mat3 H = F - Mat3::Identity();
  w = {model::small_strain_deviatoric_energy(m, H), model::small_strain_deviatoric_stress(m, H),
       Mat3::Identity(), model::Mat9::Zero()};
  if (tangent) w.A = model::small_strain_deviatoric_tangent(m);
  return w;
}

// G = int phi dJ/dx^T dV, so that d Pr(J) / dx = M^-1 G: adds Gauss point q's term, dJ = dJ/dF there.
using Moments = Eigen::Matrix<double, 3, 2 * nodes>;
void add_dilatation_moment(const State& s, int q, const Operator& B, const Mat3& dJ, Moments& G) {
  G.noalias() += (s.points[q].dV * s.phi[q]) * (B.transpose() * active_part(dJ)).transpose();
}

// Adds the pointwise part of Gauss point q to energy, force and tangent, and its term to G.
void add_point(const model::NeoHookean& m, Kinematics kin, const State& s, const Condensed& c,
               int q, double& energy, Vector& f, Moments& G, Matrix* K) {
  const double dV = s.points[q].dV;
  const Operator B = gradient_operator(s.points[q]);
  const Pointwise w = pointwise(m, kin, s.F[q], c.pressure[q], K != nullptr);
  energy += dV * w.W;
  f.noalias() += dV * B.transpose() * active_part(w.P);
  add_dilatation_moment(s, q, B, w.dJ, G);
  if (!K) return;
  const Eigen::Matrix<double, 5, 5> A5 = dV * active_part(w.A);
  K->noalias() += B.transpose().lazyProduct((A5 * B).eval());
}

ElementStatus evaluate(const model::NeoHookean& m, Kinematics kin, const Coords& X,
                       const Coords& x, double& energy, Vector& f, Matrix* K) {
  f.setZero();
  if (K) K->setZero();
  energy = std::numeric_limits<double>::infinity();
  State s;
  const ElementStatus status = kinematics(kin, X, x, s);
  if (status != ElementStatus::ok) return status;
  Condensed c;
  if (!condense(m, kin, s, c)) return ElementStatus::inverted;
  energy = c.energy;
  Moments G = Moments::Zero();
  for (int q = 0; q < ngauss; ++q) add_point(m, kin, s, c, q, energy, f, G, K);
  // int U'(theta) dtheta dV = int p dJ dV (Pr is self-adjoint in dV), and dtheta = phi^T M^-1 G.
  f.noalias() += G.transpose() * c.pressure_modes;
  if (K) {
    const Eigen::Matrix<double, 3, 2 * nodes> MG = s.M_inv * G;
    K->noalias() += MG.transpose() * c.H * MG;
  }
  return ElementStatus::ok;
}

}  // namespace

ElementStatus axisym_q2p1(const model::NeoHookean& mat, Kinematics kin, const AxisymQ2Coords& X,
                          const AxisymQ2Coords& x, double& energy, AxisymQ2Vector& force,
                          AxisymQ2Matrix* tangent) {
  return evaluate(mat, kin, X, x, energy, force, tangent);
}

ElementStatus axisym_q2p1_stress(const model::NeoHookean& mat, Kinematics kin,
                                 const AxisymQ2Coords& X, const AxisymQ2Coords& x,
                                 AxisymQ2P1Stress& out) {
  out.pressure.fill(0.0);
  for (Mat3& S : out.gauss) S.setZero();
  State s;
  const ElementStatus status = kinematics(kin, X, x, s);
  if (status != ElementStatus::ok) return status;
  Condensed c;
  if (!condense(mat, kin, s, c)) return ElementStatus::inverted;
  for (int q = 0; q < ngauss; ++q) {
    out.pressure[q] = c.pressure[q];
    out.gauss[q] = point_stress(mat, kin, c.pressure[q], s.F[q]);
  }
  return ElementStatus::ok;
}

Eigen::Vector3d ProjectedDilatation::basis(const Eigen::Vector2d& X) const {
  return basis_at(centre, size, X);
}

ElementStatus axisym_q2p1_dilatation(Kinematics kin, const AxisymQ2Coords& X, const AxisymQ2Coords& x,
                                     ProjectedDilatation* theta) {
  if (kin != Kinematics::finite)
    throw std::invalid_argument("axisym_q2p1_dilatation: only finite kinematics has current densities");
  *theta = ProjectedDilatation{};
  State s;
  const ElementStatus status = kinematics(kin, X, x, s);
  if (status != ElementStatus::ok) return status;
  const Modes modes = projection(s, s.J);
  Moments G = Moments::Zero();
  for (int q = 0; q < ngauss; ++q) {
    if (!(s.phi[q].dot(modes) > 0)) return ElementStatus::inverted;
    add_dilatation_moment(s, q, gradient_operator(s.points[q]), model::determinant_gradient(s.F[q]), G);
  }
  *theta = {modes, s.M_inv * G, s.frame.centre, s.frame.size};
  return ElementStatus::ok;
}

AxisymQ2Coords axisym_q2_gauss_points(const AxisymQ2Coords& X) {
  AxisymQ2Coords P;
  for (int q = 0; q < ngauss; ++q) P.col(q) = X * Shape::values(gauss_abscissa * Shape::node(q));
  return P;
}

}  // namespace cgc::element
