// The locally refined film (scene/refined_mesh.hpp) and mesh quality (mesh/mesh_quality.hpp):
// quality of cells of known shape, conformity of the refined meshes (no hanging node), their
// node count against the plan, Jacobians and the template's quality bound, and a patch test of
// the Q1P0 bulk element over the transitions in small and finite strain.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <vector>

#include "cgc/element/q1p0.hpp"
#include "cgc/mesh/faces.hpp"
#include "cgc/mesh/mesh_quality.hpp"
#include "cgc/scene/refined_mesh.hpp"

using namespace cgc;

namespace {

mesh::CellMesh one_cell(int dim, const std::vector<double>& coords) {
  mesh::CellMesh m;
  m.dim = dim;
  m.coords = coords;
  for (int k = 0; k < m.nodes_per_cell(); ++k) m.cells.push_back(k);
  m.cell_body = {1};
  return m;
}

// A small film with two transitions (levels 0, 1, 2) and a graded far region: R0 = 20 r0, the
// -mesh size 10 r0, refine_h 0.5 to 1 r0 deep within 4 r0 of the axis.
scene::IndentMeshOptions small_film(bool axisymmetric) {
  scene::IndentMeshOptions o;
  o.R0 = 20;
  o.elements_per_R0 = 2;
  o.width = 1;
  o.refine_h = 0.5;
  o.refine_radius = 0.2;
  o.refine_depth = 0.05;
  o.axisymmetric = axisymmetric;
  o.far_side = scene::FarSide::roller;
  return o;
}

bool on_boundary(const mesh::CellMesh& m, const scene::IndentMeshOptions& o, const std::array<int, 4>& face) {
  const double tol = 1e-9 * o.R0, W = o.width * o.R0;
  const int n = m.nodes_per_face();
  for (int d = 0; d < m.dim; ++d) {
    const double lo = d + 1 == m.dim ? -o.R0 : 0.0, hi = d + 1 == m.dim ? 0.0 : W;
    for (double plane : {lo, hi}) {
      bool all = true;
      for (int k = 0; k < n; ++k) all = all && std::abs(m.coords[face[k] * m.dim + d] - plane) < tol;
      if (all) return true;
    }
  }
  return false;
}

}  // namespace

TEST_CASE("mesh quality: cells of known shape", "[mesh][refine]") {
  // Unit square: aspect 1, right angles.
  mesh::MeshQuality q = mesh::mesh_quality(one_cell(2, {0, 0, 1, 0, 1, 1, 0, 1}));
  CHECK(q.max_aspect_ratio == Approx(1).epsilon(1e-14));
  CHECK(q.min_scaled_jacobian == Approx(1).epsilon(1e-14));
  // A parallelogram sheared by 45 degrees, sides 2 and sqrt(2): sin(45) at every corner.
  q = mesh::mesh_quality(one_cell(2, {0, 0, 2, 0, 3, 1, 1, 1}));
  CHECK(q.max_aspect_ratio == Approx(2 / std::sqrt(2.0)).epsilon(1e-14));
  CHECK(q.min_scaled_jacobian == Approx(std::sqrt(0.5)).epsilon(1e-14));
  // A box 1 x 2 x 4: aspect 4, right angles; then one corner pushed through the opposite face.
  std::vector<double> box{0, 0, 0, 1, 0, 0, 1, 2, 0, 0, 2, 0, 0, 0, 4, 1, 0, 4, 1, 2, 4, 0, 2, 4};
  q = mesh::mesh_quality(one_cell(3, box));
  CHECK(q.max_aspect_ratio == Approx(4).epsilon(1e-14));
  CHECK(q.min_scaled_jacobian == Approx(1).epsilon(1e-14));
  box[2] = 5;  // node 0 above the top face: its corner frame is left-handed
  CHECK(mesh::mesh_quality(one_cell(3, box)).min_scaled_jacobian < 0);
}

TEST_CASE("refined film: lateral lines are graded and divisible", "[mesh][refine]") {
  for (int multiple : {1, 3, 9, 27}) {
    const std::vector<double> x = scene::lateral_lines(75, 0.5, 37.5, 1.2, multiple);
    CAPTURE(multiple, x.size());
    CHECK((x.size() - 1) % multiple == 0);
    CHECK(x.front() == 0);
    CHECK(x.back() == Approx(75).epsilon(1e-14));
    for (size_t i = 1; i < x.size(); ++i) {
      CHECK(x[i] > x[i - 1]);
      CHECK(x[i] - x[i - 1] <= scene::lateral_size_cap * 0.5 * (1 + 1e-12));  // capped
      if (x[i] <= 37.5) CHECK(x[i] - x[i - 1] == Approx(0.5).epsilon(1e-12));  // the zone keeps size h
    }
  }
}

