// The faces of a cell (outward in kernel order) and the scenes' generated meshes: valid cells,
// exact areas, outward contact faces, sizes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "cgc/core/math.hpp"
#include "cgc/mesh/faces.hpp"
#include "cgc/mesh/mesh_quality.hpp"
#include "cgc/scene/scene_mesh.hpp"

namespace {

constexpr double pi = 3.14159265358979323846;

double cell_area(const cgc::mesh::CellMesh& m, int c, double* min_area) {
  double a = 0;  // shoelace formula over the 4 nodes in kernel order
  for (int k = 0; k < 4; ++k) {
    const int p = m.cells[4 * c + k], q = m.cells[4 * c + (k + 1) % 4];
    a += 0.5 * (m.coords[2 * p] * m.coords[2 * q + 1] - m.coords[2 * q] * m.coords[2 * p + 1]);
  }
  *min_area = std::min(*min_area, a);
  return a;
}

// The reference cell in kernel order: the unit square (r, z) counterclockwise, the unit cube
// bottom face then top face, both counterclockwise seen from +z.
cgc::Vec3 reference_node(int dim, int k) {
  static const double square[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  if (dim == 2) return {square[k][0], square[k][1], 0};
  return {square[k % 4][0], square[k % 4][1], static_cast<double>(k / 4)};
}

// The normal of a face as the contact kernels read it (surface.hpp), scaled to its length or
// area (in 3D the cross product of the diagonals is twice the area).
cgc::Vec3 face_normal(int dim, const std::array<int, 4>& nodes) {
  const cgc::Vec3 a = reference_node(dim, nodes[0]), b = reference_node(dim, nodes[1]);
  if (dim == 2) return {b(1) - a(1), -(b(0) - a(0)), 0};
  return 0.5 * (reference_node(dim, nodes[2]) - a).cross(reference_node(dim, nodes[3]) - b);
}

}  // namespace

TEST_CASE("cell faces point out of the reference cell and are found in any node order", "[mesh]") {
  const int dim = GENERATE(2, 3);
  const int npc = dim == 2 ? 4 : 8, npf = cgc::mesh::nodes_per_face(dim);
  std::array<int, 8> cell{};
  for (int k = 0; k < npc; ++k) cell[k] = 10 + k;  // node ids other than the local indices
  cgc::Vec3 centre = cgc::Vec3::Zero();
  for (int k = 0; k < npc; ++k) centre += reference_node(dim, k) / npc;
  for (int f = 0; f < cgc::mesh::faces_per_cell(dim); ++f) {
    CAPTURE(dim, f);
    const std::array<int, 4>& local = cgc::mesh::cell_face(dim, f);
    cgc::Vec3 face_centre = cgc::Vec3::Zero();
    for (int k = 0; k < npf; ++k) face_centre += reference_node(dim, local[k]) / npf;
    // Unit faces: the normal is the unit outward direction exactly.
    CHECK(face_normal(dim, local).dot((face_centre - centre).normalized()) == Approx(1.0));
    const std::array<int, 4> nodes = cgc::mesh::outward_face(dim, cell.data(), f);
    for (int k = 0; k < npf; ++k) CHECK(nodes[k] == cell[local[k]]);
    // The face reversed (a cyclic order the other way round, starting at its last node).
    std::array<int, 4> reversed = nodes;
    std::reverse(reversed.begin(), reversed.begin() + npf);
    CHECK(cgc::mesh::find_face(dim, cell.data(), reversed.data()) == f);
    std::array<int, 4> oriented = reversed;
    REQUIRE(cgc::mesh::orient_outward(dim, cell.data(), oriented.data()));
    if (dim == 2) {
      CHECK(oriented == nodes);  // an edge has one outward order
    } else {
      CHECK(oriented[0] == reversed[0]);  // a quadrilateral keeps its first node ...
      std::array<int, 4> cycle = oriented;
      std::rotate(cycle.begin(), std::find(cycle.begin(), cycle.end(), nodes[0]), cycle.end());
      CHECK(cycle == nodes);  // ... and turns outward
    }
  }
  const std::array<int, 4> none{10, 12, 99, 98};  // a diagonal, no face
  CHECK(cgc::mesh::find_face(dim, cell.data(), none.data()) == -1);
}

TEST_CASE("graded node distribution", "[mesh]") {
  const auto x = cgc::scene::graded_nodes(10.0, 0.5, 2.0, 1.2);
  REQUIRE(x.front() == 0.0);
  REQUIRE(x.back() == 10.0);
  // Sizes are h inside the uniform zone, then grow by at most the ratio (the last one absorbs
  // a remainder of at most half a size, hence the factor 1.5).
  for (size_t i = 1; i < x.size(); ++i) {
    const double size = x[i] - x[i - 1];
    CAPTURE(i, size);
    if (x[i] <= 2.0 + 1e-12) CHECK(size == Approx(0.5));
    if (i > 1 && i + 1 < x.size()) CHECK(size <= 1.2 * (x[i - 1] - x[i - 2]) + 1e-12);
    if (i + 1 == x.size()) CHECK(size <= 1.5 * 1.2 * (x[i - 1] - x[i - 2]));
  }
  REQUIRE_THROWS_AS(cgc::scene::graded_nodes(1.0, -0.1, 0.0, 1.1), std::invalid_argument);
}

TEST_CASE("sphere scene mesh: areas, orientation, contact faces", "[mesh]") {
  cgc::scene::SphereMeshOptions opt;
  opt.h = 1.0;
  const bool rigid = GENERATE(false, true);
  opt.rigid_flat = rigid;
  opt.fine_depth = GENERATE(0.0, 3.0);  // the graded tensor mesh, the refined one
  const cgc::mesh::CellMesh m = cgc::scene::sphere_scene_mesh(opt);
  double sphere_area = 0, block_area = 0, min_area = 1e300;
  for (int c = 0; c < m.num_cells(); ++c)
    (m.cell_body[c] == cgc::scene::sphere_body ? sphere_area : block_area) += cell_area(m, c, &min_area);
  CAPTURE(rigid, opt.fine_depth, m.num_cells(), m.num_nodes());
  CHECK(min_area > 0);  // every cell counterclockwise, none degenerate
  // The quarter disk less the circular segments cut off by the straight surface faces; what
  // remains is roundoff of summing ~1e3 cell areas.
  double segments = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    if (m.face_body[f] != cgc::scene::sphere_body) continue;
    const int a = m.contact_faces[2 * f], b = m.contact_faces[2 * f + 1];
    const double chord = std::hypot(m.coords[2 * b] - m.coords[2 * a], m.coords[2 * b + 1] - m.coords[2 * a + 1]);
    const double phi = 2 * std::asin(0.5 * chord / opt.R);
    segments += 0.5 * opt.R * opt.R * (phi - std::sin(phi));
  }
  CHECK(sphere_area == Approx(0.25 * pi * opt.R * opt.R - segments).epsilon(1e-12));
  if (!rigid) CHECK(block_area == Approx(9.0 * opt.R * opt.R).epsilon(1e-12));
  // Contact faces: the body on the left, so the outward normal (t_z, -t_r) points away from
  // the body's centroid side; the finest faces have size h at the contact point.
  double min_len = 1e300;
  for (int f = 0; f < m.num_faces(); ++f) {
    const int a = m.contact_faces[2 * f], b = m.contact_faces[2 * f + 1];
    const double tr = m.coords[2 * b] - m.coords[2 * a], tz = m.coords[2 * b + 1] - m.coords[2 * a + 1];
    const double nz = -tr;  // z component of the outward normal (t_z, -t_r)
    const double zmid = 0.5 * (m.coords[2 * a + 1] + m.coords[2 * b + 1]);
    if (m.face_body[f] == cgc::scene::sphere_body) {
      const double rmid = 0.5 * (m.coords[2 * a] + m.coords[2 * b]);
      CHECK(tz * rmid - tr * (zmid - opt.R) > 0);  // n . (x - centre) > 0
    } else {
      CHECK(nz > 0);
    }
    min_len = std::min(min_len, std::hypot(tr, tz));
  }
  CHECK(min_len == Approx(opt.h).epsilon(1e-3));
  // The bodies share no node, although the pole and the block's corner coincide.
  std::vector<int> body_of(m.num_nodes(), 0);
  int shared = 0;
  for (int c = 0; c < m.num_cells(); ++c)
    for (int k = 0; k < 4; ++k) {
      int& b = body_of[m.cells[4 * c + k]];
      shared += b != 0 && b != m.cell_body[c];
      b = m.cell_body[c];
    }
  CHECK(shared == 0);
  REQUIRE_THROWS_WITH(([&] { auto o = opt; o.h = -1; cgc::scene::sphere_scene_mesh(o); }()),
                      Catch::Contains("h (element size"));
}

