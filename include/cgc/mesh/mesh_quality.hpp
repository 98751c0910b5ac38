#pragma once
// The shape of a mesh's cells, for a report and the mesh tests: the largest aspect ratio (longest
// over shortest edge of a cell) and the smallest scaled Jacobian. The scaled Jacobian at a corner
// is the Jacobian of the cell's corner frame (its edges along +xi, +eta (, +zeta) from that
// corner) over the product of their lengths: 1 for a right angle, 0 for a flat corner, negative
// where the cell folds over. A Q1 cell whose corner Jacobians are all positive has a positive
// Jacobian everywhere in 2D and at its corners in 3D, where the bulk element's Gauss points look.
#include "cgc/mesh/cell_mesh.hpp"

namespace cgc::mesh {

struct MeshQuality {
  double max_aspect_ratio = 0;
  double min_scaled_jacobian = 0;
  int worst_aspect_cell = -1;    // the cells where they are reached
  int worst_jacobian_cell = -1;
};

// One cell's aspect ratio and smallest corner scaled Jacobian.
struct CellQuality {
  double aspect_ratio;
  double min_scaled_jacobian;
};
CellQuality cell_quality(const CellMesh& m, int cell);

MeshQuality mesh_quality(const CellMesh& m);

}  // namespace cgc::mesh