TEST_CASE("refined film: conforming, positively oriented, the template's quality", "[mesh][refine]") {
  const bool axisymmetric = GENERATE(true, false);
  const scene::IndentMeshOptions o = small_film(axisymmetric);
  const mesh::CellMesh m = scene::refined_film_mesh(o);
  const scene::RefinedFilmPlan plan = scene::refined_film_plan(o);
  CAPTURE(axisymmetric, m.num_cells(), m.num_nodes());
  REQUIRE(plan.levels == 2);  // both transitions are exercised
  // The count the plan predicts (each transition's mid-height nodes, planes shared once).
  CHECK(m.num_nodes() == scene::refined_film_nodes(plan, axisymmetric));

  // Conformity: every face is shared by two cells, or lies on the film's boundary. A hanging
  // node (a coarse face against finer ones) leaves faces of one cell inside the film.
  std::map<std::array<int, 4>, int> faces;
  for (int c = 0; c < m.num_cells(); ++c)
    for (int f = 0; f < mesh::faces_per_cell(m.dim); ++f) {
      std::array<int, 4> face = mesh::outward_face(m.dim, &m.cells[c * m.nodes_per_cell()], f);
      std::sort(face.begin(), face.begin() + m.nodes_per_face());
      if (m.dim == 2) face[2] = face[3] = -1;
      ++faces[face];
    }
  int interior = 0, boundary = 0;
  for (const auto& [face, count] : faces) {
    REQUIRE(count <= 2);
    if (count == 2) {
      ++interior;
    } else {
      REQUIRE(on_boundary(m, o, face));
      ++boundary;
    }
  }
  CHECK(interior > 0);
  CHECK(boundary > 0);
  std::vector<bool> used(m.num_nodes(), false);  // no node outside the cells
  for (int n : m.cells) used[n] = true;
  CHECK(std::count(used.begin(), used.end(), false) == 0);

  // The contact surface: the whole top, once, at the finest level.
  const long long n0 = static_cast<long long>(plan.lateral.size()) - 1;
  CHECK(m.num_faces() == (axisymmetric ? n0 : n0 * n0));
  for (int n : m.contact_faces) CHECK(std::abs(m.coords[n * m.dim + m.dim - 1]) < 1e-12);

  // Every corner Jacobian positive; within the zone of uniform lines (every node within
  // refine_radius of the axis) the template's bound: min scaled Jacobian 1/sqrt(2) (the side
  // and bottom quads' 45-degree corners), aspect ratio 3 (the bottom quad, 3 h_l by h_l).
  const mesh::MeshQuality q = mesh::mesh_quality(m);
  CAPTURE(q.max_aspect_ratio, q.min_scaled_jacobian);
  CHECK(q.min_scaled_jacobian > 0);
  // Everywhere, under lateral sizes s <= 2 h_l (lateral_size_cap): the bottom quad's corners
  // h_l / sqrt(s^2 + h_l^2) >= 1/sqrt(5); its bottom edge 3 s <= 6 h_l over edges >= h_l.
  REQUIRE(scene::lateral_size_cap == 2);
  CHECK(q.min_scaled_jacobian >= 1 / std::sqrt(5.0) - 1e-12);
  CHECK(q.max_aspect_ratio <= 6 + 1e-12);
  const double radius = o.refine_radius * o.R0;
  int zone = 0;
  for (int c = 0; c < m.num_cells(); ++c) {
    bool inside = true;
    for (int k = 0; k < m.nodes_per_cell(); ++k)
      for (int d = 0; d + 1 < m.dim; ++d) inside = inside && m.coords[m.cells[c * m.nodes_per_cell() + k] * m.dim + d] <= radius + 1e-9;
    if (!inside) continue;
    ++zone;
    const mesh::CellQuality cq = mesh::cell_quality(m, c);
    CHECK(cq.min_scaled_jacobian >= std::sqrt(0.5) - 1e-12);  // roundoff of the corner frames
    CHECK(cq.aspect_ratio <= 3 + 1e-12);
  }
  CHECK(zone > 0);
}