TEST_CASE("sphere scene mesh: conforming, its surface and quality, the refined one cheaper", "[mesh]") {
  cgc::scene::SphereMeshOptions opt;
  opt.h = 0.5;
  opt.rigid_flat = GENERATE(false, true);
  opt.fine_depth = GENERATE(0.0, 3.0);
  const cgc::mesh::CellMesh m = cgc::scene::sphere_scene_mesh(opt);
  CAPTURE(opt.rigid_flat, opt.fine_depth, m.num_cells(), m.num_nodes());
  // Conformity: an edge of one cell only is on a body's boundary; a hanging node (a coarse edge
  // against two finer ones) would leave such edges inside, lengthening the boundary. Each body's
  // boundary is its contact faces and its straight sides: for the sphere the axis (R) and the
  // equatorial cut (R), for the block its rectangle (2 (3R + 3R)).
  std::map<std::pair<int, int>, int> edges;
  for (int c = 0; c < m.num_cells(); ++c)
    for (int k = 0; k < 4; ++k) {
      const int a = m.cells[4 * c + k], b = m.cells[4 * c + (k + 1) % 4];
      ++edges[{std::min(a, b), std::max(a, b)}];
    }
  auto length = [&](int a, int b) {
    return std::hypot(m.coords[2 * b] - m.coords[2 * a], m.coords[2 * b + 1] - m.coords[2 * a + 1]);
  };
  std::vector<int> body_of(m.num_nodes());
  for (int c = 0; c < m.num_cells(); ++c)
    for (int k = 0; k < 4; ++k) body_of[m.cells[4 * c + k]] = m.cell_body[c];
  double boundary[2] = {0, 0}, surface[2] = {0, 0};
  for (const auto& [edge, count] : edges) {
    REQUIRE(count <= 2);
    if (count == 1) boundary[body_of[edge.first] == cgc::scene::sphere_body ? 0 : 1] += length(edge.first, edge.second);
  }
  double min_len = 1e300, max_len = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const double len = length(m.contact_faces[2 * f], m.contact_faces[2 * f + 1]);
    surface[m.face_body[f] == cgc::scene::sphere_body ? 0 : 1] += len;
    min_len = std::min(min_len, len);
    max_len = std::max(max_len, len);
  }
  // Roundoff of summing ~1e3 edge lengths.
  CHECK(boundary[0] == Approx(surface[0] + 2 * opt.R).epsilon(1e-12));
  if (!opt.rigid_flat) CHECK(boundary[1] == Approx(12 * opt.R).epsilon(1e-12));
  // The arc's chords fall short of a quarter circle by O(h^2 / R^2) relative at most.
  CHECK(surface[0] == Approx(0.5 * pi * opt.R).epsilon(0.01));
  if (!opt.rigid_flat) CHECK(surface[1] == Approx(3 * opt.R).epsilon(1e-12));
  CHECK(min_len == Approx(opt.h).epsilon(1e-3));  // size h at the contact (chords on the arc)

  // Quality. The transition templates' flat corners have scaled Jacobians >= 1/sqrt(5) = 0.447
  // (test_refined_mesh.cpp), bent a little on the sphere by the Coons map of its 45-degree patch;
  // the graded mesh's corners are 45 degrees at worst (the patches' diagonal). The graded mesh's
  // tensor lines carry the contact's spacing through the body (aspect ~40 deep below the pole);
  // the refined mesh's worst cells are near the equator, where the arc is graded from the
  // surface's size and the depth follows the refined patch's coarse side (aspect < 6).
  const cgc::mesh::MeshQuality q = cgc::mesh::mesh_quality(m);
  CAPTURE(q.max_aspect_ratio, q.min_scaled_jacobian);
  CHECK(q.min_scaled_jacobian > 0.4);
  if (opt.fine_depth > 0) CHECK(q.max_aspect_ratio < 6.0);

  // The refined mesh: the same surface sizes near the contact with far fewer nodes in depth.
  if (opt.fine_depth > 0) {
    cgc::scene::SphereMeshOptions graded = opt;
    graded.fine_depth = 0;
    const int graded_nodes = cgc::scene::sphere_scene_mesh(graded).num_nodes();
    CAPTURE(graded_nodes);
    CHECK(m.num_nodes() < 0.6 * graded_nodes);
    CHECK(max_len <= opt.coarsest * opt.R * (1 + 1e-9));
  }
}

