#include "cgc/scene/refined_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

#include "cgc/mesh/faces.hpp"

namespace cgc::scene {

namespace {

int power_of_3(int l) {
  int p = 1;
  for (int i = 0; i < l; ++i) p *= 3;
  return p;
}

// A point of a section: s along the lateral line, z the height (z = -depth).
struct SectionPoint {
  double s, z;
};
using SectionQuad = std::array<SectionPoint, 4>;  // counterclockwise in (s, z)

std::vector<double> every(const std::vector<double>& lines, int stride) {
  std::vector<double> out;
  for (size_t i = 0; i < lines.size(); i += stride) out.push_back(lines[i]);
  return out;
}

void uniform_quads(const std::vector<double>& s, double zt, double zb, std::vector<SectionQuad>& out) {
  for (size_t i = 0; i + 1 < s.size(); ++i) out.push_back({{{s[i], zb}, {s[i + 1], zb}, {s[i + 1], zt}, {s[i], zt}}});
}

// Per coarse edge [a, d] below three fine edges a < b < c < d above: the left, middle and right
// quads through the mid-height nodes (b, zm), (c, zm), and the bottom quad under them.
void transition_quads(const std::vector<double>& s, double zt, double zb, std::vector<SectionQuad>& out) {
  const double zm = 0.5 * (zt + zb);
  for (size_t i = 0; i + 3 < s.size(); i += 3) {
    const double a = s[i], b = s[i + 1], c = s[i + 2], d = s[i + 3];
    out.push_back({{{a, zb}, {b, zm}, {b, zt}, {a, zt}}});
    out.push_back({{{b, zm}, {c, zm}, {c, zt}, {b, zt}}});
    out.push_back({{{c, zm}, {d, zb}, {d, zt}, {c, zt}}});
    out.push_back({{{a, zb}, {d, zb}, {c, zm}, {b, zm}}});
  }
}

// Cells by their corner positions; nodes at one position are one node (the positions come from
// the same line arrays, so shared corners are bitwise equal; the key rounds to 1e-9 R0 anyway).
class FilmBuilder {
public:
  FilmBuilder(int dim, double tol) : tol_(tol) { mesh_.dim = dim; }

  void add_quad(const SectionQuad& q) {
    for (const SectionPoint& p : q) mesh_.cells.push_back(node({p.s, p.z, 0}));
    mesh_.cell_body.push_back(film_body);
  }
  // The section quad swept between e0 < e1: along y with s = x (along_y), or along x with s = y.
  // Either way the hexahedron's (xi, eta, zeta) frame is right-handed when the quad is
  // counterclockwise, so the extruded cell is positively oriented.
  void add_extruded(const SectionQuad& q, double e0, double e1, bool along_y) {
    auto at = [&](const SectionPoint& p, double e) {
      return along_y ? std::array<double, 3>{p.s, e, p.z} : std::array<double, 3>{e, p.s, p.z};
    };
    const std::array<std::array<double, 3>, 8> corners =
        along_y ? std::array<std::array<double, 3>, 8>{at(q[0], e0), at(q[1], e0), at(q[1], e1), at(q[0], e1),
                                                       at(q[3], e0), at(q[2], e0), at(q[2], e1), at(q[3], e1)}
                : std::array<std::array<double, 3>, 8>{at(q[0], e0), at(q[0], e1), at(q[1], e1), at(q[1], e0),
                                                       at(q[3], e0), at(q[3], e1), at(q[2], e1), at(q[2], e0)};
    for (const auto& x : corners) mesh_.cells.push_back(node(x));
    mesh_.cell_body.push_back(film_body);
  }
  void add_swept(const std::vector<SectionQuad>& quads, const std::vector<double>& e, bool along_y) {
    for (size_t j = 0; j + 1 < e.size(); ++j)
      for (const SectionQuad& q : quads) add_extruded(q, e[j], e[j + 1], along_y);
  }
  int num_cells() const { return mesh_.num_cells(); }
  mesh::CellMesh& mesh() { return mesh_; }

private:
  int node(const std::array<double, 3>& x) {
    const auto key = std::make_tuple(std::llround(x[0] / tol_), std::llround(x[1] / tol_), std::llround(x[2] / tol_));
    const auto it = index_.find(key);
    if (it != index_.end()) return it->second;
    const int id = mesh_.num_nodes();
    mesh_.coords.insert(mesh_.coords.end(), x.begin(), x.begin() + mesh_.dim);
    index_.emplace(key, id);
    return id;
  }