namespace {

// The Q1P0 internal force of every cell of `m` at current positions x (dim per node), summed
// into the nodes; `scale` receives the largest entry of an element force, the size the sums at
// interior nodes cancel from.
std::vector<double> internal_force(const mesh::CellMesh& m, const std::vector<double>& x, element::Kinematics kin,
                                   double* scale) {
  const model::NeoHookean film{1.0, 0.499};
  std::vector<double> f(x.size(), 0.0);
  *scale = 0;
  const int nn = m.nodes_per_cell(), dim = m.dim;
  for (int c = 0; c < m.num_cells(); ++c) {
    const int* cell = &m.cells[c * nn];
    double energy = 0;
    Eigen::VectorXd fe(nn * dim);
    if (dim == 2) {
      element::AxisymCoords X, xc;
      for (int a = 0; a < nn; ++a)
        for (int d = 0; d < dim; ++d) {
          X(d, a) = m.coords[cell[a] * dim + d];
          xc(d, a) = x[cell[a] * dim + d];
        }
      element::AxisymVector fa;
      REQUIRE(element::axisym_q1p0(film, kin, X, xc, energy, fa) == element::ElementStatus::ok);
      fe = fa;
    } else {
      element::HexCoords X, xc;
      for (int a = 0; a < nn; ++a)
        for (int d = 0; d < dim; ++d) {
          X(d, a) = m.coords[cell[a] * dim + d];
          xc(d, a) = x[cell[a] * dim + d];
        }
      element::HexVector fh;
      REQUIRE(element::hex_q1p0(film, kin, X, xc, energy, fh) == element::ElementStatus::ok);
      fe = fh;
    }
    for (int a = 0; a < nn * dim; ++a) {
      f[cell[a / dim] * dim + a % dim] += fe(a);
      *scale = std::max(*scale, std::abs(fe(a)));
    }
  }
  return f;
}

}  // namespace

TEST_CASE("refined film: patch test across the transitions", "[mesh][refine]") {
  const bool axisymmetric = GENERATE(true, false);
  const element::Kinematics kin = GENERATE(element::Kinematics::finite, element::Kinematics::small);
  const mesh::CellMesh m = scene::refined_film_mesh(small_film(axisymmetric));
  const bool finite = kin == element::Kinematics::finite;
  // A homogeneous deformation: axisymmetric r = l R, z = b Z + c (the only ones the section
  // allows); 3D x = F X + c with a general F (det ~1.2 finite, |H| ~ 0.02 small).
  Mat3 F;
  if (axisymmetric) F << (finite ? 1.3 : 1.02), 0, 0, 0, (finite ? 0.8 : 0.99), 0, 0, 0, 1;
  else if (finite) F << 1.25, 0.3, -0.1, 0.1, 0.85, 0.2, -0.2, 0.15, 1.1;
  else F << 1.02, 0.01, -0.005, 0.004, 0.99, 0.008, -0.01, 0.006, 1.015;
  const Vec3 c(0.0, 0.3, 0.5);
  const int dim = m.dim;
  std::vector<double> x(m.coords.size());
  for (int n = 0; n < m.num_nodes(); ++n) {
    Vec3 X(0, 0, 0);
    for (int d = 0; d < dim; ++d) X(d) = m.coords[n * dim + d];
    if (axisymmetric) X = Vec3(X(0), X(1), 0);
    const Vec3 y = F * X + (axisymmetric ? Vec3(0, c(2), 0) : c);
    for (int d = 0; d < dim; ++d) x[n * dim + d] = y(d);
  }
  double scale = 0;
  const std::vector<double> f = internal_force(m, x, kin, &scale);
  // The interior nodes are in equilibrium (the boundary ones carry the homogeneous stress's
  // tractions): their force cancels to roundoff of the element forces, ~1e-16 of the largest
  // times the few cells that meet there.
  const double tol = 1e-12 * scale, W = 20.0, R0 = 20.0, eps = 1e-9;
  double worst = 0;
  int interior = 0;
  for (int n = 0; n < m.num_nodes(); ++n) {
    bool inside = true;
    for (int d = 0; d < dim; ++d) {
      const double v = m.coords[n * dim + d];
      inside = inside && (d + 1 == dim ? v > -R0 + eps && v < -eps : v > eps && v < W - eps);
    }
    if (!inside) continue;
    ++interior;
    for (int d = 0; d < dim; ++d) worst = std::max(worst, std::abs(f[n * dim + d]));
  }
  CAPTURE(axisymmetric, finite, scale, worst, interior);
  CHECK(interior > 0);
  CHECK(worst < tol);
}