TEST_CASE("indent scene mesh: volume, surface, constraints", "[mesh]") {
  cgc::scene::IndentMeshOptions opt;
  const int n = GENERATE(4, 10);
  opt.elements_per_R0 = n;
  const cgc::mesh::CellMesh m = cgc::scene::indent_scene_mesh(opt);
  // Hexahedra of a tensor grid are boxes: volume = product of the spacings, exact to roundoff.
  double volume = 0;
  for (int c = 0; c < m.num_cells(); ++c) {
    const int* v = &m.cells[8 * c];
    auto X = [&](int k, int d) { return m.coords[3 * v[k] + d]; };
    const double dx = X(1, 0) - X(0, 0), dy = X(3, 1) - X(0, 1), dz = X(4, 2) - X(0, 2);
    CHECK((dx > 0 && dy > 0 && dz > 0));  // VTK order: x, then y, then up in z
    volume += dx * dy * dz;
  }
  const double R0 = opt.R0;
  CHECK(volume == Approx(9 * R0 * R0 * R0).epsilon(1e-12));
  double area = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const int* v = &m.contact_faces[4 * f];
    for (int k = 0; k < 4; ++k) CHECK(m.coords[3 * v[k] + 2] == 0.0);  // on the free surface
    area += (m.coords[3 * v[1]] - m.coords[3 * v[0]]) * (m.coords[3 * v[3] + 1] - m.coords[3 * v[0] + 1]);
  }
  CHECK(area == Approx(9 * R0 * R0).epsilon(1e-12));  // positive: counterclockwise seen from +z
  // The first element under the indenter has size R0 / n.
  CHECK(m.coords[3] == Approx(R0 / n));
  int driven = 0;
  for (const auto& c : m.constraints) driven += c[2] == cgc::mesh::Constraint::driven_plus;
  const int nx = static_cast<int>(std::lround(std::sqrt(m.num_faces()))) + 1;
  CHECK(driven == nx * nx);  // the whole substrate side
  REQUIRE_THROWS_WITH(([&] { auto o = opt; o.elements_per_R0 = 1; cgc::scene::indent_scene_mesh(o); }()),
                      Catch::Contains("elements along R0"));
}

