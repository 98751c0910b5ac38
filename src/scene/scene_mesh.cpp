#include "cgc/scene/scene_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <tuple>

#include "cgc/core/math.hpp"
#include "cgc/core/options.hpp"
#include "cgc/mesh/faces.hpp"
#include "cgc/scene/refined_mesh.hpp"

namespace cgc::scene {

namespace {

struct Point2 {
  double r, z;
};

Point2 lerp(Point2 a, Point2 b, double t) { return {a.r + t * (b.r - a.r), a.z + t * (b.z - a.z)}; }

// A structured patch of (nx+1) x (ny+1) nodes, ordered i fastest.
struct Patch {
  int nx, ny;
  std::vector<Point2> nodes;
  const Point2& at(int i, int j) const { return nodes[j * (nx + 1) + i]; }
};

// The Coons (transfinite) blend at (s, t) in [0, 1]^2 of the boundary points b(s), tp(s), l(t),
// rt(t) and the corners c = {b(0), b(1), tp(0), tp(1)}.
Point2 coons(Point2 b, Point2 tp, Point2 l, Point2 rt, const std::array<Point2, 4>& c, double s, double t) {
  auto blend = [&](double bv, double tv, double lv, double rv, double k00, double k10, double k01, double k11) {
    return (1 - t) * bv + t * tv + (1 - s) * lv + s * rv -
           ((1 - s) * (1 - t) * k00 + s * (1 - t) * k10 + (1 - s) * t * k01 + s * t * k11);
  };
  return {blend(b.r, tp.r, l.r, rt.r, c[0].r, c[1].r, c[2].r, c[3].r),
          blend(b.z, tp.z, l.z, rt.z, c[0].z, c[1].z, c[2].z, c[3].z)};
}

// Transfinite interpolation between four boundary node rows: bottom/top run along i, left/right
// along j; corners shared. The blend parameters are the boundaries' own node fractions, so graded
// boundaries carry their grading into the interior.
Patch transfinite(const std::vector<Point2>& bottom, const std::vector<Point2>& top,
                  const std::vector<Point2>& left, const std::vector<Point2>& right,
                  const std::vector<double>& xi, const std::vector<double>& eta) {
  Patch p{static_cast<int>(bottom.size()) - 1, static_cast<int>(left.size()) - 1, {}};
  p.nodes.reserve(bottom.size() * left.size());
  const std::array<Point2, 4> corners{bottom.front(), bottom.back(), top.front(), top.back()};
  for (int j = 0; j <= p.ny; ++j)
    for (int i = 0; i <= p.nx; ++i) p.nodes.push_back(coons(bottom[i], top[i], left[j], right[j], corners, xi[i], eta[j]));
  return p;
}

std::vector<double> fractions(const std::vector<double>& nodes) {
  std::vector<double> f(nodes.size());
  for (size_t i = 0; i < nodes.size(); ++i) f[i] = nodes[i] / nodes.back();
  return f;
}

// Builds a CellMesh from patches, merging nodes of one body that coincide (never across bodies:
// the sphere's pole and the block's corner share a position in the reference configuration).
class MeshBuilder {
public:
  explicit MeshBuilder(double tol) : tol_(tol) { mesh_.dim = 2; }

  // Adds the patch's cells to `body`, cell (i, j) of the patch after those before it.
  void add(const Patch& p, int body) {
    std::vector<int> id(p.nodes.size());
    for (size_t k = 0; k < p.nodes.size(); ++k) id[k] = node(p.nodes[k], body);
    for (int j = 0; j < p.ny; ++j)
      for (int i = 0; i < p.nx; ++i) {
        const int n0 = j * (p.nx + 1) + i;
        for (int n : {n0, n0 + 1, n0 + p.nx + 2, n0 + p.nx + 1}) mesh_.cells.push_back(id[n]);
        mesh_.cell_body.push_back(body);
      }
  }

