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

// A small film with two transitions (levels 0, 1, 2): R0 = 20 r0, 30 r0 wide, the -mesh size
// 10 r0, refine_h 0.5 to 1 r0 deep (rounded to 3 layers) within 4 r0 of the axis (9 cells).
scene::IndentMeshOptions small_film(bool axisymmetric) {
  scene::IndentMeshOptions o;
  o.R0 = 20;
  o.elements_per_R0 = 2;
  o.width = 1.5;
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

TEST_CASE("refined film: conforming, its node count as planned", "[mesh][refine]") {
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
}

TEST_CASE("refined film: the surface, fine in the fine box only, coarser beyond", "[mesh][refine]") {
  const bool axisymmetric = GENERATE(true, false);
  const scene::IndentMeshOptions o = small_film(axisymmetric);
  const mesh::CellMesh m = scene::refined_film_mesh(o);
  const scene::RefinedFilmPlan plan = scene::refined_film_plan(o);
  CAPTURE(axisymmetric);
  // The contact surface: the whole top, once (the faces' areas, 2D lengths, add to W^2, W).
  const double W = o.width * o.R0, h = o.refine_h;
  const int npf = m.nodes_per_face();
  double area = 0;
  int fine_faces = 0;
  for (int f = 0; f < m.num_faces(); ++f) {
    const int* n = &m.contact_faces[f * npf];
    std::array<double, 2> hi{0, 0};  // the face's largest x, y (2D: r)
    double face_area = 0;
    for (int k = 0; k < npf; ++k) {
      CHECK(std::abs(m.coords[n[k] * m.dim + m.dim - 1]) < 1e-12);
      const double* a = &m.coords[n[k] * m.dim];
      const double* b = &m.coords[n[(k + 1) % npf] * m.dim];
      face_area += m.dim == 2 ? 0.5 * std::abs(b[0] - a[0]) : 0.5 * (a[0] * b[1] - b[0] * a[1]);
      for (int d = 0; d + 1 < m.dim; ++d) hi[d] = std::max(hi[d], a[d]);
    }
    area += std::abs(face_area);
    // Lateral coarsening: faces of the finest size (h, h^2) only in the fine box and, in 3D, on
    // the first y-coarsening chord beside it (x within its 2D transition and chord, 4 h, and y
    // within the fine width, where the chord's template meets the surface); any other face is at
    // least 2 h wide in one direction (the transitions' 2 h_0 layers, the y tail's 3 h).
    const double fw = plan.fine_width * (1 + 1e-12);
    if (hi[0] <= fw && hi[1] <= fw) ++fine_faces;
    else if (!(m.dim == 3 && hi[0] <= fw + 4 * h && hi[1] <= fw))
      CHECK(std::abs(face_area) >= (m.dim == 2 ? 2 * h : 2 * h * h) * (1 - 1e-12));
  }
  CHECK(area == Approx(m.dim == 2 ? W : W * W).epsilon(1e-12));
  const long long nx = std::llround(plan.fine_width / h);
  CHECK(fine_faces == (axisymmetric ? nx : nx * nx));
  // The fine box is what the options ask for, to the rounding of its cell counts to multiples of
  // 3 (1.5 h either way).
  CHECK(std::abs(plan.fine_width - o.refine_radius * o.R0) <= 1.5 * h + 1e-12);
  CHECK(std::abs(plan.fine_depth - o.refine_depth * o.R0) <= 1.5 * h + 1e-12);
}

TEST_CASE("refined film: the templates' quality, cubes in the fine box", "[mesh][refine]") {
  const bool axisymmetric = GENERATE(true, false);
  const scene::IndentMeshOptions o = small_film(axisymmetric);
  const mesh::CellMesh m = scene::refined_film_mesh(o);
  const scene::RefinedFilmPlan plan = scene::refined_film_plan(o);
  const long long nx = std::llround(plan.fine_width / o.refine_h), nz = std::llround(plan.fine_depth / o.refine_h);
  CAPTURE(axisymmetric);
  // Every corner Jacobian positive; the template's bound (header: fine edges s in [2/3 h_l,
  // 2 h_l] over layers 2 h_l high, corners >= min(s, h_l) / sqrt(s^2 + h_l^2) >= 1/sqrt(5)) on
  // the section, and in 3D 1/sqrt(6) where the y template's side quads (their 45-degree corner)
  // lie on the chord's turned rung (45 degrees); aspect ratios <= 6 (the fine box's section swept
  // over y edges up to 2 x 3 h beyond it).
  const mesh::MeshQuality q = mesh::mesh_quality(m);
  CAPTURE(q.max_aspect_ratio, q.min_scaled_jacobian);
  CHECK(q.min_scaled_jacobian > 0);
  REQUIRE(scene::lateral_size_cap == 2);
  CHECK(q.min_scaled_jacobian >= 1 / std::sqrt(axisymmetric ? 5.0 : 6.0) - 1e-12);
  CHECK(q.max_aspect_ratio <= 6 + 1e-12);
  // The fine box: cubes (squares) of size h, nx^2 nz (nx nz) of them.
  int box = 0;
  for (int c = 0; c < m.num_cells(); ++c) {
    bool inside = true;
    for (int k = 0; k < m.nodes_per_cell(); ++k) {
      const double* x = &m.coords[m.cells[c * m.nodes_per_cell() + k] * m.dim];
      for (int d = 0; d + 1 < m.dim; ++d) inside = inside && x[d] <= plan.fine_width * (1 + 1e-12);
      inside = inside && -x[m.dim - 1] <= plan.fine_depth * (1 + 1e-12);
    }
    if (!inside) continue;
    ++box;
    const mesh::CellQuality cq = mesh::cell_quality(m, c);
    CHECK(cq.min_scaled_jacobian == Approx(1).epsilon(1e-9));  // roundoff of the lines' positions
    CHECK(cq.aspect_ratio == Approx(1).epsilon(1e-9));
  }
  CHECK(box == (axisymmetric ? nx * nz : nx * nx * nz));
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
  const scene::IndentMeshOptions o = small_film(axisymmetric);
  const double tol = 1e-12 * scale, W = o.width * o.R0, R0 = o.R0, eps = 1e-9;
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
