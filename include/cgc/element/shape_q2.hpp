#pragma once
// The Q2 (biquadratic Lagrange) shape functions of the 9-node quadrilateral on [-1, 1]^2, the
// second-order axisymmetric bulk cell (q2p1.hpp): N_a(xi, eta) = l_{s_a0}(xi) l_{s_a1}(eta), with
// s_a in {-1, 0, 1}^2 the natural coordinates of node a and l_{-1}, l_0, l_1 the 1D quadratic
// Lagrange polynomials on the nodes -1, 0, 1.
// Node order: the corners counterclockwise as the bilinear quad of shape.hpp, (-1,-1), (1,-1),
// (1,1), (-1,1); then the mid-sides of the edges 0-1, 1-2, 2-3, 3-0, i.e. (0,-1), (1,0), (0,1),
// (-1,0); then the centre (0,0). So the first four nodes are the Q1 quad's.
// QuadraticEdge: the same 1D Lagrange polynomials as the 3-node edge of such a cell (the
// second-order axisymmetric contact face, contact.hpp's AxisymEdge3), nodes (end -1, end +1,
// middle): so edge 0-1 of the quad, nodes {0, 1, 4}, is the edge's in its own order.
// Fixed size, no heap allocation.
#include <Eigen/Core>

namespace cgc::element {

struct BiquadraticQuad {
  static constexpr int dim = 2;
  static constexpr int nodes = 9;
  using Point = Eigen::Vector2d;
  using Values = Eigen::Matrix<double, nodes, 1>;
  using Gradients = Eigen::Matrix<double, dim, nodes>;  // column a: dN_a / dxi

  // s_ad in {-1, 0, 1}: the reference coordinate d of node a.
  static constexpr int coordinates[nodes][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}, {0, -1},
                                                {1, 0},   {0, 1},  {-1, 0}, {0, 0}};
  static constexpr int coordinate(int a, int d) { return coordinates[a][d]; }

  static Point node(int a) { return Point(coordinate(a, 0), coordinate(a, 1)); }

  // l_s(t): 1 - t^2 for the middle node, t (t + s) / 2 for the end nodes s = -1, 1; and dl_s/dt.
  static double lagrange(int s, double t) { return s == 0 ? 1 - t * t : 0.5 * t * (t + s); }
  static double lagrange_derivative(int s, double t) { return s == 0 ? -2 * t : t + 0.5 * s; }

  static Values values(const Point& xi) {
    Values N;
    for (int a = 0; a < nodes; ++a)
      N(a) = lagrange(coordinate(a, 0), xi(0)) * lagrange(coordinate(a, 1), xi(1));
    return N;
  }

  static Gradients gradients(const Point& xi) {
    Gradients dN;
    for (int a = 0; a < nodes; ++a) {
      const int s = coordinate(a, 0), t = coordinate(a, 1);
      dN(0, a) = lagrange_derivative(s, xi(0)) * lagrange(t, xi(1));
      dN(1, a) = lagrange(s, xi(0)) * lagrange_derivative(t, xi(1));
    }
    return dN;
  }
};

struct QuadraticEdge {
  static constexpr int dim = 1;
  static constexpr int nodes = 3;
  using Point = Eigen::Matrix<double, 1, 1>;
  using Values = Eigen::Matrix<double, nodes, 1>;
  using Gradients = Eigen::Matrix<double, dim, nodes>;  // column a: dN_a / dxi

  static constexpr int coordinates[nodes] = {-1, 1, 0};

  static Values values(const Point& xi) {
    Values N;
    for (int a = 0; a < nodes; ++a) N(a) = BiquadraticQuad::lagrange(coordinates[a], xi(0));
    return N;
  }
  static Gradients gradients(const Point& xi) {
    Gradients dN;
    for (int a = 0; a < nodes; ++a) dN(0, a) = BiquadraticQuad::lagrange_derivative(coordinates[a], xi(0));
    return dN;
  }
};

}  // namespace cgc::element
