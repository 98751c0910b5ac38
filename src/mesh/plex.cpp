#include "cgc/mesh/plex.hpp"

#include <metis.h>
#include <petscsf.h>

#include <stdexcept>
#include <vector>

#include "cgc/core/owned.hpp"
#include "cgc/mesh/faces.hpp"

namespace cgc::mesh {

namespace {

// PETSc's hexahedron lists the bottom face clockwise seen from above: swap nodes 1 and 3.
constexpr int hex_permutation[8] = {0, 3, 2, 1, 4, 5, 6, 7};

// Cell partition by METIS on the dual graph (cells sharing a face), computed where the cells are.
PetscErrorCode metis_partition(DM dm, const CellMesh& mesh, PetscPartitioner part) {
  PetscMPIInt size, rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(PetscObjectComm((PetscObject)dm), &size));
  PetscCallMPI(MPI_Comm_rank(PetscObjectComm((PetscObject)dm), &rank));
  const int nc = rank == 0 ? mesh.num_cells() : 0, npc = mesh.nodes_per_cell();
  std::vector<idx_t> epart(nc, 0);
  if (nc > 0 && size > 1) {
    idx_t ne = nc, nn = mesh.num_nodes(), ncommon = mesh.nodes_per_face(), nparts = size, objval;
    std::vector<idx_t> eptr(nc + 1), eind(mesh.cells.begin(), mesh.cells.end()), npart(nn);
    for (int c = 0; c <= nc; ++c) eptr[c] = c * npc;
    idx_t options[METIS_NOPTIONS];
    METIS_SetDefaultOptions(options);
    options[METIS_OPTION_SEED] = 1;  // the same cut every run: 1 vs 2 rank results repeat
    const int status = METIS_PartMeshDual(&ne, &nn, eptr.data(), eind.data(), nullptr, nullptr,
                                          &ncommon, &nparts, nullptr, options, &objval,
                                          epart.data(), npart.data());
    PetscCheck(status == METIS_OK, PETSC_COMM_SELF, PETSC_ERR_LIB, "METIS_PartMeshDual failed (%d)", status);
  }
  std::vector<PetscInt> sizes(size, 0), points;
  points.reserve(nc);
  for (int p = 0; p < size; ++p)
    for (int c = 0; c < nc; ++c)
      if (epart[c] == p) {
        points.push_back(c);
        ++sizes[p];
      }
  PetscCall(PetscPartitionerSetType(part, PETSCPARTITIONERSHELL));
  PetscCall(PetscPartitionerShellSetPartition(part, size, sizes.data(), points.data()));
  PetscFunctionReturn(0);
}

// The face (edge or quad) of the serial DMPlex with the given vertices (points).
PetscErrorCode find_face(DM dm, const PetscInt* verts, int n, PetscInt* face) {
  PetscInt nj;
  const PetscInt* join;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetFullJoin(dm, n, verts, &nj, &join));
  PetscCheck(nj == 1, PETSC_COMM_SELF, PETSC_ERR_PLIB, "contact face not found in the mesh");
  *face = join[0];
  PetscCall(DMPlexRestoreJoin(dm, n, verts, &nj, &join));
  PetscFunctionReturn(0);
}

PetscErrorCode label_serial(DM dm, const CellMesh& mesh, const std::vector<PetscInt>& node_point) {
  PetscInt vStart, vEnd;
  PetscFunctionBeginUser;
  PetscCall(DMCreateLabel(dm, "body"));
  PetscCall(DMCreateLabel(dm, "contact"));
  const char* bc_names[3] = {"bc_0", "bc_1", "bc_2"};
  for (int c = 0; c < mesh.dim; ++c) PetscCall(DMCreateLabel(dm, bc_names[c]));
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  if (vEnd == vStart) PetscFunctionReturn(0);  // not the rank that holds the serial mesh
  for (int c = 0; c < mesh.num_cells(); ++c) PetscCall(DMSetLabelValue(dm, "body", c, mesh.cell_body[c]));
  for (int f = 0; f < mesh.num_faces(); ++f) {
    PetscInt corners[4], face = -1;
    for (int k = 0; k < nodes_per_face(mesh.dim); ++k) corners[k] = node_point[mesh.contact_faces[f * mesh.nodes_per_face() + k]];
    PetscCall(find_face(dm, corners, nodes_per_face(mesh.dim), &face));
    PetscCall(DMSetLabelValue(dm, "contact", face, mesh.face_body[f]));
  }
  for (int n = 0; n < mesh.num_nodes(); ++n)
    for (int c = 0; c < mesh.dim; ++c)
      if (mesh.constraints[n][c] != Constraint::free)
        PetscCall(DMSetLabelValue(dm, bc_names[c], node_point[n], static_cast<PetscInt>(mesh.constraints[n][c])));
  PetscFunctionReturn(0);
}


