#pragma once
// Nodal and cell fields on a Q1 mesh for ParaView: one HDF5 file holding a group per state and an
// XDMF 3 file that indexes it as a temporal collection of uniform grids. Written from one process
// (the whole mesh; HDF5's default file driver), or collectively by every process of a
// communicator from its own piece of the mesh (HDF5's MPI-IO driver): then no process holds more
// than its piece, and the files are those of the whole mesh written in rank order.
//
// File layout of PATH.h5 (state i = 0, 1, ...; group attributes "time" (double), "dim" (int)):
//   /state_i/geometry        double (nnodes, 3)    2D coordinates (r, z) padded to (r, z, 0)
//   /state_i/topology        int32  (ncells, 4|8)  node ids, quad counterclockwise / hex VTK order
//   /state_i/point/NAME      double (nnodes) for 1 component, (nnodes, ncomp) otherwise
//   /state_i/cell/NAME       double (ncells) or (ncells, ncomp)
// A 2-component field is stored with 3 components (the third 0) so ParaView can warp by it; so
// the component order of 2D fields follows the padded geometry (r, z, theta). PATH.xmf refers to
// PATH.h5 by file name only, so the pair can be moved together.
#include <mpi.h>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "cgc/mesh/field_mesh.hpp"

namespace cgc::io {

// Writes PATH.h5 and PATH.xmf (PATH = path_without_extension) for states given as
// (value, mesh); the value becomes the XDMF Time, so the values must increase strictly (ParaView
// orders and merges grids by it). Meshes may differ between states.
// Throws std::invalid_argument on inconsistent input (naming the state and the member) and
// std::runtime_error naming the file on any HDF5 or I/O failure.
void write_xdmf(const std::string& path_without_extension,
                const std::vector<std::pair<double, mesh::FieldMesh>>& states);

// Collective on comm: the same files from each process's piece of every state. The values and the
// fields' names and components are the same on every process; a piece's nodes are the global nodes
// numbered from the sum of the node counts of the lower ranks (as DMPlex numbers the vertices each
// rank owns), and its cells name global node ids. A piece may be empty (no nodes, no cells). Throws
// as the serial writer, on every process alike.
void write_xdmf(MPI_Comm comm, const std::string& path_without_extension,
                const std::vector<std::pair<double, mesh::FieldMesh>>& pieces);

// A dataset read back as doubles (integers converted), row-major, with its shape.
struct H5Array {
  std::vector<std::size_t> shape;
  std::vector<double> values;
};

// Reads `dataset` (an absolute HDF5 path such as "/state_0/cell/J") from `file`; throws
// std::runtime_error naming the file and the dataset if either cannot be read.
H5Array read_h5_dataset(const std::string& file, const std::string& dataset);

// Reads the numeric attribute `name` of the group or dataset `object` in `file`.
std::vector<double> read_h5_attribute(const std::string& file, const std::string& object,
                                      const std::string& name);

}  // namespace cgc::io
