#include "cgc/element/q1p0.hpp"

#include <cmath>
#include <limits>

#include "bulk_point.hpp"

#include "cgc/element/shape.hpp"

namespace cgc::element {

namespace {
using bulk::point_stress;
using bulk::volumetric;
using bulk::Volumetric;

constexpr double gauss_abscissa = 0.57735026918962576451;  // 1/sqrt(3): 2-point Gauss-Legendre

constexpr int flat(int i, int j) { return 3 * i + j; }

// One quadrature point of the reference element: g maps nodal coordinates to F (its meaning is
// the family's), dV is the weighted reference volume.
template <int NN>
struct Point {
  Eigen::Matrix<double, 3, NN> g;
  double dV;
};

// Trilinear hexahedron: g(J, a) = dN_a/dX_J, F = x g^T.
struct Hex {
  static constexpr int nodes = 8, ngauss = 8;
  using Coords = HexCoords;
  using Vector = HexVector;
  using Matrix = HexMatrix;
  using Shape = TrilinearHex;
  using Natural = Shape::Point;

  static bool reference_point(const Coords& X, const Natural& xi, Point<8>& p) {
    const Shape::Gradients dN_dxi = Shape::gradients(xi);
    const Mat3 J0 = X * dN_dxi.transpose();
    const double det = J0.determinant();
    if (!(det > 0)) return false;
    p.g = J0.inverse().transpose() * dN_dxi;
    p.dV = det;  // the 2x2x2 Gauss weights are 1
    return true;
  }

  static Mat3 deformation(const Coords& x, const Point<8>& p) { return x * p.g.transpose(); }
  static bool orientation_ok(const Mat3& F) { return F.determinant() > 0; }

  // f(3a + i) += w P_iJ g(J, a)
  static void add_force(const Mat3& P, const Point<8>& p, double w, Vector& f) {
    for (int a = 0; a < 8; ++a) f.segment<3>(3 * a) += w * P * p.g.col(a);
  }

  // K(3a + i, 3b + k) += w g(J, a) A(3i + J, 3k + L) g(L, b), using the sparsity of B, for the
  // blocks a >= b only (complete_tangent mirrors them: A is symmetric): with
  // c = A(:, 3k + L) g(L, b) and C(J, i) = c(3i + J), column 3b + k of block a is C^T g_a.
  static void add_tangent(const model::Mat9& A, const Point<8>& p, double w, Matrix& K) {
    for (int b = 0; b < 8; ++b)
      for (int k = 0; k < 3; ++k) {
        const model::Vec9 c = w * (A.middleCols<3>(3 * k) * p.g.col(b));
        const Mat3 Ct = Eigen::Map<const Mat3>(c.data()).transpose();
        for (int a = b; a < 8; ++a) K.block<3, 1>(3 * a, 3 * b + k) += Ct * p.g.col(a);
      }
  }
  static void add_point_tangent(const model::IsochoricPoint& q, double pressure, const Point<8>& p, double w,
                                Matrix& K) {
    add_tangent(q.tangent(pressure), p, w, K);
  }
  // Upper blocks from the lower ones.
  static void complete_tangent(Matrix& K) {
    for (int b = 1; b < 8; ++b)
      K.block<3, 24>(3 * b - 3, 0).rightCols(24 - 3 * b) =
          K.block<24, 3>(0, 3 * b - 3).bottomRows(24 - 3 * b).transpose();
  }
};

// Axisymmetric bilinear quad: g rows dN_a/dR, dN_a/dZ, N_a/R; the hoop stretch r/R is F(2, 2).
struct Axisym {
  static constexpr int nodes = 4, ngauss = 4;
  using Coords = AxisymCoords;
  using Vector = AxisymVector;
  using Matrix = AxisymMatrix;
  using Shape = BilinearQuad;
  using Natural = Shape::Point;

  static bool reference_point(const Coords& X, const Natural& xi, Point<4>& p) {
    const Shape::Gradients dN_dxi = Shape::gradients(xi);
    const Eigen::Matrix2d J0 = X * dN_dxi.transpose();
    const double det = J0.determinant();
    const Shape::Values N = Shape::values(xi);
    const double R = X.row(0).dot(N);
    if (!(det > 0) || !(R > 0)) return false;
    p.g.topRows<2>() = J0.inverse().transpose() * dN_dxi;
    p.g.row(2) = N.transpose() / R;
    p.dV = 2 * pi * R * det;  // the 2x2 Gauss weights are 1
    return true;
  }