// The corners of a mesh as the plex's vertices: vertex_of[node] (-1 for a node that is no corner)
// and their coordinates.
void corner_vertices(const CellMesh& mesh, std::vector<int>* vertex_of, std::vector<double>* coords) {
  vertex_of->assign(mesh.num_nodes(), -1);
  coords->clear();
  const int npc = mesh.nodes_per_cell(), ncorner = mesh.corners_per_cell();
  for (int c = 0; c < mesh.num_cells(); ++c)
    for (int k = 0; k < ncorner; ++k) {
      const int n = mesh.cells[c * npc + k];
      if ((*vertex_of)[n] >= 0) continue;
      (*vertex_of)[n] = static_cast<int>(coords->size()) / mesh.dim;
      coords->insert(coords->end(), &mesh.coords[n * mesh.dim], &mesh.coords[(n + 1) * mesh.dim]);
    }
}

// The serial plex point carrying each mesh node: a corner's vertex, a mid-side's edge, a centre's cell.
PetscErrorCode serial_node_points(DM dm, const CellMesh& mesh, const std::vector<int>& vertex_of,
                                  std::vector<PetscInt>* point) {
  PetscInt vStart, vEnd;
  PetscFunctionBeginUser;
  point->assign(mesh.num_nodes(), -1);
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  if (vEnd == vStart) PetscFunctionReturn(0);
  for (int n = 0; n < mesh.num_nodes(); ++n)
    if (vertex_of[n] >= 0) (*point)[n] = vStart + vertex_of[n];
  if (mesh.order != 2) PetscFunctionReturn(0);
  for (int c = 0; c < mesh.num_cells(); ++c) {
    const int* n = &mesh.cells[9 * c];
    for (int k = 0; k < 4; ++k) {
      const PetscInt ends[2] = {(*point)[n[k]], (*point)[n[(k + 1) % 4]]};
      PetscCall(find_face(dm, ends, 2, &(*point)[n[4 + k]]));
    }
    (*point)[n[8]] = c;  // DMPlexCreateFromCellList numbers the cells first
  }
  PetscFunctionReturn(0);
}

// Order 2: the nodes' reference positions as a point field of the serial plex (dim values on
// every point that carries a node).
PetscErrorCode serial_node_field(DM dm, const CellMesh& mesh, const std::vector<PetscInt>& point, PetscSection* section,
                                 std::vector<double>* values) {
  PetscInt pStart, pEnd, size;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetChart(dm, &pStart, &pEnd));
  PetscCall(PetscSectionCreate(PetscObjectComm((PetscObject)dm), section));
  PetscCall(PetscSectionSetChart(*section, pStart, pEnd));
  const bool holds_mesh = pEnd > pStart;  // (the other ranks' serial plex is empty, whatever `mesh` they pass)
  if (holds_mesh)
    for (PetscInt p : point) PetscCall(PetscSectionSetDof(*section, p, mesh.dim));
  PetscCall(PetscSectionSetUp(*section));
  PetscCall(PetscSectionGetStorageSize(*section, &size));
  values->assign(size, 0.0);
  for (int n = 0; holds_mesh && n < mesh.num_nodes(); ++n) {
    PetscInt off;
    PetscCall(PetscSectionGetOffset(*section, point[n], &off));
    for (int d = 0; d < mesh.dim; ++d) (*values)[off + d] = mesh.coords[n * mesh.dim + d];
  }
  PetscFunctionReturn(0);
}

constexpr const char* node_section_key = "cgc_node_section";
constexpr const char* node_values_key = "cgc_node_positions";

