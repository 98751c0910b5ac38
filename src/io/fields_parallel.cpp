// The collective writer: each process's piece of the mesh into the rows of the whole, with the
// checks agreed among the processes before any file is touched.
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "cgc/io/fields.hpp"
#include "fields_detail.hpp"

namespace cgc::io {

using namespace detail;

namespace {

// Each state's extent of this process's piece: offsets are the sums over the lower ranks.
std::vector<Extent> distributed_extents(MPI_Comm comm, const std::vector<std::pair<double, mesh::FieldMesh>>& pieces) {
  const std::size_t n = pieces.size();
  std::vector<unsigned long long> counts(2 * n), before(2 * n, 0), total(2 * n);
  for (std::size_t i = 0; i < n; ++i) counts[2 * i] = node_count(pieces[i].second), counts[2 * i + 1] = cell_count(pieces[i].second);
  MPI_Exscan(counts.data(), before.data(), static_cast<int>(2 * n), MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
  MPI_Allreduce(counts.data(), total.data(), static_cast<int>(2 * n), MPI_UNSIGNED_LONG_LONG, MPI_SUM, comm);
  int rank;
  MPI_Comm_rank(comm, &rank);
  if (rank == 0) std::fill(before.begin(), before.end(), 0ULL);  // (MPI_Exscan leaves rank 0's undefined)
  std::vector<Extent> e(n);
  for (std::size_t i = 0; i < n; ++i) e[i] = {before[2 * i], total[2 * i], before[2 * i + 1], total[2 * i + 1]};
  return e;
}

// Runs f on every process; if it throws on any, it throws on all (the first message of the
// lowest rank that failed), so that no process goes on into a collective call alone.
template <class Exception, class F>
void on_all_or_none(MPI_Comm comm, F&& f) {
  std::string what;
  try {
    f();
  } catch (const std::exception& e) {
    what = e.what();
    if (what.empty()) what = "write_xdmf failed";
  }
  int rank, failed_rank, size;
  MPI_Comm_rank(comm, &rank);
  MPI_Comm_size(comm, &size);
  const int mine = what.empty() ? size : rank;
  MPI_Allreduce(&mine, &failed_rank, 1, MPI_INT, MPI_MIN, comm);
  if (failed_rank == size) return;
  int length = static_cast<int>(what.size());
  MPI_Bcast(&length, 1, MPI_INT, failed_rank, comm);
  what.resize(static_cast<std::size_t>(length));
  MPI_Bcast(what.data(), length, MPI_CHAR, failed_rank, comm);
  throw Exception(what);
}

// The layout every process must share: the number of states, and per state dim and the fields'
// components (names are checked on each process alone).
std::vector<int> shared_layout(const std::vector<std::pair<double, mesh::FieldMesh>>& pieces) {
  std::vector<int> layout{static_cast<int>(pieces.size())};
  for (const auto& [value, m] : pieces) {
    layout.push_back(m.dim);
    for (const auto* fields : {&m.point_fields, &m.cell_fields}) {
      layout.push_back(static_cast<int>(fields->size()));
      for (const mesh::Field& f : *fields) layout.push_back(f.components);
    }
  }
  return layout;
}

void check_shared(MPI_Comm comm, const std::vector<std::pair<double, mesh::FieldMesh>>& pieces) {
  const std::vector<int> mine = shared_layout(pieces);
  int length = static_cast<int>(mine.size()), lo, hi;
  MPI_Allreduce(&length, &lo, 1, MPI_INT, MPI_MIN, comm);
  MPI_Allreduce(&length, &hi, 1, MPI_INT, MPI_MAX, comm);
  if (lo != hi) invalid("pieces", "must hold the same states and fields on every process");
  std::vector<int> least(mine.size()), most(mine.size());
  MPI_Allreduce(mine.data(), least.data(), length, MPI_INT, MPI_MIN, comm);
  MPI_Allreduce(mine.data(), most.data(), length, MPI_INT, MPI_MAX, comm);
  if (least != most) invalid("pieces", "must hold the same states and fields on every process");
}

}  // namespace

void write_xdmf(MPI_Comm comm, const std::string& path_without_extension,
                const std::vector<std::pair<double, mesh::FieldMesh>>& pieces) {
  int rank;
  MPI_Comm_rank(comm, &rank);
  std::vector<Extent> extents;
  on_all_or_none<std::invalid_argument>(comm, [&] {
    if (path_without_extension.empty()) invalid("path_without_extension", "must not be empty");
    for (const auto& [value, m] : pieces)
      if (m.dim != 2 && m.dim != 3) invalid("pieces", "dim must be 2 or 3, got " + std::to_string(m.dim));
  });
  on_all_or_none<std::invalid_argument>(comm, [&] { check_shared(comm, pieces); });
  extents = distributed_extents(comm, pieces);
  on_all_or_none<std::invalid_argument>(comm, [&] {
    std::vector<std::size_t> nodes;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
      if (extents[i].nodes == 0 || extents[i].cells == 0)
        invalid("states[" + std::to_string(i) + "]", "must hold at least one node and one cell over the processes");
      nodes.push_back(extents[i].nodes);
    }
    check_states(pieces, false, nodes);
  });
  // (HDF5's collective calls fail together on what all processes share: the directory, the disk.)
  on_all_or_none<std::runtime_error>(comm, [&] { write_files(path_without_extension, pieces, extents, comm, rank == 0); });
}

}  // namespace cgc::io
