#include "cgc/assembly/neighbour_exchange.hpp"

#include <algorithm>

#include "cgc/core/options.hpp"
#include "cgc/element/dilatation.hpp"
#include "cgc/mesh/faces.hpp"

namespace cgc::assembly {

namespace {

// The index of global vertex g among a surface's sorted vertices.
int slot(const std::vector<PetscInt>& sorted, PetscInt g) {
  return static_cast<int>(std::lower_bound(sorted.begin(), sorted.end(), g) - sorted.begin());
}

}  // namespace

PetscErrorCode NeighbourExchange::setup(DM dm, const DofMap& dofs, const std::vector<mesh::PlexCell>& cells,
                                        const std::vector<int>& bodies, bool with_cells) {
  IS numbering;
  const PetscInt* gnum;
  PetscInt pStart, pEnd;
  mesh::NodeNumbering nn;
  PetscFunctionBeginUser;
  dm_ = dm;
  dofs_ = &dofs;
  // Nodes are keyed by the global number of the point that carries them (a vertex; at order 2
  // also an edge or a cell), which orders the vertices as the vertex numbering does.
  PetscCall(mesh::node_numbering(dm, &nn));
  PetscCall(DMPlexGetChart(dm, &pStart, &pEnd));
  PetscCall(DMPlexCreatePointNumbering(dm, &numbering));
  PetscCall(ISGetIndices(numbering, &gnum));
  node_global_.resize(dofs.num_nodes());
  node_owned_.resize(dofs.num_nodes());
  for (PetscInt n = 0; n < dofs.num_nodes(); ++n) {
    const PetscInt g = gnum[nn.point(n) - pStart];
    node_global_[n] = g < 0 ? -(g + 1) : g;
    node_owned_[n] = g >= 0;
  }
  PetscCall(ISRestoreIndices(numbering, &gnum));
  PetscCall(ISDestroy(&numbering));
  const int dim = dofs.dim();
  for (int body : bodies) {
    if (surfaces_.count(body)) continue;
    auto s = std::make_unique<GatheredSurface>();
    s->body = body;
    Elements elements;
    PetscCall(gather_faces(cells, with_cells, s.get(), &elements));
    PetscCall(gather_owners(s.get()));
    PetscCall(s->layout.setup(PetscObjectComm((PetscObject)dm), dim * static_cast<int>(s->owned_local.size())));
    s->coords.assign(s->node_keys.size() * dim, 0.0);
    PetscCall(gather_positions(*s, nullptr));
    std::vector<int> ids(s->node_keys.size());
    for (size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<int>(i);
    PetscCall(guard(PetscObjectComm((PetscObject)dm), [&] {
      s->mesh = std::make_unique<element::NeighbourSurface>(
          dim == 2 ? element::SurfaceKind::axisymmetric : element::SurfaceKind::quad3d, s->coords, elements.faces, ids,
          dofs.order());
      if (with_cells) s->mesh->set_cells(elements.cells, elements.volumes, nodes_per_cell());
    }));
    surfaces_[body] = std::move(s);
  }
  PetscFunctionReturn(0);
}

// Every rank's contact faces of the body (and the cells under them) in surface nodes, the
// surface's nodes the sorted global keys of the nodes on them (order 2: the faces' 3 nodes, ends
// and middle, and the cells' 9).
PetscErrorCode NeighbourExchange::gather_faces(const std::vector<mesh::PlexCell>& cells, bool with_cells,
                                               GatheredSurface* s, Elements* elements) {
  std::vector<std::array<PetscInt, 4>> faces;
  std::vector<int> face_cells;
  std::vector<PetscInt> faces_mine, faces_all, cells_mine, cells_all;
  std::vector<double> volumes_mine;
  PetscFunctionBeginUser;
  MPI_Comm comm = PetscObjectComm((PetscObject)dm_);
  PetscCall(mesh::contact_faces(dm_, s->body, cells, &faces, &face_cells));
  const int npf = mesh::nodes_per_face(dofs_->dim()) + (dofs_->order() == 2 ? 1 : 0), npc = nodes_per_cell();
  for (size_t f = 0; f < faces.size(); ++f) {
    for (int k = 0; k < npf; ++k) faces_mine.push_back(node_global_[faces[f][k]]);
    if (!with_cells) continue;
    const mesh::PlexCell& cell = cells[face_cells[f]];
    for (int k = 0; k < npc; ++k) cells_mine.push_back(node_global_[cell.nodes[k]]);
    volumes_mine.push_back(reference_volume(cell));
  }
  PetscCall(allgather(comm, faces_mine, &faces_all));
  PetscCall(allgather(comm, cells_mine, &cells_all));
  PetscCall(allgather(comm, volumes_mine, &elements->volumes));
  s->node_keys = faces_all;
  s->node_keys.insert(s->node_keys.end(), cells_all.begin(), cells_all.end());
  std::sort(s->node_keys.begin(), s->node_keys.end());
  s->node_keys.erase(std::unique(s->node_keys.begin(), s->node_keys.end()), s->node_keys.end());
  auto slots = [&](const std::vector<PetscInt>& global, std::vector<int>* out) {
    out->resize(global.size());
    for (size_t i = 0; i < global.size(); ++i) (*out)[i] = slot(s->node_keys, global[i]);
  };
  slots(faces_all, &elements->faces);
  slots(cells_all, &elements->cells);
  PetscFunctionReturn(0);
}

int NeighbourExchange::nodes_per_cell() const { return dofs_->dim() == 3 ? 8 : dofs_->order() == 2 ? 9 : 4; }

// The volume of a local cell in the reference configuration (that of its bulk element).
double NeighbourExchange::reference_volume(const mesh::PlexCell& cell) const {
  const int dim = dofs_->dim();
  auto X = [&](int c, int a) { return dofs_->reference(dofs_->offset(cell.nodes[a]) + c); };
  if (dim == 2 && dofs_->order() == 2) {
    element::AxisymQ2Coords x;
    for (int a = 0; a < 9; ++a) x.col(a) << X(0, a), X(1, a);
    return element::cell_volume(x).v;
  }
  if (dim == 2) {
    element::AxisymCoords x;
    for (int a = 0; a < 4; ++a) x.col(a) << X(0, a), X(1, a);
    return element::cell_volume(x).v;
  }
  element::HexCoords x;
  for (int a = 0; a < 8; ++a) x.col(a) << X(0, a), X(1, a), X(2, a);
  return element::cell_volume(x).v;
}

// The owners of the surface nodes contribute them, once: slot, global dofs and drives.
PetscErrorCode NeighbourExchange::gather_owners(GatheredSurface* s) {
  const int dim = dofs_->dim();
  MPI_Comm comm = PetscObjectComm((PetscObject)dm_);
  std::vector<PetscInt> slots_mine, slots, dofs_mine, dofs, drive_mine, drive;
  PetscFunctionBeginUser;
  for (PetscInt v = 0; v < dofs_->num_nodes(); ++v) {
    if (!node_owned_[v] || !std::binary_search(s->node_keys.begin(), s->node_keys.end(), node_global_[v]))
      continue;
    s->owned_local.push_back(v);
    slots_mine.push_back(slot(s->node_keys, node_global_[v]));
    for (int c = 0; c < dim; ++c) {
      dofs_mine.push_back(dofs_->global(dofs_->offset(v) + c));
      drive_mine.push_back(static_cast<PetscInt>(dofs_->drive(dofs_->offset(v) + c)));
    }
  }
  PetscCall(allgather(comm, slots_mine, &slots));
  PetscCall(allgather(comm, dofs_mine, &dofs));
  PetscCall(allgather(comm, drive_mine, &drive));
  const size_t nn = s->node_keys.size();
  PetscCheck(slots.size() == nn, comm, PETSC_ERR_PLIB, "surface of body %d: %d nodes owned, %d expected", s->body,
             (int)slots.size(), (int)nn);
  s->slot_of_received.assign(slots.begin(), slots.end());
  s->dof_global.assign(nn * dim, -1);
  s->dof_drive.assign(nn * dim, 0.0);
  for (size_t i = 0; i < nn; ++i)
    for (int c = 0; c < dim; ++c) {
      s->dof_global[slots[i] * dim + c] = dofs[i * dim + c];
      s->dof_drive[slots[i] * dim + c] = static_cast<double>(drive[i * dim + c]);
    }
  PetscFunctionReturn(0);
}

// The current positions of a surface's nodes on every rank (displacement null: reference).
PetscErrorCode NeighbourExchange::gather_positions(GatheredSurface& s, const PetscScalar* displacement) {
  const int dim = dofs_->dim();
  std::vector<double> mine, all;
  PetscFunctionBeginUser;
  mine.reserve(s.owned_local.size() * dim);
  for (PetscInt v : s.owned_local)
    for (int c = 0; c < dim; ++c) {
      const PetscInt d = dofs_->offset(v) + c;
      mine.push_back(dofs_->reference(d) + (displacement ? PetscRealPart(displacement[d]) : 0.0));
    }
  PetscCall(s.layout.gather(mine.data(), &all));
  for (size_t i = 0; i < s.slot_of_received.size(); ++i)
    for (int c = 0; c < dim; ++c) s.coords[s.slot_of_received[i] * dim + c] = all[i * dim + c];
  PetscFunctionReturn(0);
}

PetscErrorCode NeighbourExchange::update(const PetscScalar* xl) {
  PetscFunctionBeginUser;
  for (auto& [body, s] : surfaces_) {
    PetscCall(gather_positions(*s, xl));
    PetscCall(guard(PetscObjectComm((PetscObject)dm_), [&] { s->mesh->update(s->coords); }));
  }
  PetscFunctionReturn(0);
}

}  // namespace cgc::assembly
