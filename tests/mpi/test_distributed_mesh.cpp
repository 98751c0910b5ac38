// A distributed DMPlex box mesh: the global vertex count and a global reduction over owned
// vertices must not depend on the number of ranks.
#include <catch2/catch.hpp>
#include <petscdmplex.h>
#include <petscsf.h>

#include <vector>

namespace {

// Number of vertices this rank owns (leaves of the point SF belong to other ranks).
PetscInt owned_vertices(DM dm, PetscReal* sum_x) {
  PetscInt vStart, vEnd, nleaves;
  const PetscInt* leaves;
  PetscSF sf;
  DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd);
  DMGetPointSF(dm, &sf);
  PetscSFGetGraph(sf, nullptr, &nleaves, &leaves, nullptr);
  std::vector<char> ghost(vEnd - vStart, 0);
  for (PetscInt i = 0; i < nleaves && nleaves > 0; ++i) {
    PetscInt p = leaves ? leaves[i] : i;
    if (p >= vStart && p < vEnd) ghost[p - vStart] = 1;
  }
  Vec coords;
  const PetscScalar* x;
  PetscSection cs;
  DMGetCoordinatesLocal(dm, &coords);
  DMGetCoordinateSection(dm, &cs);
  VecGetArrayRead(coords, &x);
  PetscInt n = 0;
  *sum_x = 0;
  for (PetscInt v = vStart; v < vEnd; ++v) {
    if (ghost[v - vStart]) continue;
    PetscInt off;
    PetscSectionGetOffset(cs, v, &off);
    *sum_x += PetscRealPart(x[off]);
    ++n;
  }
  VecRestoreArrayRead(coords, &x);
  return n;
}

}  // namespace

TEST_CASE("distributed box mesh keeps its global vertex count and coordinate sum") {
  PetscMPIInt size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  const PetscInt faces[3] = {4, 3, 2};
  const PetscReal lower[3] = {0, 0, 0}, upper[3] = {2, 1, 1};
  DM dm, dist = nullptr;
  REQUIRE(DMPlexCreateBoxMesh(PETSC_COMM_WORLD, 3, PETSC_FALSE, faces, lower, upper, nullptr,
                              PETSC_TRUE, &dm) == 0);
  PetscPartitioner part;
  REQUIRE(DMPlexGetPartitioner(dm, &part) == 0);
  REQUIRE(PetscPartitionerSetType(part, PETSCPARTITIONERSIMPLE) == 0);
  REQUIRE(DMPlexDistribute(dm, 0, nullptr, &dist) == 0);
  if (dist) {
    DMDestroy(&dm);
    dm = dist;
  }
  PetscInt cStart, cEnd;
  DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd);
  PetscReal sum_x;
  PetscInt nv = owned_vertices(dm, &sum_x), nv_global = 0, nc_global = 0, nc = cEnd - cStart;
  PetscReal sum_global = 0;
  MPI_Allreduce(&nv, &nv_global, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD);
  MPI_Allreduce(&nc, &nc_global, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD);
  MPI_Allreduce(&sum_x, &sum_global, 1, MPIU_REAL, MPI_SUM, PETSC_COMM_WORLD);
  CAPTURE(size, nv, nc);
  // A 4x3x2 hex box has 5*4*3 vertices and 24 cells, however it is cut.
  CHECK(nv_global == 60);
  CHECK(nc_global == 24);
  // x takes the values 0, 0.5, ..., 2 on 12 vertices each: sum 12 * 5 = 60 (exact in binary).
  CHECK(sum_global == Approx(60.0).margin(1e-12));
  // On 2 ranks each rank holds a real part of the mesh, otherwise nothing was distributed.
  if (size > 1) CHECK(nc < 24);
  DMDestroy(&dm);
}
