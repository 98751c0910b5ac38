#pragma once
// A Q1 mesh carrying named point and cell fields: what the assembly samples at a state and the
// XDMF writer (io/fields.hpp) stores for ParaView.
#include <string>
#include <vector>

namespace cgc::mesh {

struct Field {
  std::string name;        // [A-Za-z_][A-Za-z0-9_.-]*: an HDF5 link name and XML text as it is
  int components = 1;      // 1 scalar, 2|3 vector, 6 symmetric tensor (XDMF Tensor6 order
                           // xx xy xz yy yz zz), 9 tensor (row-major), any other: XDMF Matrix
  std::vector<double> values;  // entity-major: components values per node (or cell)
};

struct FieldMesh {
  int dim = 2;                  // 2: axisymmetric (r, z) quads; 3: hexahedra
  std::vector<double> coords;   // dim values per node
  std::vector<int> cells;       // 4 (dim 2) or 8 (dim 3) node ids per cell
  std::vector<mesh::Field> point_fields;
  std::vector<mesh::Field> cell_fields;
};

}  // namespace cgc::mesh