  // Adds the quad of corners x (counterclockwise) to `body`; returns its cell index.
  int add_quad(const std::array<Point2, 4>& x, int body) {
    for (const Point2& p : x) mesh_.cells.push_back(node(p, body));
    mesh_.cell_body.push_back(body);
    return mesh_.num_cells() - 1;
  }

  int num_cells() const { return mesh_.num_cells(); }
  // Face f (faces.hpp) of cell c onto the contact surface of `body`.
  void add_face(int c, int f, int body) { mesh::add_contact_face(mesh_, c, f, body); }

  mesh::CellMesh finish() {
    mesh_.constraints.assign(mesh_.num_nodes(), {mesh::Constraint::free, mesh::Constraint::free, mesh::Constraint::free});
    return std::move(mesh_);
  }

private:
  int node(Point2 x, int body) {
    const auto key = std::make_tuple(body, std::llround(x.r / tol_), std::llround(x.z / tol_));
    auto it = index_.find(key);
    if (it != index_.end()) return it->second;
    const int id = mesh_.num_nodes();
    mesh_.coords.insert(mesh_.coords.end(), {x.r, x.z});
    index_.emplace(key, id);
    return id;
  }

  double tol_;
  mesh::CellMesh mesh_;
  std::map<std::tuple<int, long long, long long>, int> index_;
};

Point2 on_sphere(double R, double theta) { return {R * std::sin(theta), R - R * std::cos(theta)}; }

// The lower half of the sphere in three patches: A (pole to 45 degrees, from the surface down to
// the core), B (45 to 90 degrees) and the core square C = [0, s] x [R - s, R], s = R / 2.
struct HalfSphere {
  double R, s, quarter;  // quarter: the arc of A and of B
  Point2 corner, mid;    // the core's corner (s, R - s); the surface at 45 degrees
  explicit HalfSphere(double radius)
      : R(radius), s(0.5 * radius), quarter(0.25 * pi * radius), corner{s, R - s}, mid(on_sphere(R, 0.25 * pi)) {}
  double depth() const { return R - s; }  // A's depth along the axis
  // A's point at the fractions xi along the arc from the pole, eta from the surface to the core.
  Point2 in_a(double xi, double eta) const {
    return coons(on_sphere(R, 0.25 * pi * xi), {s * xi, R - s}, {0.0, (R - s) * eta}, lerp(mid, corner, eta),
                 {Point2{0.0, 0.0}, mid, Point2{0.0, R - s}, corner}, xi, eta);
  }
};

// B and C beside A, whose side on the diagonal has the depth fractions fd and whose top (the
// core's bottom) the arc fractions fa; B's arc graded from h_end (A's last surface size).
void add_equator_and_core(MeshBuilder& mb, const SphereMeshOptions& o, const HalfSphere& g, const std::vector<double>& fa,
                          const std::vector<double>& fd, double h_end) {
  const double R = g.R, s = g.s;
  const std::vector<double> fB = fractions(graded_nodes(g.quarter, h_end, 0.0, o.growth));
  std::vector<Point2> arc_b, core_right, axis_core, diagonal, equator, core_bottom, top;
  for (double f : fB) {
    arc_b.push_back(on_sphere(R, 0.25 * pi * (1 + f)));
    core_right.push_back({s, R - s + s * f});
    axis_core.push_back({0.0, R - s + s * f});
  }
  for (double f : fd) {
    diagonal.push_back(lerp(g.mid, g.corner, f));
    equator.push_back(lerp({R, R}, {s, R}, f));
  }
  for (double f : fa) {
    core_bottom.push_back({s * f, R - s});
    top.push_back({s * f, R});
  }
  const Patch B = transfinite(arc_b, core_right, diagonal, equator, fB, fd);
  const int b0 = mb.num_cells();
  mb.add(B, sphere_body);
  mb.add(transfinite(core_bottom, top, axis_core, core_right, fa, fB), sphere_body);
  for (int i = B.nx; i > 0; --i) mb.add_face(b0 + i - 1, 0, sphere_body);  // B's surface, towards the pole
}

// The graded tensor mesh: A's arc nodes graded from the pole, its depth nodes from the surface.
void add_graded_half_sphere(MeshBuilder& mb, const SphereMeshOptions& o) {
  const HalfSphere g(o.R);
  const std::vector<double> arcA = graded_nodes(g.quarter, o.h, o.fine_extent * g.R, o.growth);
  const std::vector<double> fA = fractions(arcA), fd = fractions(graded_nodes(g.depth(), o.h, 2.0 * o.h, o.growth));
  std::vector<Point2> arc_a, core_bottom, axis, diagonal;
  for (double f : fA) {
    arc_a.push_back(on_sphere(g.R, 0.25 * pi * f));
    core_bottom.push_back({g.s * f, g.R - g.s});
  }
  for (double f : fd) {
    axis.push_back({0.0, g.depth() * f});
    diagonal.push_back(lerp(g.mid, g.corner, f));
  }
  const Patch A = transfinite(arc_a, core_bottom, axis, diagonal, fA, fd);
  const int a0 = mb.num_cells();
  mb.add(A, sphere_body);
  for (int i = A.nx; i > 0; --i) mb.add_face(a0 + i - 1, 0, sphere_body);  // A's surface, towards the pole
  add_equator_and_core(mb, o, g, fA, fd, arcA[arcA.size() - 1] - arcA[arcA.size() - 2]);
}

SectionRefinement body_section(const SphereMeshOptions& o, double width, double height) {
  SectionRefinement section;
  section.width = width;
  section.height = height;
  section.h = o.h;
  section.fine_width = o.fine_extent * o.R;
  section.fine_depth = o.fine_depth;
  section.coarsest = std::max(o.coarsest * o.R, o.h);  // below h: no coarser level
  section.depth_alone = true;
  return section;
}

// The plan's cells placed on `body` by `place`, counterclockwise; their edges on the plan's top
// z = 0 go onto the body's contact surface.
template <class Place>
void add_section(MeshBuilder& mb, const RefinedFilmPlan& plan, Place place, int body, double tol) {
  for (const SectionCell& c : plan.cells) {
    std::array<int, 4> k = c.corners;
    std::array<Point2, 4> x;
    for (int i = 0; i < 4; ++i) x[i] = place(plan.points[k[i]]);
    double twice_area = 0;
    for (int i = 0; i < 4; ++i) twice_area += x[i].r * x[(i + 1) % 4].z - x[(i + 1) % 4].r * x[i].z;
    if (twice_area < 0) {
      std::swap(x[1], x[3]);
      std::swap(k[1], k[3]);
    }
    const int cell = mb.add_quad(x, body);
    for (int f = 0; f < 4; ++f)
      if (std::abs(plan.points[k[f]][1]) < tol && std::abs(plan.points[k[(f + 1) % 4]][1]) < tol) mb.add_face(cell, f, body);
  }
}

// The sorted positions along `axis` (0: s, 1: depth) of the plan's points whose other
// coordinate is `at`.
std::vector<double> plan_line(const RefinedFilmPlan& plan, int axis, double at, double tol) {
  std::vector<double> out;
  for (const auto& p : plan.points)
    if (std::abs(p[1 - axis] - at) < tol) out.push_back(std::abs(p[axis]));
  std::sort(out.begin(), out.end());
  return out;
}

// A refined (refined_mesh.hpp) in its (arc, depth) coordinates, placed by its Coons map; B and
// C take the coarse lines of its sides.
void add_refined_half_sphere(MeshBuilder& mb, const SphereMeshOptions& o) {
  const HalfSphere g(o.R);
  const double tol = 1e-9 * g.R;
  const RefinedFilmPlan plan = refined_section(body_section(o, g.quarter, g.depth()));
  add_section(mb, plan, [&](const std::array<double, 2>& p) { return g.in_a(p[0] / g.quarter, -p[1] / g.depth()); },
              sphere_body, tol);
  const std::vector<double> surface = plan_line(plan, 0, 0.0, tol);
  add_equator_and_core(mb, o, g, fractions(plan_line(plan, 0, -g.depth(), tol)), fractions(plan_line(plan, 1, g.quarter, tol)),
                       surface[surface.size() - 1] - surface[surface.size() - 2]);
}

void add_graded_block(MeshBuilder& mb, const SphereMeshOptions& o) {
  const std::vector<double> r = graded_nodes(o.block_width * o.R, o.h, o.fine_extent * o.R, o.growth);
  const std::vector<double> d = graded_nodes(o.block_depth * o.R, o.h, 2.0 * o.h, o.growth);
  std::vector<Point2> bottom, top, left, right;
  for (double x : r) {
    bottom.push_back({x, -d.back()});
    top.push_back({x, 0.0});
  }
  for (auto it = d.rbegin(); it != d.rend(); ++it) {
    left.push_back({0.0, -*it});
    right.push_back({r.back(), -*it});
  }
  std::vector<double> fz(d.size());
  for (size_t j = 0; j < d.size(); ++j) fz[j] = 1.0 - d[d.size() - 1 - j] / d.back();
  const Patch P = transfinite(bottom, top, left, right, fractions(r), fz);
  const int top_row = mb.num_cells() + (P.ny - 1) * P.nx;
  mb.add(P, block_body);
  // The surface: the top edges (face 2) of the last cell row, outward normal +z, in -r.
  for (int i = P.nx; i > 0; --i) mb.add_face(top_row + i - 1, 2, block_body);
}

void add_refined_block(MeshBuilder& mb, const SphereMeshOptions& o) {
  const RefinedFilmPlan plan = refined_section(body_section(o, o.block_width * o.R, o.block_depth * o.R));
  add_section(mb, plan, [](const std::array<double, 2>& p) { return Point2{p[0], p[1]}; }, block_body, 1e-9 * o.R);
}

void set_constraints(mesh::CellMesh& m, const SphereMeshOptions& o) {
  const double tol = 1e-9 * o.R, bottom = -o.block_depth * o.R;
  for (int n = 0; n < m.num_nodes(); ++n) {
    const double r = m.coords[2 * n], z = m.coords[2 * n + 1];
    auto& c = m.constraints[n];
    if (r < tol) c[0] = mesh::Constraint::fixed;                 // axis: u_r = 0
    if (z > o.R - tol) c[1] = mesh::Constraint::driven_minus;    // equatorial cut: u_z = -u
    if (!o.rigid_flat && z < bottom + tol) c = {mesh::Constraint::fixed, mesh::Constraint::fixed, mesh::Constraint::free};
  }
}

}  // namespace

std::vector<double> graded_nodes(double length, double h, double uniform_length, double growth) {
  if (!(length > 0) || !(h > 0) || !(growth >= 1))
    throw std::invalid_argument("graded_nodes: need length > 0, h > 0, growth >= 1");
  std::vector<double> x{0.0};
  double size = h;
  while (x.back() + size < length) {
    x.push_back(x.back() + size);
    if (x.back() >= uniform_length) size *= growth;
  }
  // The remainder joins the last element if it is small (that element grows by at most half),
  // else it becomes an element of its own.
  if (length - x.back() < 0.5 * size && x.size() > 1) x.pop_back();
  x.push_back(length);
  return x;
}

void SphereMeshOptions::validate() const {
  need(R > 0, "sphere mesh: R (gamma_L) must be > 0");
  need(h > 0 && h <= 0.05 * R, "sphere mesh: h (element size at contact, in r0) must be in (0, 0.05 R]");
  need(fine_extent > 0 && fine_extent <= 0.75, "sphere mesh: fine_extent must be in (0, 0.75] R");
  need(growth >= 1 && growth <= 2, "sphere mesh: growth must be in [1, 2]");
  need(block_width >= 1, "sphere mesh: block_width must be >= 1 R");
  need(block_depth >= 1, "sphere mesh: block_depth must be >= 1 R");
  need(fine_depth >= 0 && fine_depth <= 0.25 * R, "-fine_depth (r0) must be 0 (the graded mesh) or in (0, R0 / 4]", fine_depth);
  need(coarsest > 0 && coarsest <= 0.5, "sphere mesh: coarsest must be in (0, 0.5] R0");
}

mesh::CellMesh sphere_scene_mesh(const SphereMeshOptions& opt) {
  opt.validate();
  MeshBuilder mb(1e-9 * opt.R);
  const bool refined = opt.fine_depth > 0;
  if (refined) add_refined_half_sphere(mb, opt);
  else add_graded_half_sphere(mb, opt);
  if (!opt.rigid_flat) {
    if (refined) add_refined_block(mb, opt);
    else add_graded_block(mb, opt);
  }
  mesh::CellMesh m = mb.finish();
  set_constraints(m, opt);
  return m;
}

const char* far_side_name(FarSide side) {
  return side == FarSide::roller ? "roller" : side == FarSide::clamped ? "clamped" : "free";
}

void IndentMeshOptions::validate() const {
  need(R0 > 0, "indent mesh: R0 (gamma_L) must be > 0");
  need(elements_per_R0 >= 2 && elements_per_R0 <= 200, "indent mesh: elements along R0 must be in [2, 200]");
  need(width >= 1 && width <= 20, "-segment (the segment's half-width, R0) must be in [1, 20]", width);
  need(growth >= 1 && growth <= 2, "indent mesh: growth must be in [1, 2]");
  if (refine_h == 0) {
    need(fine_extent > 0 && fine_extent <= width, "-fine_extent must be in (0, -segment] R0", fine_extent);
    return;
  }
  // The law changes over a fraction of r0 (-quadrature places the contact points within it).
  need(refine_h >= 0.05 && refine_h <= 1, "-refine_h (the finest element size, r0) must be 0 (off) or in [0.05, 1] to resolve r0", refine_h);
  need(refine_h <= R0 / elements_per_R0, "-refine_h must not exceed the -mesh element size R0/N it refines", refine_h);
  need(refine_radius > 0 && refine_radius <= width, "-refine_radius must be in (0, -segment] R0", refine_radius);
  need(refine_depth * R0 >= refine_h && refine_depth < 1,
       "-refine_depth (R0) must hold one element of -refine_h and lie within the film (< 1)", refine_depth);
}

namespace {
using mesh::Constraint;

// A node on a far side whose normal is component `normal`, given the substrate's condition (the
// clamped side is held as the substrate is).
void hold_far_side(FarSide side, int normal, const std::array<Constraint, 3>& substrate, std::array<Constraint, 3>& c) {
  if (side == FarSide::roller) c[normal] = Constraint::fixed;
  if (side == FarSide::clamped) c = substrate;
}

// The film's section in (r, z): quads counterclockwise, top edges walked towards the axis (the
// film below them, outward normal +z), the substrate side driven up by u, the rim r = W held as
// `side` says.
mesh::CellMesh axisymmetric_film(const std::vector<double>& rs, const std::vector<double>& ds, FarSide side) {
  const int nr = static_cast<int>(rs.size()), nz = static_cast<int>(ds.size());
  mesh::CellMesh m;
  m.dim = 2;
  auto id = [&](int i, int k) { return k * nr + i; };
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nr; ++i) m.coords.insert(m.coords.end(), {rs[i], -ds[nz - 1 - k]});
  for (int k = 0; k + 1 < nz; ++k)
    for (int i = 0; i + 1 < nr; ++i) {
      m.cells.insert(m.cells.end(), {id(i, k), id(i + 1, k), id(i + 1, k + 1), id(i, k + 1)});
      m.cell_body.push_back(film_body);
    }
  for (int i = 0; i + 1 < nr; ++i) mesh::add_contact_face(m, (nz - 2) * (nr - 1) + i, 2, film_body);  // top edges
  const std::array<Constraint, 3> substrate{Constraint::fixed, Constraint::driven_plus, Constraint::free};
  m.constraints.assign(m.num_nodes(), {Constraint::free, Constraint::free, Constraint::free});
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nr; ++i) {
      auto& c = m.constraints[id(i, k)];
      if (i == 0) c[0] = Constraint::fixed;  // the axis
      if (i == nr - 1) hold_far_side(side, 0, substrate, c);
      if (k == 0) c = substrate;
    }
  return m;
}
}  // namespace