  static Mat3 deformation(const Coords& x, const Point<4>& p) {
    Mat3 F = Mat3::Zero();
    F.topLeftCorner<2, 2>() = x * p.g.topRows<2>().transpose();
    F(2, 2) = x.row(0).dot(p.g.row(2));
    return F;
  }
  static bool orientation_ok(const Mat3& F) { return F(2, 2) > 0 && F.determinant() > 0; }

  // The nonzero components of vec(F) (material.hpp's order): F_rR, F_rZ, F_zR, F_zZ, F_tt.
  static constexpr std::array<int, 5> active{flat(0, 0), flat(0, 1), flat(1, 0), flat(1, 1), flat(2, 2)};
  using Operator = Eigen::Matrix<double, 5, 8>;

  // B = d(active components of F) / d(dofs).
  static Operator gradient_operator(const Point<4>& p) {
    Operator B = Operator::Zero();
    for (int b = 0; b < 4; ++b) {
      B(0, 2 * b) = B(2, 2 * b + 1) = p.g(0, b);
      B(1, 2 * b) = B(3, 2 * b + 1) = p.g(1, b);
      B(4, 2 * b) = p.g(2, b);
    }
    return B;
  }

  static void add_force(const Mat3& P, const Point<4>& p, double w, Vector& f) {
    const Eigen::Matrix<double, 5, 1> P5(P(0, 0), P(0, 1), P(1, 0), P(1, 1), P(2, 2));
    f.noalias() += w * gradient_operator(p).transpose() * P5;
  }
  static void add_tangent(const model::Mat9& A, const Point<4>& p, double w, Matrix& K) {
    Eigen::Matrix<double, 5, 5> A5;
    for (int r = 0; r < 5; ++r)
      for (int c = 0; c < 5; ++c) A5(r, c) = A(active[r], active[c]);
    add_active_tangent(A5, p, w, K);
  }
  // Finite strain: only the 5 x 5 part is formed.
  static void add_point_tangent(const model::IsochoricPoint& q, double pressure, const Point<4>& p, double w,
                                Matrix& K) {
    add_active_tangent(q.tangent<5>(pressure, active), p, w, K);
  }
  static void add_active_tangent(const Eigen::Matrix<double, 5, 5>& A5, const Point<4>& p, double w, Matrix& K) {
    const Operator B = gradient_operator(p);
    K.noalias() += w * B.transpose().lazyProduct((A5 * B).eval());
  }
  static void complete_tangent(Matrix&) {}  // add_tangent fills all of K
};

// Reference geometry and deformation at the Gauss points, reference volume V and current
// (finite) or linearised (small) volume v.
template <class El>
struct State {
  std::array<Point<El::nodes>, El::ngauss> points;
  std::array<Mat3, El::ngauss> F;
  double V = 0, v = 0;
};

template <class El>
ElementStatus kinematics(Kinematics kin, const typename El::Coords& X,
                         const typename El::Coords& x, State<El>& s) {
  for (int q = 0; q < El::ngauss; ++q) {
    Point<El::nodes>& p = s.points[q];
    if (!El::reference_point(X, gauss_abscissa * El::Shape::node(q), p))
      return ElementStatus::degenerate_reference;
    s.F[q] = El::deformation(x, p);
    s.V += p.dV;
    if (kin == Kinematics::small) {
      s.v += (s.F[q].trace() - 2.0) * p.dV;  // 1 + tr(grad u)
      continue;
    }
    if (!El::orientation_ok(s.F[q])) return ElementStatus::inverted;
    s.v += s.F[q].determinant() * p.dV;
  }
  if (kin == Kinematics::finite && !(s.v > 0)) return ElementStatus::inverted;
  return ElementStatus::ok;
}

// Adds the pointwise (isochoric or deviatoric) part of one Gauss point to energy, force and
// tangent, and dv/dx to b; U'(theta) d2v/dx2 enters the tangent here as well.
template <class El>
void add_point(const model::NeoHookean& m, Kinematics kin, const Volumetric& vol, const Mat3& F,
               const Point<El::nodes>& p, double& energy, typename El::Vector& f,
               typename El::Vector& b, typename El::Matrix* K) {
  if (kin == Kinematics::finite) {
    const model::IsochoricPoint point(m, F);
    energy += p.dV * point.energy;
    El::add_force(point.piola, p, p.dV, f);
    El::add_force(point.dJ, p, p.dV, b);
    if (K) El::add_point_tangent(point, vol.dU, p, p.dV, *K);
    return;
  }
  const Mat3 H = F - Mat3::Identity();
  energy += p.dV * model::small_strain_deviatoric_energy(m, H);
  El::add_force(model::small_strain_deviatoric_stress(m, H), p, p.dV, f);
  El::add_force(Mat3::Identity(), p, p.dV, b);
  if (K) El::add_tangent(model::small_strain_deviatoric_tangent(m), p, p.dV, *K);
}

template <class El>
ElementStatus evaluate(const model::NeoHookean& m, Kinematics kin, const typename El::Coords& X,
                       const typename El::Coords& x, double& energy, typename El::Vector& f,
                       typename El::Matrix* K) {
  State<El> s;
  const ElementStatus status = kinematics<El>(kin, X, x, s);
  f.setZero();
  if (K) K->setZero();
  if (status != ElementStatus::ok) {
    energy = std::numeric_limits<double>::infinity();
    return status;
  }
  const Volumetric vol = volumetric(m, kin, s.v / s.V);
  energy = s.V * vol.U;
  typename El::Vector b = El::Vector::Zero();
  for (int q = 0; q < El::ngauss; ++q)
    add_point<El>(m, kin, vol, s.F[q], s.points[q], energy, f, b, K);
  // Pi_e = ... + V U(v/V): dPi = U' dv, d2Pi = U''/V dv dv^T + U' d2v.
  f += vol.dU * b;
  if (K) {
    El::complete_tangent(*K);
    *K += (vol.d2U / s.V) * b * b.transpose();
  }
  return ElementStatus::ok;
}

template <class El, int NG>
ElementStatus stress(const model::NeoHookean& m, Kinematics kin, const typename El::Coords& X,
                     const typename El::Coords& x, ElementStress<NG>& out) {
  out.pressure = 0;
  out.centre.setZero();
  for (Mat3& S : out.gauss) S.setZero();
  State<El> s;
  const ElementStatus status = kinematics<El>(kin, X, x, s);
  if (status != ElementStatus::ok) return status;
  Point<El::nodes> c;
  if (!El::reference_point(X, El::Natural::Zero(), c)) return ElementStatus::degenerate_reference;
  const Mat3 Fc = El::deformation(x, c);
  if (kin == Kinematics::finite && !El::orientation_ok(Fc)) return ElementStatus::inverted;
  out.pressure = volumetric(m, kin, s.v / s.V).dU;
  for (int q = 0; q < NG; ++q) out.gauss[q] = point_stress(m, kin, out.pressure, s.F[q]);
  out.centre = point_stress(m, kin, out.pressure, Fc);
  return ElementStatus::ok;
}

template <class El>
typename El::Coords gauss_points(const typename El::Coords& X) {
  typename El::Coords P;
  for (int q = 0; q < El::ngauss; ++q) P.col(q) = X * El::Shape::values(gauss_abscissa * El::Shape::node(q));
  return P;
}
}  // namespace

ElementStatus hex_q1p0(const model::NeoHookean& mat, Kinematics kin, const HexCoords& X,
                       const HexCoords& x, double& energy, HexVector& force, HexMatrix* tangent) {
  return evaluate<Hex>(mat, kin, X, x, energy, force, tangent);
}

ElementStatus axisym_q1p0(const model::NeoHookean& mat, Kinematics kin, const AxisymCoords& X,
                          const AxisymCoords& x, double& energy, AxisymVector& force,
                          AxisymMatrix* tangent) {
  return evaluate<Axisym>(mat, kin, X, x, energy, force, tangent);
}

ElementStatus hex_q1p0_stress(const model::NeoHookean& mat, Kinematics kin, const HexCoords& X,
                              const HexCoords& x, HexStress& out) {
  return stress<Hex>(mat, kin, X, x, out);
}

ElementStatus axisym_q1p0_stress(const model::NeoHookean& mat, Kinematics kin, const AxisymCoords& X,
                                 const AxisymCoords& x, AxisymStress& out) {
  return stress<Axisym>(mat, kin, X, x, out);
}

HexCoords hex_gauss_points(const HexCoords& X) { return gauss_points<Hex>(X); }
AxisymCoords axisym_gauss_points(const AxisymCoords& X) { return gauss_points<Axisym>(X); }

}  // namespace cgc::element