TEST_CASE("indent scene mesh: the segment's width and its far sides", "[mesh]") {
  using cgc::mesh::Constraint;
  using cgc::scene::FarSide;
  const FarSide side = GENERATE(FarSide::free, FarSide::roller, FarSide::clamped);
  const bool round = GENERATE(false, true);
  CAPTURE(cgc::scene::far_side_name(side), round);
  cgc::scene::IndentMeshOptions opt;
  opt.elements_per_R0 = 4;
  opt.width = 4.5;
  opt.axisymmetric = round;
  opt.far_side = side;
  const cgc::mesh::CellMesh m = cgc::scene::indent_scene_mesh(opt);
  cgc::scene::IndentMeshOptions free_opt = opt;
  free_opt.far_side = FarSide::free;
  const cgc::mesh::CellMesh f = cgc::scene::indent_scene_mesh(free_opt);
  REQUIRE(m.coords == f.coords);  // the condition changes no node
  const double R0 = opt.R0, W = opt.width * R0, tol = 1e-9 * R0;
  const int D = m.dim;
  double extent = 0;
  for (int n = 0; n < m.num_nodes(); ++n) extent = std::max(extent, m.coords[D * n]);
  CHECK(extent == Approx(W).epsilon(1e-14));  // the segment reaches -segment R0 from the axis
  // Per node and component, what the far sides (x = W, y = W; the rim r = W) add to the free
  // film's conditions: roller the normal component, clamped the substrate's (u = 0 across, u_z
  // = +u along the thickness); the substrate, the axis and the symmetry planes as before.
  const Constraint fixed = Constraint::fixed, driven = Constraint::driven_plus;
  const std::array<Constraint, 3> substrate =
      round ? std::array<Constraint, 3>{fixed, driven, Constraint::free} : std::array<Constraint, 3>{fixed, fixed, driven};
  int far = 0;
  for (int n = 0; n < m.num_nodes(); ++n) {
    CAPTURE(n);
    std::array<Constraint, 3> expected = f.constraints[n];
    const bool on_substrate = m.coords[D * n + D - 1] < -R0 + tol;
    for (int normal = 0; normal < D - 1; ++normal) {
      if (on_substrate || m.coords[D * n + normal] < W - tol) continue;
      ++far;
      if (side == FarSide::roller) expected[normal] = fixed;
      if (side == FarSide::clamped) expected = substrate;
    }
    CHECK(m.constraints[n] == expected);
  }
  // The far sides' nodes above the substrate: the rim's column, or two faces sharing their edge
  // (counted twice), nx nodes wide.
  const int nz = opt.elements_per_R0 + 1, nx = round ? m.num_faces() + 1 : static_cast<int>(std::lround(std::sqrt(m.num_faces()))) + 1;
  CHECK(far == (round ? nz - 1 : 2 * nx * (nz - 1)));
}
