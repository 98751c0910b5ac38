#include "cgc/scene/refined_mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "cgc/core/math.hpp"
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

// Every third line; a tail of one or two edges beyond the last group of three is kept.
std::vector<double> every_third(const std::vector<double>& lines) {
  std::vector<double> out;
  size_t i = 0;
  for (; i < lines.size(); i += 3) out.push_back(lines[i]);
  for (i -= 2; i < lines.size(); ++i) out.push_back(lines[i]);
  return out;
}

void uniform_quads(const std::vector<double>& s, double zt, double zb, std::vector<SectionQuad>& out) {
  for (size_t i = 0; i + 1 < s.size(); ++i) out.push_back({{{s[i], zb}, {s[i + 1], zb}, {s[i + 1], zt}, {s[i], zt}}});
}

// Per coarse edge [a, d] below three fine edges a < b < c < d above: the left, middle and right
// quads through the mid-height nodes (b, zm), (c, zm), and the bottom quad under them; a tail
// of one or two edges beyond the last group of three passes through as single quads.
void transition_quads(const std::vector<double>& s, double zt, double zb, std::vector<SectionQuad>& out) {
  const double zm = 0.5 * (zt + zb);
  size_t i = 0;
  for (; i + 3 < s.size(); i += 3) {
    const double a = s[i], b = s[i + 1], c = s[i + 2], d = s[i + 3];
    out.push_back({{{a, zb}, {b, zm}, {b, zt}, {a, zt}}});
    out.push_back({{{b, zm}, {c, zm}, {c, zt}, {b, zt}}});
    out.push_back({{{c, zm}, {d, zb}, {d, zt}, {c, zt}}});
    out.push_back({{{a, zb}, {d, zb}, {c, zm}, {b, zm}}});
  }
  for (; i + 1 < s.size(); ++i) out.push_back({{{s[i], zb}, {s[i + 1], zb}, {s[i + 1], zt}, {s[i], zt}}});
}

double signed_area(const SectionQuad& q) {
  double a = 0;
  for (int k = 0; k < 4; ++k) a += q[k].s * q[(k + 1) % 4].z - q[(k + 1) % 4].s * q[k].z;
  return 0.5 * a;
}

// The same quad counterclockwise, its first corner kept.
SectionQuad counterclockwise(SectionQuad q) {
  if (signed_area(q) < 0) std::swap(q[1], q[3]);
  return q;
}

using Point3 = std::array<double, 3>;

// Cells by their corner positions; nodes at one position are one node (the positions come from
// the same line arrays and the same arithmetic, so shared corners are bitwise equal; the key rounds
// to 1e-9 R0 anyway).
class FilmBuilder {
public:
  FilmBuilder(int dim, double tol) : tol_(tol) { mesh_.dim = dim; }

