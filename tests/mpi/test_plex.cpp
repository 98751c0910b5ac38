// The sphere scene as a distributed DMPlex: nothing lost or duplicated across ranks, METIS
// balances the cells, labels survive distribution.
#include <catch2/catch.hpp>

#include <vector>

#include "cgc/mesh/plex.hpp"
#include "cgc/scene/scene_mesh.hpp"

namespace {

// Points of `label` with `value` in the height-`height` stratum that this rank owns.
PetscInt owned_in_label(DM dm, const char* label, PetscInt value, const std::vector<char>& owned) {
  IS is;
  PetscInt n = 0, count = 0;
  const PetscInt* pts;
  DMGetStratumIS(dm, label, value, &is);
  if (!is) return 0;
  ISGetLocalSize(is, &n);
  ISGetIndices(is, &pts);
  for (PetscInt i = 0; i < n; ++i) count += owned[pts[i]];
  ISRestoreIndices(is, &pts);
  ISDestroy(&is);
  return count;
}

PetscInt global_sum(PetscInt x) {
  PetscInt s = 0;
  MPI_Allreduce(&x, &s, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD);
  return s;
}

}  // namespace

TEST_CASE("sphere scene DMPlex keeps cells, faces and constraints across ranks") {
  const auto part = GENERATE(cgc::mesh::Partitioner::metis, cgc::mesh::Partitioner::ptscotch);
  cgc::scene::SphereMeshOptions opt;
  opt.h = 1.0;
  const cgc::mesh::CellMesh mesh = cgc::scene::sphere_scene_mesh(opt);  // every rank builds it; rank 0's is used
  DM dm;
  REQUIRE(cgc::mesh::create_plex(PETSC_COMM_WORLD, mesh, part, &dm) == 0);
  std::vector<char> owned;
  REQUIRE(cgc::mesh::owned_points(dm, &owned) == 0);
  PetscMPIInt size;
  MPI_Comm_size(PETSC_COMM_WORLD, &size);

  PetscInt cStart, cEnd;
  DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd);
  const PetscInt local_cells = cEnd - cStart;
  CAPTURE(size, local_cells, static_cast<int>(part));
  CHECK(global_sum(local_cells) == mesh.num_cells());
  // Both partitioners aim at balanced parts; 10% imbalance is far above what they reach here.
  if (size > 1) CHECK(local_cells < 1.1 * mesh.num_cells() / size);

  int faces_sphere = 0, faces_block = 0, fixed_r = 0, driven_z = 0;
  for (int f = 0; f < mesh.num_faces(); ++f) (mesh.face_body[f] == cgc::scene::sphere_body ? faces_sphere : faces_block)++;
  for (const auto& c : mesh.constraints) {
    fixed_r += c[0] == cgc::mesh::Constraint::fixed;
    driven_z += c[1] == cgc::mesh::Constraint::driven_minus;
  }
  CHECK(global_sum(owned_in_label(dm, "contact", cgc::scene::sphere_body, owned)) == faces_sphere);
  CHECK(global_sum(owned_in_label(dm, "contact", cgc::scene::block_body, owned)) == faces_block);
  CHECK(global_sum(owned_in_label(dm, "bc_0", static_cast<PetscInt>(cgc::mesh::Constraint::fixed), owned)) == fixed_r);
  CHECK(global_sum(owned_in_label(dm, "bc_1", static_cast<PetscInt>(cgc::mesh::Constraint::driven_minus), owned)) == driven_z);
  DMDestroy(&dm);
}
