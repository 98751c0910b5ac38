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

// The face (edge or quad) of the serial DMPlex whose vertices are the given mesh nodes.
PetscErrorCode find_face(DM dm, PetscInt vStart, const int* nodes, int n, PetscInt* face) {
  PetscInt verts[4], nj;
  const PetscInt* join;
  PetscFunctionBeginUser;
  for (int k = 0; k < n; ++k) verts[k] = vStart + nodes[k];
  PetscCall(DMPlexGetFullJoin(dm, n, verts, &nj, &join));
  PetscCheck(nj == 1, PETSC_COMM_SELF, PETSC_ERR_PLIB, "contact face not found in the mesh");
  *face = join[0];
  PetscCall(DMPlexRestoreJoin(dm, n, verts, &nj, &join));
  PetscFunctionReturn(0);
}

PetscErrorCode label_serial(DM dm, const CellMesh& mesh) {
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
    PetscInt face = -1;
    PetscCall(find_face(dm, vStart, &mesh.contact_faces[f * mesh.nodes_per_face()], mesh.nodes_per_face(), &face));
    PetscCall(DMSetLabelValue(dm, "contact", face, mesh.face_body[f]));
  }
  for (int n = 0; n < mesh.num_nodes(); ++n)
    for (int c = 0; c < mesh.dim; ++c)
      if (mesh.constraints[n][c] != Constraint::free)
        PetscCall(DMSetLabelValue(dm, bc_names[c], vStart + n, static_cast<PetscInt>(mesh.constraints[n][c])));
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

PetscErrorCode kernel_cells(DM dm, std::vector<PlexCell>* cells) {
  PetscInt dim, cStart, cEnd, b;
  DMLabel body;
  std::vector<PetscInt> closure;
  PetscFunctionBeginUser;
  PetscCall(DMGetDimension(dm, &dim));
  PetscCall(DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd));
  PetscCall(DMGetLabel(dm, "body", &body));
  PetscCheck(body, PetscObjectComm((PetscObject)dm), PETSC_ERR_ARG_WRONG, "mesh has no 'body' label");
  const size_t npc = dim == 2 ? 4 : 8;
  cells->clear();
  for (PetscInt c = cStart; c < cEnd; ++c) {
    PetscCall(closure_vertices(dm, c, &closure));
    PetscCheck(closure.size() == npc, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "cell %d is not a %s", (int)c,
               dim == 2 ? "quadrilateral" : "hexahedron");
    PetscCall(DMLabelGetValue(body, c, &b));
    PlexCell cell{static_cast<int>(b), {}};
    for (size_t j = 0; j < npc; ++j) cell.nodes[j] = closure[closure_to_kernel(dim, j)];
    cells->push_back(cell);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode contact_faces(DM dm, int body, const std::vector<PlexCell>& cells,
                             std::vector<std::array<PetscInt, 4>>* faces, std::vector<int>* face_cells) {
  PetscInt dim, cStart, cEnd, ns;
  const PetscInt* supp;
  std::vector<PetscInt> points, closure;
  PetscFunctionBeginUser;
  PetscCall(DMGetDimension(dm, &dim));
  PetscCall(DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd));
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
    std::copy(closure.begin(), closure.begin() + nodes_per_face(dim), v.begin());
    PetscCheck(orient_outward(dim, cells[supp[0] - cStart].nodes.data(), v.data()), PETSC_COMM_SELF, PETSC_ERR_PLIB,
               "contact face %d is not a face of its cell", (int)f);
    faces->push_back(v);
    if (face_cells) face_cells->push_back(static_cast<int>(supp[0] - cStart));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode create_plex(MPI_Comm comm, const CellMesh& mesh, Partitioner partitioner, DM* dm) {
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  const bool root = rank == 0;
  std::vector<PetscInt> cells;
  if (root) {
    cells.resize(mesh.cells.size());
    const int npc = mesh.nodes_per_cell();
    for (int c = 0; c < mesh.num_cells(); ++c)
      for (int k = 0; k < npc; ++k)
        cells[c * npc + k] = mesh.cells[c * npc + closure_to_kernel(mesh.dim, k)];
  }
  PetscCall(DMPlexCreateFromCellListPetsc(comm, mesh.dim, root ? mesh.num_cells() : 0,
                                          root ? mesh.num_nodes() : 0, mesh.nodes_per_cell(),
                                          PETSC_TRUE, cells.data(), mesh.dim,
                                          root ? mesh.coords.data() : nullptr, dm));
  PetscCall(label_serial(*dm, mesh));

  PetscPartitioner part;
  PetscCall(DMPlexGetPartitioner(*dm, &part));
  switch (partitioner) {
    case Partitioner::metis: PetscCall(metis_partition(*dm, mesh, part)); break;
    case Partitioner::ptscotch: PetscCall(PetscPartitionerSetType(part, PETSCPARTITIONERPTSCOTCH)); break;
    case Partitioner::simple: PetscCall(PetscPartitionerSetType(part, PETSCPARTITIONERSIMPLE)); break;
  }
  DM dist = nullptr;
  PetscCall(DMPlexDistribute(*dm, 0, nullptr, &dist));
  if (dist) {
    PetscCall(DMDestroy(dm));
    *dm = dist;
  }
  PetscCall(DMViewFromOptions(*dm, nullptr, "-dm_view"));
  PetscFunctionReturn(0);
}

}  // namespace cgc::mesh
