// Q1 shape functions (shape.hpp) of the edge, the quad and the hexahedron: Kronecker property at
// the nodes, partition of unity, linear completeness, gradients and the quad's twist against
// central FD, and the traces that let one node order serve the bulk cells and their faces.
#include <catch2/catch.hpp>

#include <random>

#include "cgc/element/shape.hpp"

using namespace cgc::element;

namespace {

// Random points of the reference cube, a little beyond it too (the shape functions are
// polynomials: nothing changes at its boundary).
template <class Shape>
typename Shape::Point random_point(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  typename Shape::Point xi;
  for (int d = 0; d < Shape::dim; ++d) xi(d) = u(rng);
  return xi;
}

// N is multilinear, so central differences have no truncation error: what remains is roundoff
// eps |N| / h ~ 1e-10 with N = O(1).
constexpr double fd_h = 1e-6;
constexpr double fd_tol = 1e-9;
// Sums of a few O(1) terms: a few ulps.
constexpr double sum_tol = 1e-14;

}  // namespace

TEMPLATE_TEST_CASE("shape: Q1 is one at its own node and zero at the others", "[shape]", LinearEdge,
                   BilinearQuad, TrilinearHex) {
  for (int b = 0; b < TestType::nodes; ++b) {
    const typename TestType::Values N = TestType::values(TestType::node(b));
    for (int a = 0; a < TestType::nodes; ++a) {
      CAPTURE(a, b);
      CHECK(N(a) == (a == b ? 1.0 : 0.0));  // exactly: every factor is 0, 1 or 2
    }
  }
}

TEMPLATE_TEST_CASE("shape: Q1 sums to one and reproduces linear fields", "[shape]", LinearEdge,
                   BilinearQuad, TrilinearHex) {
  const unsigned seed = GENERATE(1u, 2u, 3u, 4u);
  CAPTURE(seed);
  std::mt19937 rng(seed);
  const typename TestType::Point xi = random_point<TestType>(rng);
  const typename TestType::Values N = TestType::values(xi);
  const typename TestType::Gradients dN = TestType::gradients(xi);
  typename TestType::Point x = TestType::Point::Zero(), dx_sum = TestType::Point::Zero();
  Eigen::Matrix<double, TestType::dim, TestType::dim> dx = Eigen::Matrix<double, TestType::dim, TestType::dim>::Zero();
  for (int a = 0; a < TestType::nodes; ++a) {
    x += N(a) * TestType::node(a);
    dx += TestType::node(a) * dN.col(a).transpose();
    dx_sum += dN.col(a);
  }
  CHECK(N.sum() == Approx(1.0).margin(sum_tol));
  CHECK(dx_sum.cwiseAbs().maxCoeff() < sum_tol);
  CHECK((x - xi).cwiseAbs().maxCoeff() < sum_tol);  // the isoparametric map of the reference cell
  CHECK((dx - decltype(dx)::Identity()).cwiseAbs().maxCoeff() < sum_tol);
}

TEMPLATE_TEST_CASE("shape: Q1 gradients match central FD", "[shape]", LinearEdge, BilinearQuad,
                   TrilinearHex) {
  const unsigned seed = GENERATE(1u, 2u, 3u, 4u);
  CAPTURE(seed);
  std::mt19937 rng(seed);
  const typename TestType::Point xi = random_point<TestType>(rng);
  const typename TestType::Gradients dN = TestType::gradients(xi);
  for (int d = 0; d < TestType::dim; ++d) {
    typename TestType::Point xp = xi, xm = xi;
    xp(d) += fd_h;
    xm(d) -= fd_h;
    const typename TestType::Values fd = (TestType::values(xp) - TestType::values(xm)) / (2 * fd_h);
    CAPTURE(d);
    CHECK((dN.row(d).transpose() - fd).cwiseAbs().maxCoeff() < fd_tol);
  }
}

TEST_CASE("shape: the bilinear quad's twist is d2N/dxi deta by central FD", "[shape]") {
  const unsigned seed = GENERATE(1u, 2u, 3u);
  CAPTURE(seed);
  std::mt19937 rng(seed);
  const BilinearQuad::Point xi = random_point<BilinearQuad>(rng);
  BilinearQuad::Point xp = xi, xm = xi;
  xp(1) += fd_h;
  xm(1) -= fd_h;
  const BilinearQuad::Gradients d2 = (BilinearQuad::gradients(xp) - BilinearQuad::gradients(xm)) / (2 * fd_h);
  for (int a = 0; a < BilinearQuad::nodes; ++a) {
    CAPTURE(a);
    CHECK(d2(0, a) == Approx(BilinearQuad::twist(a)).margin(fd_tol));
  }
}

TEST_CASE("shape: the hex's face zeta = -1 is the quad, the quad's side eta = -1 the edge", "[shape]") {
  // The contact faces (contact.hpp) and the neighbour's patches (surface.hpp) number their nodes
  // as the bulk cell's first ones: its trace must be the face's own shape functions.
  const unsigned seed = GENERATE(1u, 2u, 3u);
  CAPTURE(seed);
  std::mt19937 rng(seed);
  const BilinearQuad::Point s = random_point<BilinearQuad>(rng);
  const TrilinearHex::Values hex = TrilinearHex::values(TrilinearHex::Point(s(0), s(1), -1));
  const BilinearQuad::Values quad = BilinearQuad::values(s);
  const BilinearQuad::Values side = BilinearQuad::values(BilinearQuad::Point(s(0), -1));
  const LinearEdge::Values edge = LinearEdge::values(LinearEdge::Point(s(0)));
  for (int a = 0; a < 4; ++a) {
    CAPTURE(a);
    CHECK(hex(a) == Approx(quad(a)).margin(sum_tol));
    CHECK(hex(a + 4) == Approx(0.0).margin(sum_tol));
    CHECK(side(a) == Approx(a < 2 ? edge(a) : 0.0).margin(sum_tol));
  }
}
