#include "cgc/mesh/elevate.hpp"

#include <map>
#include <stdexcept>
#include <utility>

#include "cgc/mesh/faces.hpp"

namespace cgc::mesh {

namespace {

using Point = std::array<double, 2>;
using Constraints = std::array<Constraint, 3>;

Point at(const CellMesh& m, int n) { return {m.coords[2 * n], m.coords[2 * n + 1]}; }

// The components both nodes hold alike; free elsewhere.
Constraints shared(const Constraints& a, const Constraints& b) {
  Constraints out{Constraint::free, Constraint::free, Constraint::free};
  for (int c = 0; c < 3; ++c)
    if (a[c] == b[c]) out[c] = a[c];
  return out;
}

class Elevation {
public:
  explicit Elevation(const CellMesh& q1) : q1_(q1) {
    out_.dim = 2;
    out_.order = 2;
    out_.coords = q1.coords;
    out_.constraints = q1.constraints;
    out_.cell_body = q1.cell_body;
    out_.face_body = q1.face_body;
  }

  CellMesh run(const SurfaceMap& surface) {
    for (int c = 0; c < q1_.num_cells(); ++c) add_cell(c);
    for (int f = 0; f < q1_.num_faces(); ++f) add_face(f, surface);
    for (int c = 0; c < q1_.num_cells(); ++c) place_centre(c);
    return std::move(out_);
  }

private:
  int node(const Point& x, const Constraints& bc) {
    out_.coords.insert(out_.coords.end(), x.begin(), x.end());
    out_.constraints.push_back(bc);
    return out_.num_nodes() - 1;
  }

  int middle(int a, int b) {
    const auto key = std::minmax(a, b);
    const auto found = middles_.find(key);
    if (found != middles_.end()) return found->second;
    const Point xa = at(q1_, a), xb = at(q1_, b);
    const int m = node({0.5 * (xa[0] + xb[0]), 0.5 * (xa[1] + xb[1])}, shared(q1_.constraints[a], q1_.constraints[b]));
    middles_[key] = m;
    return m;
  }

  void add_cell(int c) {
    const int* corner = &q1_.cells[4 * c];
    std::array<int, 9> n{};
    for (int k = 0; k < 4; ++k) n[k] = corner[k];
    for (int k = 0; k < 4; ++k) n[4 + k] = middle(corner[k], corner[(k + 1) % 4]);
    n[8] = node({0, 0}, {Constraint::free, Constraint::free, Constraint::free});  // placed once the sides are
    Constraints bc = out_.constraints[n[4]];
    for (int k = 5; k < 8; ++k) bc = shared(bc, out_.constraints[n[k]]);
    out_.constraints[n[8]] = bc;
    out_.cells.insert(out_.cells.end(), n.begin(), n.end());
  }

  void add_face(int f, const SurfaceMap& surface) {
    const int a = q1_.contact_faces[2 * f], b = q1_.contact_faces[2 * f + 1];
    const int m = middles_.at(std::minmax(a, b));
    if (surface) {
      const Point x = surface(q1_.face_body[f], at(out_, m));
      out_.coords[2 * m] = x[0];
      out_.coords[2 * m + 1] = x[1];
    }
    out_.contact_faces.insert(out_.contact_faces.end(), {a, b, m});
  }

  // Gordon-Hall: the centre of the bilinear blend of the four sides, sum(middles)/2 - sum(corners)/4.
  void place_centre(int c) {
    const int* n = &out_.cells[9 * c];
    Point x{0, 0};
    for (int k = 0; k < 4; ++k)
      for (int d = 0; d < 2; ++d) x[d] += 0.5 * out_.coords[2 * n[4 + k] + d] - 0.25 * out_.coords[2 * n[k] + d];
    out_.coords[2 * n[8]] = x[0];
    out_.coords[2 * n[8] + 1] = x[1];
  }

  const CellMesh& q1_;
  CellMesh out_;
  std::map<std::pair<int, int>, int> middles_;
};

}  // namespace

CellMesh elevate_to_q2(const CellMesh& q1, const SurfaceMap& surface) {
  if (q1.dim != 2 || q1.order != 1)
    throw std::invalid_argument("elevate_to_q2: a 2D (axisymmetric) mesh of order 1 is required");
  return Elevation(q1).run(surface);
}

}  // namespace cgc::mesh
