#pragma once
// Variable-size gathers of every rank's values on every rank, concatenated in rank order: the
// exchange of counts and the displacements of MPI_Allgatherv written once. A GatherLayout set up
// once serves repeated gathers whose counts do not change (a neighbour surface's nodes at every
// evaluation); allgather sets one up per call.
#include <petscsys.h>

#include <type_traits>
#include <vector>

namespace cgc {

template <class T>
MPI_Datatype mpi_type() {
  if constexpr (std::is_same_v<T, double>) return MPI_DOUBLE;
  else if constexpr (std::is_same_v<T, PetscInt>) return MPIU_INT;
  else if constexpr (std::is_same_v<T, int>) return MPI_INT;
  else static_assert(std::is_same_v<T, double>, "mpi_type: double, PetscInt or int");
}

class GatherLayout {
public:
  // Collective: this rank sends `count` values.
  PetscErrorCode setup(MPI_Comm comm, int count) {
    PetscMPIInt size;
    PetscFunctionBeginUser;
    comm_ = comm;
    count_ = count;
    PetscCallMPI(MPI_Comm_size(comm, &size));
    counts_.assign(size, 0);
    displs_.assign(size, 0);
    PetscCallMPI(MPI_Allgather(&count, 1, MPI_INT, counts_.data(), 1, MPI_INT, comm));
    for (int r = 1; r < size; ++r) displs_[r] = displs_[r - 1] + counts_[r - 1];
    total_ = displs_.back() + counts_.back();
    PetscFunctionReturn(0);
  }

  // Values received on this rank.
  int total() const { return total_; }

  // Collective: `mine` holds the count given to setup; *all is resized to total().
  template <class T>
  PetscErrorCode gather(const T* mine, std::vector<T>* all) const {
    PetscFunctionBeginUser;
    all->resize(total_);
    const MPI_Datatype type = mpi_type<T>();
    PetscCallMPI(MPI_Allgatherv(mine, count_, type, all->data(), counts_.data(), displs_.data(), type, comm_));
    PetscFunctionReturn(0);
  }

private:
  MPI_Comm comm_ = MPI_COMM_NULL;
  int count_ = 0, total_ = 0;
  std::vector<int> counts_, displs_;
};

// Every rank's `mine`, in rank order, on every rank.
template <class T>
PetscErrorCode allgather(MPI_Comm comm, const std::vector<T>& mine, std::vector<T>* all) {
  GatherLayout layout;
  PetscFunctionBeginUser;
  PetscCall(layout.setup(comm, static_cast<int>(mine.size())));
  PetscCall(layout.gather(mine.data(), all));
  PetscFunctionReturn(0);
}

}  // namespace cgc
