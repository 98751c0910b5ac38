#pragma once
// Inside io, not part of the library's interface: what the whole-mesh writer (fields.cpp) and the
// collective one (fields_parallel.cpp) share -- the input checks and the writing of both files
// from each process's rows.
#include <hdf5.h>
#include <mpi.h>

#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "cgc/mesh/field_mesh.hpp"

namespace cgc::io::detail {

// Where this process's piece of one state sits in the whole: its first node and cell, and the
// totals. A whole mesh written from one process: offsets 0, totals its own counts.
struct Extent {
  hsize_t first_node = 0, nodes = 0, first_cell = 0, cells = 0;
};

std::size_t node_count(const mesh::FieldMesh& m);
std::size_t cell_count(const mesh::FieldMesh& m);

// Throws std::invalid_argument("write_xdmf: WHERE WHAT").
[[noreturn]] void invalid(const std::string& where, const std::string& what);

// Each state's value and mesh; `nodes`: the whole mesh's node count of each state (the range of
// its cells' node ids); `whole`: a mesh of at least one node and one cell (a piece may be empty).
void check_states(const std::vector<std::pair<double, mesh::FieldMesh>>& states, bool whole,
                  const std::vector<std::size_t>& nodes);

// PATH.h5 (collectively when comm is not MPI_COMM_NULL, each process its rows) and, by `root`,
// PATH.xmf; each written beside and renamed into place.
void write_files(const std::string& path_without_extension, const std::vector<std::pair<double, mesh::FieldMesh>>& states,
                 const std::vector<Extent>& extents, MPI_Comm comm, bool root);

}  // namespace cgc::io::detail
