#pragma once
// The Q1 (multilinear Lagrange) shape functions on the reference cube [-1, 1]^Dim, in the
// reference coordinates xi: N_a(xi) = prod_d (1 + s_ad xi_d) / 2^Dim, with s_a the corner of
// node a. Dim = 3: the trilinear hexahedron of the bulk kernels; Dim = 2: the bilinear
// quadrilateral (the axisymmetric bulk cell, the 3D contact face and the neighbour's quad patch);
// Dim = 1: the linear edge (the axisymmetric contact face and neighbour segment).
// Nodes in VTK/Abaqus order: the quad counterclockwise (-1,-1), (1,-1), (1,1), (-1,1), the hex
// that quad at zeta = -1 then again at zeta = +1; so the quad's nodes are the hex's first four and
// the edge's the quad's first two, and one corner table serves all three.
// Fixed size, no heap allocation.
#include <Eigen/Core>

namespace cgc::element {

template <int Dim>
struct Q1 {
  static_assert(Dim >= 1 && Dim <= 3, "Q1 shape functions are for edges, quads and hexahedra");
  static constexpr int dim = Dim;
  static constexpr int nodes = 1 << Dim;
  using Point = Eigen::Matrix<double, Dim, 1>;
  using Values = Eigen::Matrix<double, nodes, 1>;
  using Gradients = Eigen::Matrix<double, Dim, nodes>;  // column a: dN_a / dxi

  // s_ad in {-1, 1}: the reference coordinate d of node a.
  static constexpr int corners[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                        {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  static constexpr int corner(int a, int d) { return corners[a][d]; }

  static Point node(int a) {
    Point xi;
    for (int d = 0; d < Dim; ++d) xi(d) = corner(a, d);
    return xi;
  }

  // The factors multiply in the order of d and 2^Dim divides last (exactly), the order the
  // kernels have always used, so their results keep every bit.
  static Values values(const Point& xi) {
    Values N;
    for (int a = 0; a < nodes; ++a) {
      double f = 1;
      for (int d = 0; d < Dim; ++d) f *= 1 + corner(a, d) * xi(d);
      N(a) = f / nodes;
    }
    return N;
  }

  static Gradients gradients(const Point& xi) {
    Gradients dN;
    for (int a = 0; a < nodes; ++a)
      for (int d = 0; d < Dim; ++d) {
        double f = 1;
        for (int e = 0; e < Dim; ++e)
          if (e != d) f *= 1 + corner(a, e) * xi(e);
        dN(d, a) = corner(a, d) * f / nodes;
      }
    return dN;
  }

  // d2 N_a / dxi deta of the bilinear quad, its only nonzero second derivative (constant): the
  // twist of a bilinear patch.
  static double twist(int a) {
    static_assert(Dim == 2, "the twist is the bilinear quad's");
    return 0.25 * corner(a, 0) * corner(a, 1);
  }
};

using LinearEdge = Q1<1>;
using BilinearQuad = Q1<2>;
using TrilinearHex = Q1<3>;

}  // namespace cgc::element