// The distributed node field composed on `dm` (a section over its chart and a sequential Vec).
PetscErrorCode compose_node_field(DM dm, PetscSection section, const double* values) {
  PetscInt size;
  Vec v;
  PetscScalar* a;
  PetscFunctionBeginUser;
  PetscCall(PetscSectionGetStorageSize(section, &size));
  PetscCall(VecCreateSeq(PETSC_COMM_SELF, size, &v));
  PetscCall(VecGetArray(v, &a));
  for (PetscInt i = 0; i < size; ++i) a[i] = values[i];
  PetscCall(VecRestoreArray(v, &a));
  PetscCall(PetscObjectCompose((PetscObject)dm, node_section_key, (PetscObject)section));
  PetscCall(PetscObjectCompose((PetscObject)dm, node_values_key, (PetscObject)v));
  PetscCall(VecDestroy(&v));
  PetscFunctionReturn(0);
}

// Order 2: moves the serial node field to the distributed plex along the migration SF.
PetscErrorCode distribute_node_field(DM serial, PetscSF migration, DM dist, PetscSection section,
                                     std::vector<double>& values) {
  OwnedSection moved;
  double* data = nullptr;
  PetscFunctionBeginUser;
  if (!dist) {
    PetscCall(compose_node_field(serial, section, values.data()));
    PetscFunctionReturn(0);
  }
  PetscCall(PetscSectionCreate(PetscObjectComm((PetscObject)dist), moved.address()));
  PetscCall(DMPlexDistributeData(serial, migration, section, MPIU_REAL, values.data(), moved, (void**)&data));
  PetscCall(compose_node_field(dist, moved, data));
  PetscCall(PetscFree(data));
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode owned_points(DM dm, std::vector<char>* owned) {
  PetscInt pStart, pEnd, nleaves;
  const PetscInt* leaves;
  PetscSF sf;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetChart(dm, &pStart, &pEnd));
  owned->assign(pEnd - pStart, 1);
  PetscCall(DMGetPointSF(dm, &sf));
  PetscCall(PetscSFGetGraph(sf, nullptr, &nleaves, &leaves, nullptr));
  for (PetscInt i = 0; i < nleaves; ++i) (*owned)[(leaves ? leaves[i] : i) - pStart] = 0;
  PetscFunctionReturn(0);
}

int closure_to_kernel(int dim, int closure_index) {
  return dim == 3 ? hex_permutation[closure_index] : closure_index;
}

PetscErrorCode stratum_points(DM dm, const char* name, PetscInt value, std::vector<PetscInt>* points) {
  OwnedIS is;
  PetscInt n;
  const PetscInt* p;
  PetscFunctionBeginUser;
  points->clear();
  PetscCall(DMGetStratumIS(dm, name, value, is.address()));
  if (!is) PetscFunctionReturn(0);
  PetscCall(ISGetLocalSize(is, &n));
  PetscCall(ISGetIndices(is, &p));
  points->assign(p, p + n);
  PetscCall(ISRestoreIndices(is, &p));
  PetscCall(is.destroy());
  PetscFunctionReturn(0);
}

PetscErrorCode closure_vertices(DM dm, PetscInt p, std::vector<PetscInt>* vertices) {
  PetscInt vStart, vEnd, n, *pts = nullptr;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  vertices->clear();
  PetscCall(DMPlexGetTransitiveClosure(dm, p, PETSC_TRUE, &n, &pts));
  for (PetscInt i = 0; i < n; ++i)
    if (pts[2 * i] >= vStart && pts[2 * i] < vEnd) vertices->push_back(pts[2 * i] - vStart);
  PetscCall(DMPlexRestoreTransitiveClosure(dm, p, PETSC_TRUE, &n, &pts));
  PetscFunctionReturn(0);
}

PetscInt NodeNumbering::node(PetscInt p) const {
  if (p >= vStart && p < vEnd) return p - vStart;
  if (order != 2) return -1;
  if (p >= eStart && p < eEnd) return vertices() + (p - eStart);
  if (p >= cStart && p < cEnd) return vertices() + (eEnd - eStart) + (p - cStart);
  return -1;
}

PetscInt NodeNumbering::point(PetscInt n) const {
  if (n < vertices()) return vStart + n;
  n -= vertices();
  return n < eEnd - eStart ? eStart + n : cStart + (n - (eEnd - eStart));
}

