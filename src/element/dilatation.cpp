#include "cgc/element/dilatation.hpp"

#include <limits>

#include "cgc/element/shape.hpp"
#include "cgc/element/shape_q2.hpp"

namespace cgc::element {

namespace {
constexpr double gauss_abscissa = 0.57735026918962576451;  // 1/sqrt(3): 2-point Gauss-Legendre

// Sums dv/dxi over the 2^Dim Gauss points (weights 1), with the gradient node-major.
template <int Dim, class Coords>
CellVolume<Dim*(1 << Dim)> integrate(const Coords& x) {
  constexpr int nodes = 1 << Dim;
  CellVolume<Dim * nodes> out;
  for (int q = 0; q < nodes; ++q) {
    const VolumeDensity<Dim> d = volume_density(x, (gauss_abscissa * Q1<Dim>::node(q)).eval(), true);
    out.v += d.dv;
    out.gradient += Eigen::Map<const Eigen::Matrix<double, Dim * nodes, 1>>(d.gradient.data());
  }
  return out;
}

// The 3x3 Gauss rule of the 9-node ring (q2p1.hpp): point q at sqrt(3/5) times node q's natural
// coordinates, weights 5/9 (ends) and 8/9 (middle) per direction.
constexpr double q2_gauss_abscissa = 0.77459666924148337704;  // sqrt(3/5)
constexpr double q2_gauss_weight(int s) { return s == 0 ? 8.0 / 9.0 : 5.0 / 9.0; }

// Ring of any order (Shape: its 2D shape functions): det F = det(j) / det(J0) * r / R and
// dV = 2 pi R det(J0) dxi give dv = 2 pi r det(j) dxi, j = d(r, z)/dxi; the derivative has the
// hoop part via r = N . r_e.
template <class Shape, class Coords>
VolumeDensity<2, Shape::nodes> ring_volume_density(const Coords& x, const Eigen::Vector2d& xi, bool gradient) {
  const typename Shape::Values N = Shape::values(xi);
  const typename Shape::Gradients dN = Shape::gradients(xi);
  const Eigen::Matrix2d j = x * dN.transpose();
  const double det = j.determinant(), r = x.row(0).dot(N);
  VolumeDensity<2, Shape::nodes> out;
  out.dv = 2 * pi * r * det;
  if (!gradient) return out;
  Eigen::Matrix2d cof;
  cof << j(1, 1), -j(1, 0), -j(0, 1), j(0, 0);
  out.gradient = 2 * pi * r * cof * dN;
  out.gradient.row(0) += 2 * pi * det * N.transpose();
  return out;
}

template <int N>
Dilatation<N> dilatation(double V, const CellVolume<N>& v) {
  Dilatation<N> out;
  out.J = v.v / V;
  out.gradient = v.gradient / V;
  return out;
}
}  // namespace

// dv/dxi = det(j), j = dx/dxi; d det(j) / d j = cof(j), so d/d x_a = cof(j) dN_a.
VolumeDensity<3> volume_density(const HexCoords& x, const Eigen::Vector3d& xi, bool gradient) {
  const TrilinearHex::Gradients dN = TrilinearHex::gradients(xi);
  const Mat3 j = x * dN.transpose();
  Mat3 cof;
  cof.col(0) = j.col(1).cross(j.col(2));
  cof.col(1) = j.col(2).cross(j.col(0));
  cof.col(2) = j.col(0).cross(j.col(1));
  VolumeDensity<3> out;
  out.dv = j.col(0).dot(cof.col(0));
  if (gradient) out.gradient = cof * dN;
  return out;
}

VolumeDensity<2> volume_density(const AxisymCoords& x, const Eigen::Vector2d& xi, bool gradient) {
  return ring_volume_density<BilinearQuad>(x, xi, gradient);
}
VolumeDensity<2, 9> volume_density(const AxisymQ2Coords& x, const Eigen::Vector2d& xi, bool gradient) {
  return ring_volume_density<BiquadraticQuad>(x, xi, gradient);
}

CellVolume<24> cell_volume(const HexCoords& x) { return integrate<3>(x); }
CellVolume<8> cell_volume(const AxisymCoords& x) { return integrate<2>(x); }

// The 3x3 rule is exact for the 9-node ring's dv/dxi (dilatation.hpp says why).
CellVolume<18> cell_volume(const AxisymQ2Coords& x) {
  CellVolume<18> out;
  for (int q = 0; q < BiquadraticQuad::nodes; ++q) {
    const double w = q2_gauss_weight(BiquadraticQuad::coordinate(q, 0)) *
                     q2_gauss_weight(BiquadraticQuad::coordinate(q, 1));
    const VolumeDensity<2, 9> d = volume_density(x, (q2_gauss_abscissa * BiquadraticQuad::node(q)).eval(), true);
    out.v += w * d.dv;
    out.gradient += w * Eigen::Map<const Eigen::Matrix<double, 18, 1>>(d.gradient.data());
  }
  return out;
}

Dilatation<24> mean_dilatation(double V, const HexCoords& x) { return dilatation(V, cell_volume(x)); }
Dilatation<8> mean_dilatation(double V, const AxisymCoords& x) { return dilatation(V, cell_volume(x)); }
Dilatation<18> mean_dilatation(double V, const AxisymQ2Coords& x) { return dilatation(V, cell_volume(x)); }
Dilatation<24> mean_dilatation(const HexCoords& X, const HexCoords& x) { return mean_dilatation(cell_volume(X).v, x); }
Dilatation<8> mean_dilatation(const AxisymCoords& X, const AxisymCoords& x) {
  return mean_dilatation(cell_volume(X).v, x);
}
Dilatation<18> mean_dilatation(const AxisymQ2Coords& X, const AxisymQ2Coords& x) {
  return mean_dilatation(cell_volume(X).v, x);
}

double density_factor(double J) { return J > 0 ? 1 / J : std::numeric_limits<double>::quiet_NaN(); }

}  // namespace cgc::element