  void add_quad(const SectionQuad& q) {
    for (const SectionPoint& p : q) mesh_.cells.push_back(node({p.s, p.z, 0}));
    mesh_.cell_body.push_back(film_body);
  }
  // The hexahedron of corners c in kernel order (0-3 a face counterclockwise, 4-7 above them),
  // mirrored across its second axis if that order is left-handed.
  void add_hex(std::array<Point3, 8> c) {
    auto edge = [&](int a, int b) { return Vec3(c[b][0] - c[a][0], c[b][1] - c[a][1], c[b][2] - c[a][2]); };
    if (edge(0, 1).cross(edge(0, 3)).dot(edge(0, 4)) < 0) c = {c[3], c[2], c[1], c[0], c[7], c[6], c[5], c[4]};
    for (const Point3& x : c) mesh_.cells.push_back(node(x));
    mesh_.cell_body.push_back(film_body);
  }
  // The section quad q (counterclockwise in (x, z)) swept along y over each interval of `y`.
  void add_swept(const SectionQuad& q, const std::vector<double>& y) {
    auto at = [](const SectionPoint& p, double e) { return Point3{p.s, e, p.z}; };
    for (size_t j = 0; j + 1 < y.size(); ++j)
      add_hex({at(q[0], y[j]), at(q[1], y[j]), at(q[1], y[j + 1]), at(q[0], y[j + 1]), at(q[3], y[j]), at(q[2], y[j]),
               at(q[2], y[j + 1]), at(q[3], y[j + 1])});
  }
  // A chord cell (inner side q[0] q[1], outer q[3] q[2]) swept with the (y, -across) template
  // quads `t`: a template point (y, -v) lies at y, a fraction v across the chord on its rung.
  void add_chord(const SectionQuad& q, const std::vector<SectionQuad>& t) {
    auto at = [&](const SectionPoint& p, int e) {
      const SectionPoint& in = q[e], out = q[3 - e];
      const double v = -p.z;
      return Point3{(1 - v) * in.s + v * out.s, p.s, (1 - v) * in.z + v * out.z};
    };
    for (const SectionQuad& tq : t)
      add_hex({at(tq[0], 0), at(tq[1], 0), at(tq[1], 1), at(tq[0], 1), at(tq[3], 0), at(tq[2], 0), at(tq[2], 1), at(tq[3], 1)});
  }
  mesh::CellMesh& mesh() { return mesh_; }

private:
  int node(const Point3& x) {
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

// The section's quads into a plan, corners shared by position as in FilmBuilder.
class SectionBuilder {
public:
  SectionBuilder(RefinedFilmPlan& plan, double tol) : plan_(plan), tol_(tol) {}
  void add(const SectionQuad& q, int level) { add_cell(counterclockwise(q), level, false); }
  void add_chord(const SectionQuad& q, int level) { add_cell(q, level, true); }

private:
  void add_cell(const SectionQuad& q, int level, bool chord) {
    SectionCell c{{0, 0, 0, 0}, level, chord};
    for (int k = 0; k < 4; ++k) c.corners[k] = node(q[k]);
    plan_.cells.push_back(c);
  }
  int node(const SectionPoint& p) {
    const auto key = std::make_pair(std::llround(p.s / tol_), std::llround(p.z / tol_));
    const auto it = index_.find(key);
    if (it != index_.end()) return it->second;
    const int id = static_cast<int>(plan_.points.size());
    plan_.points.push_back({p.s, p.z});
    index_.emplace(key, id);
    return id;
  }

  RefinedFilmPlan& plan_;
  double tol_;
  std::map<std::pair<long long, long long>, int> index_;
};

// The lines of the section built so far: the box [0, s.back()] x [0, d.back()] (d the depth).
struct Frontier {
  std::vector<double> s, d;
};

// The cells of the tensor grid s x d outside the box [0, s_in] x [0, d_in].
void add_tensor(SectionBuilder& sb, const Frontier& f, double s_in, double d_in, int level, double tol) {
  for (size_t j = 0; j + 1 < f.d.size(); ++j)
    for (size_t i = 0; i + 1 < f.s.size(); ++i)
      if (f.s[i] > s_in - tol || f.d[j] > d_in - tol)
        sb.add({{{f.s[i], -f.d[j + 1]}, {f.s[i + 1], -f.d[j + 1]}, {f.s[i + 1], -f.d[j]}, {f.s[i], -f.d[j]}}}, level);
}

// Level l's transition under the frontier when it spans the whole width: the template under it
// alone (coarsening s), `t` high.
void add_transition_below(SectionBuilder& sb, Frontier& f, double t, int level) {
  const double D = f.d.back();
  std::vector<SectionQuad> quads;
  transition_quads(f.s, -D, -(D + t), quads);
  for (const SectionQuad& q : quads) sb.add(q, level);
  f.s = every_third(f.s);
  f.d.push_back(D + t);
}

// Level l's 2D transition around the frontier box: the template under it (coarsening s), turned
// on its side beside it (coarsening the depth), the corner square; then, in 3D, the chord that
// coarsens y, a layer `chord` across wrapping all that, its corner turned by a diagonal rung.
void add_transition(SectionBuilder& sb, Frontier& f, double t, double chord, int level) {
  const double S = f.s.back(), D = f.d.back();
  std::vector<SectionQuad> quads;
  transition_quads(f.s, -D, -(D + t), quads);
  for (const SectionQuad& q : quads) sb.add(q, level);
  quads.clear();
  transition_quads(f.d, 0, -1, quads);  // (depth, -across) mapped to (S + across t, -depth)
  for (SectionQuad q : quads) {
    for (SectionPoint& p : q) p = {S - p.z * t, -p.s};
    sb.add(q, level);
  }
  sb.add({{{S, -(D + t)}, {S + t, -(D + t)}, {S + t, -D}, {S, -D}}}, level);
  f.s = every_third(f.s);
  f.s.push_back(S + t);
  f.d = every_third(f.d);
  f.d.push_back(D + t);
  if (chord == 0) return;
  const double Sc = S + t, Dc = D + t;
  for (size_t j = 0; j + 1 < f.d.size(); ++j) {  // down the side s = Sc
    const double out = j + 2 == f.d.size() ? Dc + chord : f.d[j + 1];
    sb.add_chord({{{Sc, -f.d[j]}, {Sc, -f.d[j + 1]}, {Sc + chord, -out}, {Sc + chord, -f.d[j]}}}, level);
  }
  for (size_t i = 0; i + 1 < f.s.size(); ++i) {  // along the bottom, out from the axis
    const double out = i + 2 == f.s.size() ? Sc + chord : f.s[i + 1];
    sb.add_chord({{{f.s[i], -Dc}, {f.s[i + 1], -Dc}, {out, -(Dc + chord)}, {f.s[i], -(Dc + chord)}}}, level);
  }
  // Its outer side has the inner side's lines, the corner's moved out along the diagonal.
  f.s.back() = Sc + chord;
  f.d.back() = Dc + chord;
}

// The count of cells of size h beyond `lines` that makes them a multiple of 3, at least n.
int band_cells(const std::vector<double>& lines, int n) {
  int m = n;
  while ((static_cast<int>(lines.size()) - 1 + m) % 3 != 0) ++m;
  return m;
}

void extend_by(std::vector<double>& lines, int cells, double h) {
  const double base = lines.back();
  for (int i = 1; i <= cells; ++i) lines.push_back(base + i * h);
}

// Lines of about size h from lines.back() to `end`, the last one `end`.
void extend_to(std::vector<double>& lines, double end, double h) {
  const double base = lines.back(), rest = end - base;
  if (rest <= 1e-9 * end) return;
  const int k = std::max(1, static_cast<int>(std::lround(rest / h)));
  for (int i = 1; i <= k; ++i) lines.push_back(i == k ? end : base + rest * i / k);
}

// k h, k the multiple of 3 nearest to length / h (at least 3, at most what fits in `room`).
int cells_multiple_of_3(double length, double h, double room) {
  const int most = std::max(3, 3 * static_cast<int>(std::floor(room / h / 3 + 1e-9)));
  return std::min(most, std::max(3, 3 * static_cast<int>(std::lround(length / h / 3))));
}

std::vector<double> uniform_lines(double length, int n) {
  std::vector<double> x(n + 1);
  for (int i = 0; i <= n; ++i) x[i] = length * i / n;
  return x;
}

// The section: the fine box, then per level its transition and a band of n0 cells of the next
// size beyond, while the next size is no coarser than `coarsest` and a band, a transition and a
// cell of the size after it still fit; the last level fills the section. With `depth_alone`, a
// level for which the width has no room fills the width and coarsens under it only.
void build_section(const SectionRefinement& o, RefinedFilmPlan& plan) {
  const double h = o.h, W = o.width, H = o.height, tol = 1e-9 * std::max(W, H);
  const int n0 = cells_multiple_of_3(o.fine_depth, h, H - h);
  const int nx = cells_multiple_of_3(o.fine_width, h, W);
  SectionBuilder sb(plan, tol);
  Frontier f{uniform_lines(nx * h, nx), uniform_lines(n0 * h, n0)};
  plan.fine_width = f.s.back();
  plan.fine_depth = f.d.back();
  add_tensor(sb, f, 0, 0, 0, tol);
  bool full_width = false;
  for (int l = 0;; ++l) {
    const double hl = h * power_of_3(l), T = (o.chords ? 4 : 2) * hl;
    const int ms = l == 0 ? 0 : band_cells(f.s, n0), md = l == 0 ? 0 : band_cells(f.d, n0);
    const bool deeper = 3 * hl <= o.coarsest * (1 + 1e-9) && f.d.back() + md * hl + T + 3 * hl <= H * (1 + 1e-9);
    const bool wider = !full_width && f.s.back() + ms * hl + T + 3 * hl <= W * (1 + 1e-9);
    const double S = f.s.back(), D = f.d.back();
    if (!deeper || (!wider && !full_width && !o.depth_alone)) {
      extend_to(f.s, W, hl);
      extend_to(f.d, H, hl);
      add_tensor(sb, f, S, D, l, tol);
      plan.levels = l;
      return;
    }
    if (wider) extend_by(f.s, ms, hl);
    else extend_to(f.s, W, hl);
    extend_by(f.d, md, hl);
    add_tensor(sb, f, S, D, l, tol);
    if (wider) {
      add_transition(sb, f, 2 * hl, o.chords ? 2 * hl : 0, l);
    } else {
      full_width = true;
      add_transition_below(sb, f, 2 * hl, l);
    }
  }
}

// The 3D film's y lines per level (see the header).
std::vector<std::vector<double>> film_y_lines(const IndentMeshOptions& o, const RefinedFilmPlan& plan) {
  const double W = o.width * o.R0, h = o.refine_h;
  if (plan.levels == 0) return {uniform_lines(W, std::max(1, static_cast<int>(std::lround(W / h))))};
  const std::vector<double> y1 = lateral_lines(W, 3 * h, plan.fine_width, o.growth, power_of_3(plan.levels - 1));
  std::vector<double> y0{0.0};
  for (size_t i = 0; i + 1 < y1.size(); ++i) {
    if (y1[i + 1] <= plan.fine_width * (1 + 1e-9))
      for (int k = 1; k < 3; ++k) y0.push_back(y1[i] + (y1[i + 1] - y1[i]) * k / 3);
    y0.push_back(y1[i + 1]);
  }
  std::vector<std::vector<double>> y{y0, y1};
  for (int l = 2; l <= plan.levels; ++l) y.push_back(every(y1, power_of_3(l - 1)));
  return y;
}

// The (y, -across) quads of a y-coarsening chord: per coarse edge the four-quad template where it
// holds three fine edges, a single quad where it holds one.
std::vector<SectionQuad> chord_template(const std::vector<double>& fine, const std::vector<double>& coarse) {
  std::vector<SectionQuad> out;
  size_t i = 0;
  for (size_t j = 0; j + 1 < coarse.size(); ++j) {
    size_t k = i;
    while (k + 1 < fine.size() && fine[k] < coarse[j + 1] - 1e-9 * coarse.back()) ++k;
    const std::vector<double> edge(fine.begin() + i, fine.begin() + k + 1);
    if (k - i == 3) transition_quads(edge, 0, -1, out);
    else if (k - i == 1) uniform_quads(edge, 0, -1, out);
    else throw std::logic_error("refined film: y lines of consecutive levels do not nest by 3");
    i = k;
  }
  return out;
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

RefinedFilmPlan refined_section(const SectionRefinement& o) {
  if (!(o.h > 0) || !(o.width > 0) || !(o.height > 0) || !(o.coarsest >= o.h))
    throw std::invalid_argument("refined_section: needs h > 0, a section and coarsest >= h");
  RefinedFilmPlan plan;
  build_section(o, plan);
  return plan;
}

RefinedFilmPlan refined_film_plan(const IndentMeshOptions& o) {
  if (!(o.refine_h > 0)) throw std::invalid_argument("refined_film_plan: needs -refine_h > 0");
  SectionRefinement section;
  section.width = o.width * o.R0;
  section.height = o.R0;
  section.h = o.refine_h;
  section.fine_width = o.refine_radius * o.R0;
  section.fine_depth = o.refine_depth * o.R0;
  section.coarsest = o.R0 / o.elements_per_R0;
  section.chords = !o.axisymmetric;
  RefinedFilmPlan plan = refined_section(section);
  if (!o.axisymmetric) plan.y_lines = film_y_lines(o, plan);
  return plan;
}

long long refined_film_nodes(const RefinedFilmPlan& plan, bool axisymmetric) {
  if (axisymmetric) return static_cast<long long>(plan.points.size());
  // A section point carries the y lines of the finest level among its cells (they nest); a chord
  // adds, on each of its rungs, two mid-height nodes per coarsened y edge (three fine lines less
  // one coarse line, each coarse edge removing two).
  std::vector<int> level(plan.points.size(), plan.levels);
  std::vector<std::set<std::pair<int, int>>> rungs(plan.levels + 1);
  for (const SectionCell& c : plan.cells) {
    for (int k = 0; k < 4; ++k) level[c.corners[k]] = std::min(level[c.corners[k]], c.level + (c.chord && k >= 2 ? 1 : 0));
    if (!c.chord) continue;
    for (int k = 0; k < 2; ++k) rungs[c.level].insert({c.corners[k], c.corners[3 - k]});
  }
  long long nodes = 0;
  for (int l : level) nodes += static_cast<long long>(plan.y_lines[l].size());
  for (int l = 0; l < plan.levels; ++l)
    nodes += static_cast<long long>(rungs[l].size()) * static_cast<long long>(plan.y_lines[l].size() - plan.y_lines[l + 1].size());
  return nodes;
}

mesh::CellMesh refined_film_mesh(const IndentMeshOptions& o) {
  o.validate();
  const RefinedFilmPlan plan = refined_film_plan(o);
  FilmBuilder fb(o.axisymmetric ? 2 : 3, 1e-9 * o.R0);
  std::vector<std::vector<SectionQuad>> chords;  // per level, the chord's y template
  for (int l = 0; l < plan.levels && !o.axisymmetric; ++l) chords.push_back(chord_template(plan.y_lines[l], plan.y_lines[l + 1]));
  for (const SectionCell& c : plan.cells) {
    SectionQuad q;
    for (int k = 0; k < 4; ++k) q[k] = {plan.points[c.corners[k]][0], plan.points[c.corners[k]][1]};
    if (o.axisymmetric) fb.add_quad(q);
    else if (c.chord) fb.add_chord(q, chords[c.level]);
    else fb.add_swept(q, plan.y_lines[c.level]);
  }
  mesh::CellMesh& m = fb.mesh();
  // The surface: every cell face (2D edge) whose nodes all lie at z = 0, outward +z.
  const int npf = mesh::nodes_per_face(m.dim), npc = m.nodes_per_cell();
  for (int c = 0; c < m.num_cells(); ++c)
    for (int f = 0; f < mesh::faces_per_cell(m.dim); ++f) {
      const std::array<int, 4> face = mesh::outward_face(m.dim, &m.cells[c * npc], f);
      bool top = true;
      for (int k = 0; k < npf; ++k) top = top && std::abs(m.coords[face[k] * m.dim + m.dim - 1]) < 1e-9 * o.R0;
      if (top) mesh::add_contact_face(m, c, f, film_body);
    }
  set_film_conditions(m, o);
  return std::move(m);
}

}  // namespace cgc::scene