PetscErrorCode node_numbering(DM dm, NodeNumbering* out) {
  PetscObject composed = nullptr;
  PetscInt dim;
  PetscFunctionBeginUser;
  PetscCall(PetscObjectQuery((PetscObject)dm, node_section_key, &composed));
  PetscCall(DMGetDimension(dm, &dim));
  out->order = composed ? 2 : 1;
  PetscCall(DMPlexGetDepthStratum(dm, 0, &out->vStart, &out->vEnd));
  PetscCall(DMPlexGetDepthStratum(dm, 1, &out->eStart, &out->eEnd));
  PetscCall(DMPlexGetHeightStratum(dm, 0, &out->cStart, &out->cEnd));
  PetscFunctionReturn(0);
}

PetscErrorCode node_positions(DM dm, std::vector<double>* out) {
  NodeNumbering nn;
  PetscInt dim, off;
  PetscSection section;
  Vec values;
  const PetscScalar* a;
  PetscFunctionBeginUser;
  PetscCall(node_numbering(dm, &nn));
  PetscCall(DMGetDimension(dm, &dim));
  out->assign(static_cast<size_t>(nn.count() * dim), 0.0);
  if (nn.order == 2) {
    PetscCall(PetscObjectQuery((PetscObject)dm, node_section_key, (PetscObject*)&section));
    PetscCall(PetscObjectQuery((PetscObject)dm, node_values_key, (PetscObject*)&values));
  } else {
    PetscCall(DMGetCoordinateSection(dm, &section));
    PetscCall(DMGetCoordinatesLocal(dm, &values));
  }
  PetscCall(VecGetArrayRead(values, &a));
  for (PetscInt n = 0; n < nn.count(); ++n) {
    PetscCall(PetscSectionGetOffset(section, nn.point(n), &off));
    for (PetscInt d = 0; d < dim; ++d) (*out)[n * dim + d] = PetscRealPart(a[off + d]);
  }
  PetscCall(VecRestoreArrayRead(values, &a));
  PetscFunctionReturn(0);
}