  double tol_;
  mesh::CellMesh mesh_;
  std::map<std::tuple<long long, long long, long long>, int> index_;
};

// The layers from the surface down: n0 layers of each level's size h_l = 3^l refine_h, then its
// transition, while level l + 1 is no coarser than the -mesh size R0/N and a transition and three
// of its layers still fit; the last level fills the film to the substrate.
std::vector<FilmLayer> film_layers(const IndentMeshOptions& o, int* levels) {
  const double h = o.refine_h, coarsest = o.R0 / o.elements_per_R0;
  const double transition = o.axisymmetric ? 2.0 : 4.0;  // 2 h_l per template sheet
  const int n0 = std::max(1, static_cast<int>(std::lround(o.refine_depth * o.R0 / h)));
  std::vector<FilmLayer> layers;
  double depth = 0;
  for (int l = 0;; ++l) {
    const double hl = h * power_of_3(l), band = n0 * hl;
    const bool coarsen = 3 * hl <= coarsest * (1 + 1e-9) && depth + band + (transition + 3) * hl <= o.R0 * (1 - 1e-9);
    if (!coarsen) {
      const double rest = o.R0 - depth;
      const int k = std::max(1, static_cast<int>(std::lround(rest / hl)));
      for (int i = 0; i < k; ++i) layers.push_back({l, depth + rest * i / k, i + 1 == k ? o.R0 : depth + rest * (i + 1) / k, false});
      *levels = l;
      return layers;
    }
    for (int i = 0; i < n0; ++i) layers.push_back({l, depth + i * hl, depth + (i + 1) * hl, false});
    depth += band;
    layers.push_back({l, depth, depth + transition * hl, true});
    depth += transition * hl;
  }
}

// The side conditions of indent_scene_mesh, by position: symmetry planes (the axis), far sides,
// and the substrate driven up by u.
void set_film_conditions(mesh::CellMesh& m, const IndentMeshOptions& o) {
  using mesh::Constraint;
  const double tol = 1e-9 * o.R0, W = o.width * o.R0;
  const int dim = m.dim;
  const std::array<Constraint, 3> substrate = dim == 2 ? std::array<Constraint, 3>{Constraint::fixed, Constraint::driven_plus, Constraint::free}
                                                       : std::array<Constraint, 3>{Constraint::fixed, Constraint::fixed, Constraint::driven_plus};
  m.constraints.assign(m.num_nodes(), {Constraint::free, Constraint::free, Constraint::free});
  for (int n = 0; n < m.num_nodes(); ++n) {
    auto& c = m.constraints[n];
    for (int d = 0; d + 1 < dim; ++d) {
      const double x = m.coords[n * dim + d];
      if (x < tol) c[d] = Constraint::fixed;
      if (x > W - tol && o.far_side == FarSide::roller) c[d] = Constraint::fixed;
      if (x > W - tol && o.far_side == FarSide::clamped) c = substrate;
    }
    if (m.coords[n * dim + dim - 1] < -o.R0 + tol) c = substrate;
  }
}

}  // namespace

std::vector<double> capped_graded_nodes(double length, double h, double uniform_length, double growth, double cap) {
  std::vector<double> x{0.0};
  double size = h;
  while (x.back() + size < length) {
    x.push_back(x.back() + size);
    if (x.back() >= uniform_length) size = std::min(size * growth, cap);
  }
  if (length - x.back() < 0.5 * size && x.size() > 1) x.pop_back();  // as graded_nodes
  // A last element above the cap (up to 1.5 of it) is halved: both halves lie in (cap/2, cap].
  const double last = length - x.back();
  if (last > cap) x.push_back(x.back() + 0.5 * last);
  x.push_back(length);
  return x;
}

std::vector<double> lateral_lines(double length, double h, double uniform_length, double growth, int multiple) {
  const double cap = lateral_size_cap * h;
  for (double uniform = uniform_length; uniform < length; uniform += h) {
    std::vector<double> x = capped_graded_nodes(length, h, uniform, growth, cap);
    if ((x.size() - 1) % multiple == 0) return x;
  }
  const long long steps = std::max(1LL, std::llround(std::ceil(length / h / multiple - 1e-9)));
  const int n = static_cast<int>(steps) * multiple;  // uniform throughout, size <= h
  std::vector<double> x(n + 1);
  for (int i = 0; i <= n; ++i) x[i] = length * i / n;
  return x;
}

RefinedFilmPlan refined_film_plan(const IndentMeshOptions& o) {
  if (!(o.refine_h > 0)) throw std::invalid_argument("refined_film_plan: needs -refine_h > 0");
  RefinedFilmPlan plan;
  plan.layers = film_layers(o, &plan.levels);
  plan.lateral = lateral_lines(o.width * o.R0, o.refine_h, o.refine_radius * o.R0, o.growth, power_of_3(plan.levels));
  return plan;
}

long long refined_film_nodes(const RefinedFilmPlan& plan, bool axisymmetric) {
  const long long N0 = static_cast<long long>(plan.lateral.size()) - 1;
  auto cells = [&](int l) { return N0 / power_of_3(l); };
  auto plane = [&](int l) { return axisymmetric ? cells(l) + 1 : (cells(l) + 1) * (cells(l) + 1); };
  long long nodes = plane(0);
  for (const FilmLayer& layer : plan.layers) {
    const int l = layer.level;
    if (!layer.transition) {
      nodes += plane(l);
    } else if (axisymmetric) {
      nodes += 2 * cells(l + 1) + plane(l + 1);  // the mid-height nodes and the bottom line
    } else {  // sheet one's mid-height nodes and bottom plane, then sheet two's
      const long long fine = cells(l) + 1, coarse = cells(l + 1) + 1;
      nodes += 2 * cells(l + 1) * fine + coarse * fine + 2 * cells(l + 1) * coarse + plane(l + 1);
    }
  }
  return nodes;
}

mesh::CellMesh refined_film_mesh(const IndentMeshOptions& o) {
  o.validate();
  const RefinedFilmPlan plan = refined_film_plan(o);
  FilmBuilder fb(o.axisymmetric ? 2 : 3, 1e-9 * o.R0);
  std::vector<int> top_cells;
  for (const FilmLayer& layer : plan.layers) {
    const std::vector<double> fine = every(plan.lateral, power_of_3(layer.level));
    const double zt = -layer.top, zb = -layer.bottom, zm = 0.5 * (zt + zb);
    const int first = fb.num_cells();
    std::vector<SectionQuad> quads;
    if (!layer.transition) {
      uniform_quads(fine, zt, zb, quads);
      if (o.axisymmetric) for (const SectionQuad& q : quads) fb.add_quad(q);
      else fb.add_swept(quads, fine, true);
    } else if (o.axisymmetric) {
      transition_quads(fine, zt, zb, quads);
      for (const SectionQuad& q : quads) fb.add_quad(q);
    } else {  // coarsen x over the fine y lines, then y over the coarse x lines
      transition_quads(fine, zt, zm, quads);
      fb.add_swept(quads, fine, true);
      quads.clear();
      transition_quads(fine, zm, zb, quads);
      fb.add_swept(quads, every(plan.lateral, power_of_3(layer.level + 1)), false);
    }
    if (layer.top == 0)
      for (int c = first; c < fb.num_cells(); ++c) top_cells.push_back(c);
  }
  mesh::CellMesh& m = fb.mesh();
  // The surface: the top edges (2D, edge 2) or faces (3D, face 1) of the first layer, outward +z.
  for (int c : top_cells) mesh::add_contact_face(m, c, o.axisymmetric ? 2 : 1, film_body);
  set_film_conditions(m, o);
  return std::move(m);
}

}  // namespace cgc::scene
