#include "cgc/mesh/faces.hpp"

namespace cgc::mesh {

const std::array<int, 4>& cell_face(int dim, int f) {
  static const std::array<int, 4> quad_edges[4] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}};
  static const std::array<int, 4> hex_faces[6] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                                  {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
  return dim == 2 ? quad_edges[f] : hex_faces[f];
}

void add_contact_face(CellMesh& m, int c, int f, int body) {
  const std::array<int, 4> nodes = outward_face(m.dim, &m.cells[c * m.nodes_per_cell()], f);
  m.contact_faces.insert(m.contact_faces.end(), nodes.begin(), nodes.begin() + m.nodes_per_face());
  m.face_body.push_back(body);
}

}  // namespace cgc::mesh
