// The scene meshes as distributed DMPlexes: nothing lost or duplicated across ranks, METIS
// balances the cells, labels survive distribution, and the cells and contact faces read back
// are in kernel order, positively oriented and outward.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <vector>

#include "cgc/core/math.hpp"
#include "cgc/mesh/faces.hpp"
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

// The reference position of every local vertex.
std::vector<cgc::Vec3> vertex_positions(DM dm) {
  PetscInt dim, vStart, vEnd;
  Vec coords;
  PetscSection cs;
  const PetscScalar* X;
  DMGetDimension(dm, &dim);
  DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd);
  DMGetCoordinatesLocal(dm, &coords);
  DMGetCoordinateSection(dm, &cs);
  VecGetArrayRead(coords, &X);
  std::vector<cgc::Vec3> out(vEnd - vStart, cgc::Vec3::Zero());
  for (PetscInt v = vStart; v < vEnd; ++v) {
    PetscInt off;
    PetscSectionGetOffset(cs, v, &off);
    for (int c = 0; c < dim; ++c) out[v - vStart](c) = PetscRealPart(X[off + c]);
  }
  VecRestoreArrayRead(coords, &X);
  return out;
}

// A cell's measure in kernel order: the quad's area (shoelace), or for the box-shaped
// hexahedra of the indent scene the triple product of its edges from node 0.
double signed_measure(int dim, const std::vector<cgc::Vec3>& x, const std::array<PetscInt, 9>& n) {
  if (dim == 3) return (x[n[1]] - x[n[0]]).dot((x[n[3]] - x[n[0]]).cross(x[n[4]] - x[n[0]]));
  double a = 0;
  for (int k = 0; k < 4; ++k) a += 0.5 * (x[n[k]](0) * x[n[(k + 1) % 4]](1) - x[n[(k + 1) % 4]](0) * x[n[k]](1));
  return a;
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

TEST_CASE("cells and contact faces read back from the DMPlex: kernel order, outward faces") {
  const int dim = GENERATE(2, 3);
  cgc::mesh::CellMesh mesh;
  if (dim == 2) {
    cgc::scene::SphereMeshOptions opt;
    opt.h = 1.0;
    mesh = cgc::scene::sphere_scene_mesh(opt);
  } else {
    cgc::scene::IndentMeshOptions opt;
    opt.elements_per_R0 = 4;
    mesh = cgc::scene::indent_scene_mesh(opt);
  }
  DM dm;
  REQUIRE(cgc::mesh::create_plex(PETSC_COMM_WORLD, mesh, cgc::mesh::Partitioner::metis, &dm) == 0);
  const std::vector<cgc::Vec3> x = vertex_positions(dm);
  std::vector<cgc::mesh::PlexCell> cells;
  REQUIRE(cgc::mesh::kernel_cells(dm, &cells) == 0);
  CAPTURE(dim, cells.size());
  int inverted = 0;
  for (const auto& c : cells) inverted += !(signed_measure(dim, x, c.nodes) > 0);
  CHECK(inverted == 0);
  // Every face's normal, as the contact kernels read it, points away from the centre of the
  // cell whose face it is.
  PetscInt faces = 0, inward = 0, orphans = 0;
  for (int body = 1; body <= 2; ++body) {
    std::vector<std::array<PetscInt, 4>> found;
    REQUIRE(cgc::mesh::contact_faces(dm, body, cells, &found) == 0);
    faces += static_cast<PetscInt>(found.size());
    for (const auto& f : found) {
      const auto cell = std::find_if(cells.begin(), cells.end(),
                                     [&](const auto& c) { return cgc::mesh::find_face(dim, c.nodes.data(), f.data()) >= 0; });
      if (cell == cells.end()) {
        ++orphans;
        continue;
      }
      const int npc = dim == 2 ? 4 : 8, npf = cgc::mesh::nodes_per_face(dim);
      cgc::Vec3 cc = cgc::Vec3::Zero(), fc = cgc::Vec3::Zero();
      for (int k = 0; k < npc; ++k) cc += x[cell->nodes[k]] / npc;
      for (int k = 0; k < npf; ++k) fc += x[f[k]] / npf;
      const cgc::Vec3 normal = dim == 2 ? cgc::Vec3(x[f[1]](1) - x[f[0]](1), -(x[f[1]](0) - x[f[0]](0)), 0)
                                        : cgc::Vec3((x[f[2]] - x[f[0]]).cross(x[f[3]] - x[f[1]]));
      inward += !(normal.dot(fc - cc) > 0);
    }
  }
  CHECK(orphans == 0);
  CHECK(inward == 0);
  CHECK(global_sum(faces) == mesh.num_faces());  // a boundary face lives with its one cell
  DMDestroy(&dm);
}
