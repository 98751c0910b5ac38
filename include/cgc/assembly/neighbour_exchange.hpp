#pragma once
// The contact surfaces of deformable neighbour bodies, known whole on every rank: a contact face
// integrates its traction against the neighbour's current surface (E4), whose closest element
// may be on any rank. The faces, their node numbering and dof indices are gathered once; at
// every evaluation the owners of the surface nodes send their current positions to all ranks
// and each rank rebuilds its search structure. With the current densities (MODEL.md §1) the
// surface also carries the cell under each face, whose mean dilatation J_l the traction divides
// by: those cells' other nodes are then gathered too, as nodes of the surface. At order 2 (the
// axisymmetric Q2P1 mesh) the nodes include the edges' middles and the cells' centres, and the
// surface is of curved 3-node segments (element/surface.hpp).
#include <petscdmplex.h>

#include <map>
#include <memory>
#include <vector>

#include "cgc/assembly/dof_map.hpp"
#include "cgc/core/gather.hpp"
#include "cgc/element/surface.hpp"
#include "cgc/mesh/plex.hpp"

namespace cgc::assembly {

struct GatheredSurface {
  int body = 0;
  // surface node -> global key of its node, the global number of the DMPlex point carrying it
  // (sorted): the faces' nodes and, with cells, the nodes of the cells under them
  std::vector<PetscInt> node_keys;
  std::vector<PetscInt> dof_global;  // surface node dof -> global dof index, -1 if constrained
  std::vector<double> dof_drive;     // surface node dof -> d(value)/du
  std::unique_ptr<element::NeighbourSurface> mesh;

  // Who sends which node positions, fixed at setup.
  std::vector<PetscInt> owned_local;  // the local nodes this rank contributes ...
  std::vector<int> slot_of_received;  // ... and the surface node of each gathered one, in order
  GatherLayout layout;                // of the coordinates (dim doubles per node)
  std::vector<double> coords;         // current positions, dim per surface node
};

class NeighbourExchange {
public:
  // Collective. Gathers the contact faces of each of `bodies` (the same list on every rank),
  // with the cells under them if `with_cells` (the neighbours' current densities).
  PetscErrorCode setup(DM dm, const DofMap& dofs, const std::vector<mesh::PlexCell>& cells,
                       const std::vector<int>& bodies, bool with_cells);
  // Collective. Moves every surface to the local displacement `xl` (a local vector's array).
  PetscErrorCode update(const PetscScalar* xl);
  const GatheredSurface& surface(int body) const { return *surfaces_.at(body); }

private:
  // A surface's elements in surface node indices: the faces and, with cells, the cells under
  // them (kernel order) with their reference volumes.
  struct Elements {
    std::vector<int> faces, cells;
    std::vector<double> volumes;
  };
  PetscErrorCode gather_faces(const std::vector<mesh::PlexCell>& cells, bool with_cells, GatheredSurface* s,
                              Elements* elements);
  double reference_volume(const mesh::PlexCell& cell) const;
  int nodes_per_cell() const;  // of the cells under the faces: 4, 9 (order 2) or 8
  PetscErrorCode gather_owners(GatheredSurface* s);
  PetscErrorCode gather_positions(GatheredSurface& s, const PetscScalar* displacement);

  DM dm_ = nullptr;  // borrowed from the Problem, as is dofs_
  const DofMap* dofs_ = nullptr;
  std::vector<PetscInt> node_global_;  // local node -> global key (its point's global number)
  std::vector<char> node_owned_;       // local node -> owned by this rank
  std::map<int, std::unique_ptr<GatheredSurface>> surfaces_;  // by body id
};

}  // namespace cgc::assembly
