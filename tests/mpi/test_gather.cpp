// core/gather.hpp: every rank's values in rank order, on every rank.
#include <catch2/catch.hpp>
#include <petscsys.h>

#include <vector>

#include "cgc/core/gather.hpp"

TEST_CASE("gathers concatenate every rank's values in rank order") {
  PetscMPIInt rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  // Rank r sends r + 1 copies of r (rank 0 one value, so that no count is zero but the sizes differ).
  const std::vector<PetscInt> mine(rank + 1, rank);
  std::vector<PetscInt> expected;
  for (int r = 0; r < size; ++r) expected.insert(expected.end(), r + 1, r);

  std::vector<PetscInt> all;
  REQUIRE(cgc::allgather(PETSC_COMM_WORLD, mine, &all) == 0);
  CHECK(all == expected);

  // A layout set up once serves repeated gathers of the same counts.
  cgc::GatherLayout layout;
  REQUIRE(layout.setup(PETSC_COMM_WORLD, rank + 1) == 0);
  CHECK(layout.total() == static_cast<int>(expected.size()));
  for (double scale : {1.0, 2.5}) {
    std::vector<double> values(rank + 1, scale * rank), gathered;
    REQUIRE(layout.gather(values.data(), &gathered) == 0);
    REQUIRE(gathered.size() == expected.size());
    for (size_t i = 0; i < expected.size(); ++i) CHECK(gathered[i] == scale * expected[i]);
  }
}