namespace {
std::vector<double> film_lateral(const IndentMeshOptions& o) {
  return graded_nodes(o.width * o.R0, o.R0 / o.elements_per_R0, o.fine_extent * o.R0, o.growth);
}
std::vector<double> film_depth(const IndentMeshOptions& o) {
  const double h = o.R0 / o.elements_per_R0;
  return graded_nodes(o.R0, h, o.grade_depth ? 0.3 * o.R0 : o.R0, o.growth);
}
}  // namespace

long long indent_scene_nodes(const IndentMeshOptions& o) {
  o.validate();
  if (o.refine_h > 0) return refined_film_nodes(refined_film_plan(o), o.axisymmetric);
  const long long nx = static_cast<long long>(film_lateral(o).size()), nz = static_cast<long long>(film_depth(o).size());
  return (o.axisymmetric ? nx : nx * nx) * nz;
}

mesh::CellMesh indent_scene_mesh(const IndentMeshOptions& o) {
  o.validate();
  if (o.refine_h > 0) return refined_film_mesh(o);
  const std::vector<double> xs = film_lateral(o), ds = film_depth(o);
  if (o.axisymmetric) return axisymmetric_film(xs, ds, o.far_side);
  const int nx = static_cast<int>(xs.size()), nz = static_cast<int>(ds.size());
  mesh::CellMesh m;
  m.dim = 3;
  auto id = [&](int i, int j, int k) { return (k * nx + j) * nx + i; };
  for (int k = 0; k < nz; ++k)  // k = 0 at the substrate, z ascending to the free surface
    for (int j = 0; j < nx; ++j)
      for (int i = 0; i < nx; ++i) m.coords.insert(m.coords.end(), {xs[i], xs[j], -ds[nz - 1 - k]});
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < nx; ++j)
      for (int i = 0; i + 1 < nx; ++i) {
        for (int kk : {k, k + 1})
          m.cells.insert(m.cells.end(), {id(i, j, kk), id(i + 1, j, kk), id(i + 1, j + 1, kk), id(i, j + 1, kk)});
        m.cell_body.push_back(film_body);
      }
  for (int j = 0; j + 1 < nx; ++j)
    for (int i = 0; i + 1 < nx; ++i)  // the top faces (face 1) of the top layer
      mesh::add_contact_face(m, ((nz - 2) * (nx - 1) + j) * (nx - 1) + i, 1, film_body);
  const std::array<Constraint, 3> substrate{Constraint::fixed, Constraint::fixed, Constraint::driven_plus};
  m.constraints.assign(m.num_nodes(), {Constraint::free, Constraint::free, Constraint::free});
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < nx; ++j)
      for (int i = 0; i < nx; ++i) {
        auto& c = m.constraints[id(i, j, k)];
        if (i == 0) c[0] = Constraint::fixed;  // symmetry plane x = 0
        if (j == 0) c[1] = Constraint::fixed;  // symmetry plane y = 0
        if (i == nx - 1) hold_far_side(o.far_side, 0, substrate, c);
        if (j == nx - 1) hold_far_side(o.far_side, 1, substrate, c);
        if (k == 0) c = substrate;
      }
  return m;
}

}  // namespace cgc::scene