namespace {

// Order 2: the mid-side nodes of cell c (kernel order: side k joins corners k and k + 1).
PetscErrorCode add_side_nodes(DM dm, const NodeNumbering& nn, PetscInt c, PlexCell* cell) {
  PetscInt ncone;
  const PetscInt *cone, *ends;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetConeSize(dm, c, &ncone));
  PetscCall(DMPlexGetCone(dm, c, &cone));
  for (int k = 0; k < 4; ++k) {
    const PetscInt a = cell->nodes[k], b = cell->nodes[(k + 1) % 4];
    for (PetscInt i = 0; i < ncone; ++i) {
      PetscCall(DMPlexGetCone(dm, cone[i], &ends));
      const PetscInt x = nn.node(ends[0]), y = nn.node(ends[1]);
      if ((x == a && y == b) || (x == b && y == a)) cell->nodes[4 + k] = nn.node(cone[i]);
    }
    PetscCheck(cell->nodes[4 + k] >= 0, PETSC_COMM_SELF, PETSC_ERR_PLIB, "cell %d: side %d not among its edges", (int)c, k);
  }
  cell->nodes[8] = nn.node(c);
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode kernel_cells(DM dm, std::vector<PlexCell>* cells) {
  PetscInt dim, b;
  DMLabel body;
  NodeNumbering nn;
  std::vector<PetscInt> closure;
  PetscFunctionBeginUser;
  PetscCall(DMGetDimension(dm, &dim));
  PetscCall(node_numbering(dm, &nn));
  PetscCall(DMGetLabel(dm, "body", &body));
  PetscCheck(body, PetscObjectComm((PetscObject)dm), PETSC_ERR_ARG_WRONG, "mesh has no 'body' label");
  const size_t npc = dim == 2 ? 4 : 8;
  cells->clear();
  for (PetscInt c = nn.cStart; c < nn.cEnd; ++c) {
    PetscCall(closure_vertices(dm, c, &closure));
    PetscCheck(closure.size() == npc, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "cell %d is not a %s", (int)c,
               dim == 2 ? "quadrilateral" : "hexahedron");
    PetscCall(DMLabelGetValue(body, c, &b));
    PlexCell cell{static_cast<int>(b), {}};
    cell.nodes.fill(-1);
    for (size_t j = 0; j < npc; ++j) cell.nodes[j] = closure[closure_to_kernel(dim, j)];
    if (nn.order == 2) PetscCall(add_side_nodes(dm, nn, c, &cell));
    cells->push_back(cell);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode contact_faces(DM dm, int body, const std::vector<PlexCell>& cells,
                             std::vector<std::array<PetscInt, 4>>* faces, std::vector<int>* face_cells) {
  PetscInt dim, ns;
  NodeNumbering nn;
  const PetscInt* supp;
  std::vector<PetscInt> points, closure;
  PetscFunctionBeginUser;
  PetscCall(DMGetDimension(dm, &dim));
  PetscCall(node_numbering(dm, &nn));
  PetscCall(stratum_points(dm, "contact", body, &points));
  faces->clear();
  if (face_cells) face_cells->clear();
  for (PetscInt f : points) {
    PetscCall(closure_vertices(dm, f, &closure));
    PetscCheck(closure.size() == (size_t)nodes_per_face(dim), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
               "contact face %d is not a %s", (int)f, dim == 2 ? "segment" : "quadrilateral");
    PetscCall(DMPlexGetSupportSize(dm, f, &ns));
    PetscCheck(ns == 1, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "contact face %d is not on the boundary", (int)f);
    PetscCall(DMPlexGetSupport(dm, f, &supp));
    std::array<PetscInt, 4> v{};
    v.fill(-1);
    std::copy(closure.begin(), closure.begin() + nodes_per_face(dim), v.begin());
    PetscCheck(orient_outward(dim, cells[supp[0] - nn.cStart].nodes.data(), v.data()), PETSC_COMM_SELF, PETSC_ERR_PLIB,
               "contact face %d is not a face of its cell", (int)f);
    if (nn.order == 2) v[2] = nn.node(f);
    faces->push_back(v);
    if (face_cells) face_cells->push_back(static_cast<int>(supp[0] - nn.cStart));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode create_plex(MPI_Comm comm, const CellMesh& mesh, Partitioner partitioner, DM* dm) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  const bool root = rank == 0;
  PetscCheck(mesh.order == 1 || (mesh.order == 2 && mesh.dim == 2), comm, PETSC_ERR_SUP,
             "meshes of order 2 are axisymmetric (2D) only");
  std::vector<int> vertex_of;
  std::vector<double> corner_coords;
  std::vector<PetscInt> cells;
  const int ncorner = mesh.corners_per_cell();
  if (root) {
    corner_vertices(mesh, &vertex_of, &corner_coords);
    cells.resize(static_cast<size_t>(mesh.num_cells()) * ncorner);
    for (int c = 0; c < mesh.num_cells(); ++c)
      for (int k = 0; k < ncorner; ++k)
        cells[c * ncorner + k] = vertex_of[mesh.cells[c * mesh.nodes_per_cell() + closure_to_kernel(mesh.dim, k)]];
  }
  const PetscInt nv = static_cast<PetscInt>(corner_coords.size()) / mesh.dim;
  PetscCall(DMPlexCreateFromCellListPetsc(comm, mesh.dim, root ? mesh.num_cells() : 0, nv, ncorner, PETSC_TRUE,
                                          cells.data(), mesh.dim, root ? corner_coords.data() : nullptr, dm));
  std::vector<PetscInt> node_point;
  PetscCall(serial_node_points(*dm, mesh, vertex_of, &node_point));
  PetscCall(label_serial(*dm, mesh, node_point));
  OwnedSection node_section;
  std::vector<double> node_values;
  if (mesh.order == 2) PetscCall(serial_node_field(*dm, mesh, node_point, node_section.address(), &node_values));

  PetscPartitioner part;
  PetscCall(DMPlexGetPartitioner(*dm, &part));
  switch (partitioner) {
    case Partitioner::metis: PetscCall(metis_partition(*dm, mesh, part)); break;
    case Partitioner::ptscotch: PetscCall(PetscPartitionerSetType(part, PETSCPARTITIONERPTSCOTCH)); break;
    case Partitioner::simple: PetscCall(PetscPartitionerSetType(part, PETSCPARTITIONERSIMPLE)); break;
  }
  DM dist = nullptr;
  PetscSF migration = nullptr;
  PetscCall(DMPlexDistribute(*dm, 0, mesh.order == 2 ? &migration : nullptr, &dist));
  if (mesh.order == 2) PetscCall(distribute_node_field(*dm, migration, dist, node_section, node_values));
  PetscCall(PetscSFDestroy(&migration));
  if (dist) {
    PetscCall(DMDestroy(dm));
    *dm = dist;
  }
  PetscCall(DMViewFromOptions(*dm, nullptr, "-dm_view"));
  PetscFunctionReturn(0);
}

}  // namespace cgc::mesh
