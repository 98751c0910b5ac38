// mesh/elevate.hpp: a Q1 axisymmetric mesh raised to Q2 -- the node count, the positions of the
// new nodes (mid-sides on their chords or on the mapped surface, centres by Gordon-Hall
// blending), the constraints they inherit and the 3-node contact faces.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "cgc/element/shape_q2.hpp"
#include "cgc/mesh/elevate.hpp"
#include "cgc/mesh/faces.hpp"

namespace {

using cgc::mesh::CellMesh;
using cgc::mesh::Constraint;

// nx x ny quadrilaterals on [r0, r0 + nx] x [0, ny], corners jiggled (so the cells are not
// parallelograms); u_r fixed on r = r0, u_z driven on z = ny, contact faces on z = 0.
CellMesh block(int nx, int ny, double r0) {
  CellMesh m;
  m.dim = 2;
  auto id = [&](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const bool inner = i > 0 && i < nx && j > 0 && j < ny;
      m.coords.push_back(r0 + i + (inner ? 0.17 * std::sin(3.0 * i + j) : 0.0));
      m.coords.push_back(j + (inner ? 0.13 * std::cos(i + 2.0 * j) : 0.0));
      m.constraints.push_back({i == 0 ? Constraint::fixed : Constraint::free,
                               j == ny ? Constraint::driven_minus : Constraint::free, Constraint::free});
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      m.cells.insert(m.cells.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      m.cell_body.push_back(1);
    }
  for (int i = 0; i < nx; ++i) cgc::mesh::add_contact_face(m, i, 0, 1);
  return m;
}

double x(const CellMesh& m, int n, int d) { return m.coords[2 * n + d]; }

}  // namespace

TEST_CASE("elevate_to_q2: one node per edge and per cell, the corners kept", "[elevate]") {
  const CellMesh q1 = block(3, 2, 1.0);
  const CellMesh q2 = cgc::mesh::elevate_to_q2(q1);
  CHECK(q2.order == 2);
  CHECK(q2.nodes_per_cell() == 9);
  CHECK(q2.nodes_per_face() == 3);
  // Euler for a planar quadrilateral grid: nx (ny + 1) + ny (nx + 1) edges, nx ny cells.
  CHECK(q2.num_nodes() == q1.num_nodes() + (3 * 3 + 2 * 4) + 3 * 2);
  CHECK(q2.num_cells() == q1.num_cells());
  for (int c = 0; c < q1.num_cells(); ++c)
    for (int k = 0; k < 4; ++k) CHECK(q2.cells[9 * c + k] == q1.cells[4 * c + k]);
  for (int n = 0; n < q1.num_nodes(); ++n) CHECK(x(q2, n, 0) == x(q1, n, 0));
}

TEST_CASE("elevate_to_q2: straight sides give every new node the bilinear map's position", "[elevate]") {
  const CellMesh q2 = cgc::mesh::elevate_to_q2(block(3, 2, 1.0));
  using Q2 = cgc::element::BiquadraticQuad;
  for (int c = 0; c < q2.num_cells(); ++c) {
    const int* n = &q2.cells[9 * c];
    for (int a = 4; a < 9; ++a) {
      // The bilinear map of the corners at node a's natural coordinates.
      const double xi = Q2::coordinate(a, 0), eta = Q2::coordinate(a, 1);
      for (int d = 0; d < 2; ++d) {
        double want = 0;
        for (int k = 0; k < 4; ++k)
          want += 0.25 * (1 + Q2::coordinate(k, 0) * xi) * (1 + Q2::coordinate(k, 1) * eta) * x(q2, n[k], d);
        // Sums of a few terms of unit size: roundoff.
        CHECK(x(q2, n[a], d) == Approx(want).margin(1e-14));
      }
    }
  }
}

TEST_CASE("elevate_to_q2: a contact face's middle goes onto the surface, its cell's centre follows", "[elevate]") {
  const double bulge = 0.2;  // the surface z = -bulge sin(pi (r - 1) / 3), below the chords z = 0
  const auto surface = [&](int, const std::array<double, 2>& p) {
    return std::array<double, 2>{p[0], -bulge * std::sin(M_PI * (p[0] - 1) / 3)};
  };
  const CellMesh q2 = cgc::mesh::elevate_to_q2(block(3, 2, 1.0), surface);
  REQUIRE(q2.num_faces() == 3);
  for (int f = 0; f < q2.num_faces(); ++f) {
    const int a = q2.contact_faces[3 * f], b = q2.contact_faces[3 * f + 1], mid = q2.contact_faces[3 * f + 2];
    CHECK(x(q2, mid, 0) == Approx(0.5 * (x(q2, a, 0) + x(q2, b, 0))));
    CHECK(x(q2, mid, 1) == Approx(-bulge * std::sin(M_PI * (x(q2, mid, 0) - 1) / 3)));
  }
  // Cell 0 has its side 0 on the surface: its centre moves by half that side's middle's move
  // (Gordon-Hall: centre = sum(middles)/2 - sum(corners)/4).
  const CellMesh flat = cgc::mesh::elevate_to_q2(block(3, 2, 1.0));
  const int centre = q2.cells[8];
  const double moved = q2.coords[2 * q2.cells[4] + 1] - flat.coords[2 * flat.cells[4] + 1];
  CHECK(moved == Approx(-bulge * std::sin(M_PI / 6)));  // face 0's middle at r = 1.5
  CHECK(x(q2, centre, 1) - x(flat, centre, 1) == Approx(0.5 * moved).margin(1e-14));
  CHECK(x(q2, centre, 0) == Approx(x(flat, centre, 0)).margin(1e-14));
}

TEST_CASE("elevate_to_q2: a new node holds what both its edge's ends hold", "[elevate]") {
  const CellMesh q2 = cgc::mesh::elevate_to_q2(block(3, 2, 1.0));
  int fixed_r = 0, driven_z = 0;
  for (int n = 0; n < q2.num_nodes(); ++n) {
    const bool on_axis_side = std::abs(x(q2, n, 0) - 1.0) < 1e-12, on_top = std::abs(x(q2, n, 1) - 2.0) < 1e-12;
    CHECK((q2.constraints[n][0] == Constraint::fixed) == on_axis_side);
    CHECK((q2.constraints[n][1] == Constraint::driven_minus) == on_top);
    fixed_r += on_axis_side;
    driven_z += on_top;
  }
  CHECK(fixed_r == 2 * 2 + 1);  // r = 1: 3 corners, 2 middles
  CHECK(driven_z == 2 * 3 + 1);  // z = 2: 4 corners, 3 middles
}

TEST_CASE("elevate_to_q2 refuses what it cannot raise", "[elevate]") {
  CellMesh hex;
  hex.dim = 3;
  CHECK_THROWS_AS(cgc::mesh::elevate_to_q2(hex), std::invalid_argument);
  CellMesh q2 = cgc::mesh::elevate_to_q2(block(1, 1, 1.0));
  CHECK_THROWS_AS(cgc::mesh::elevate_to_q2(q2), std::invalid_argument);
}
