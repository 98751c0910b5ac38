// The assembly at order 2 (Q2P1 rings, 3-node contact edges; mesh/elevate.hpp, plex.hpp's
// NodeNumbering): the patch test through the whole assembly (a homogeneous deformation leaves no
// residual at the interior nodes of curved, distorted cells), the Jacobian of the reduced sphere
// scene against central differences of its residual (finite and small kinematics), and 2 ranks
// against 1; the same two for the two-body sphere at order 2 (each body's 3-node faces against
// the other's curved segments).
#include <catch2/catch.hpp>

#include <cmath>
#include <memory>
#include <tuple>
#include <vector>

#include "cgc/assembly/problem.hpp"
#include "cgc/mesh/elevate.hpp"
#include "cgc/scene/sphere_scene.hpp"
#include "jacobian_fd.hpp"

namespace {

using cgc::mesh::CellMesh;

// An nx x ny block of Q2 cells on [1, 1 + nx] x [0, ny] with distorted corners and interior
// middles pushed off their chords (curved sides); nothing held.
CellMesh curved_block(int nx, int ny) {
  CellMesh q1;
  q1.dim = 2;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const bool inner = i > 0 && i < nx && j > 0 && j < ny;
      q1.coords.push_back(1 + i + (inner ? 0.2 * std::sin(3.0 * i + j) : 0.0));
      q1.coords.push_back(j + (inner ? 0.15 * std::cos(i + 2.0 * j) : 0.0));
      q1.constraints.push_back({});
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int n0 = j * (nx + 1) + i;
      q1.cells.insert(q1.cells.end(), {n0, n0 + 1, n0 + nx + 2, n0 + nx + 1});
      q1.cell_body.push_back(1);
    }
  CellMesh q2 = cgc::mesh::elevate_to_q2(q1);
  for (int n = q1.num_nodes(); n < q2.num_nodes(); ++n) {
    double& r = q2.coords[2 * n];
    double& z = q2.coords[2 * n + 1];
    const bool boundary = std::abs(r - 1) < 1e-12 || std::abs(r - 1 - nx) < 1e-12 || std::abs(z) < 1e-12 ||
                          std::abs(z - ny) < 1e-12;
    if (boundary) continue;
    r += 0.08 * std::sin(5.0 * r + 3.0 * z);
    z += 0.08 * std::cos(4.0 * r - 2.0 * z);
  }
  return q2;
}

bool on_boundary(const double* X, int nx, int ny) {
  return std::abs(X[0] - 1) < 1e-12 || std::abs(X[0] - 1 - nx) < 1e-12 || std::abs(X[1]) < 1e-12 ||
         std::abs(X[1] - ny) < 1e-12;
}

// The largest residual at interior and at boundary dofs under x = F X - X (u_r = a r, u_z = b z:
// the homogeneous deformations of a ring).
std::pair<double, double> homogeneous_residual(MPI_Comm comm, cgc::element::Kinematics kin) {
  const int nx = 3, ny = 2;
  cgc::assembly::ProblemSpec spec;
  cgc::model::NeoHookean rubber;
  rubber.nu = 0.4999;
  spec.materials = {rubber};
  spec.kinematics = kin;
  std::unique_ptr<cgc::assembly::Problem> p;
  REQUIRE(cgc::assembly::make_problem(comm, curved_block(nx, ny), cgc::mesh::Partitioner::metis, spec, &p) == 0);
  Vec x, r;
  VecDuplicate(p->template_vector(), &x);
  VecDuplicate(x, &r);
  const std::vector<double> key = p->dof_positions();
  PetscScalar* xa;
  VecGetArray(x, &xa);
  const double a = 0.03, b = -0.05;
  for (size_t i = 0; 4 * i < key.size(); ++i) xa[i] = key[4 * i + 3] == 0 ? a * key[4 * i] : b * key[4 * i + 1];
  VecRestoreArray(x, &xa);
  bool dom = false;
  REQUIRE(p->residual(x, 0.0, r, &dom) == 0);
  REQUIRE(!dom);
  const PetscScalar* ra;
  VecGetArrayRead(r, &ra);
  double local[2] = {0, 0}, all[2];
  for (size_t i = 0; 4 * i < key.size(); ++i) {
    const int k = on_boundary(&key[4 * i], nx, ny) ? 1 : 0;
    local[k] = std::max(local[k], std::abs(PetscRealPart(ra[i])));
  }
  VecRestoreArrayRead(r, &ra);
  MPI_Allreduce(local, all, 2, MPI_DOUBLE, MPI_MAX, comm);
  VecDestroy(&x);
  VecDestroy(&r);
  return {all[0], all[1]};
}

cgc::scene::SphereSceneOptions reduced_sphere(cgc::element::Kinematics kin) {
  cgc::scene::SphereSceneOptions o;
  o.rigid_flat = true;
  o.order = 2;
  o.mesh.h = 2.0;
  o.mesh.fine_extent = 0.3;
  o.mesh.growth = 1.4;
  o.quadrature = 4;
  o.kinematics = kin;
  o.mesh.R = o.R();
  o.validate();
  return o;
}

// The two-body sphere at order 2: both bodies of Q2P1 rings, each 3-node face against the other's
// curved 3-node segments along their normal field (element/contact.hpp, AxisymEdge3), with the
// current densities (J_k pointwise, J_l the neighbour cells' means).
cgc::scene::SphereSceneOptions two_q2_bodies() {
  cgc::scene::SphereSceneOptions o;
  o.order = 2;
  o.mesh.h = 2.0;
  o.mesh.fine_extent = 0.3;
  o.mesh.growth = 1.4;
  o.quadrature = 4;
  o.cutoff = 6.0;
  o.mesh.R = o.R();
  o.validate();
  return o;
}

// Moves the sphere's surface through the law's range (a few r0 over the contact zone) and
// stretches it by a few per cent, so that J_k != 1.
const cgc_test::SmoothField sphere_field{0.4, {0.09, 0, 0.05}, {0.13, 0, -0.07}};

std::pair<double, double> residual_and_load(MPI_Comm comm, const cgc::scene::SphereSceneOptions& o, double u) {
  std::unique_ptr<cgc::assembly::Problem> p;
  REQUIRE(cgc::scene::make_sphere_problem(comm, o, &p) == 0);
  return cgc_test::residual_and_load(*p, u, sphere_field);
}

}  // namespace

TEST_CASE("order 2: a homogeneous deformation of curved Q2P1 rings leaves no interior residual") {
  for (auto kin : {cgc::element::Kinematics::finite, cgc::element::Kinematics::small}) {
    const auto [interior, boundary] = homogeneous_residual(PETSC_COMM_WORLD, kin);
    CAPTURE(kin == cgc::element::Kinematics::finite ? "finite" : "small", interior, boundary);
    // Boundary nodes carry the stress's resultant (~1e2 here: nu = 0.4999 makes the pressure
    // K (J - 1) large); at interior nodes the cells' forces, each of that size, cancel to roundoff:
    // 1e-16 x the terms' spread over the Gauss points (measured: 1.5e-13 of the boundary's).
    CHECK(boundary > 1.0);
    CHECK(interior < 1e-11 * boundary);
  }
}

TEST_CASE("order 2: the reduced sphere's Jacobian is the residual's derivative") {
  for (auto kin : {cgc::element::Kinematics::finite, cgc::element::Kinematics::small}) {
    const auto o = reduced_sphere(kin);
    std::unique_ptr<cgc::assembly::Problem> p;
    REQUIRE(cgc::scene::make_sphere_problem(PETSC_COMM_WORLD, o, &p) == 0);
    const auto [err, err_u] = cgc_test::jacobian_error(PETSC_COMM_WORLD, p.get(), -0.8, sphere_field);
    CAPTURE(kin == cgc::element::Kinematics::finite ? "finite" : "small", err, err_u);
    // Central differences with h = 1e-5 (jacobian_fd.hpp): truncation and roundoff ~1e-9 of |J v|.
    CHECK(err < 1e-7);
    CHECK(err_u < 1e-7);
  }
}

TEST_CASE("order 2: 2 ranks assemble what 1 rank does") {
  PetscMPIInt rank, size;
  MPI_Comm_rank(PETSC_COMM_WORLD, &rank);
  MPI_Comm_size(PETSC_COMM_WORLD, &size);
  if (size == 1) return;  // run under mpirun -n 2: rank 0 alone is the 1-rank reference
  for (const auto& o : {reduced_sphere(cgc::element::Kinematics::finite),
                        two_q2_bodies()}) {
    double serial[2] = {0, 0};
    if (rank == 0) std::tie(serial[0], serial[1]) = residual_and_load(PETSC_COMM_SELF, o, -0.8);
    MPI_Bcast(serial, 2, MPI_DOUBLE, 0, PETSC_COMM_WORLD);
    const auto [norm, P] = residual_and_load(PETSC_COMM_WORLD, o, -0.8);
    CAPTURE(o.rigid_flat, norm, P, serial[0], serial[1]);
    // The same sums in another order (two bodies: the neighbour's surface gathered from both
    // ranks): roundoff, ~1e-15 relative.
    CHECK(norm == Approx(serial[0]).epsilon(1e-12));
    CHECK(P == Approx(serial[1]).epsilon(1e-12));
    CHECK(P != 0.0);
  }
}

TEST_CASE("order 2 with two deformable bodies: the Jacobian is the residual's derivative") {
  std::unique_ptr<cgc::assembly::Problem> p;
  REQUIRE(cgc::scene::make_sphere_problem(PETSC_COMM_WORLD, two_q2_bodies(), &p) == 0);
  // At u = -0.8 r0 the poles are 0.8 r0 apart, in the law's tensile range; the field moves
  // both surfaces by a few 0.1 r0 and stretches them (J_k, J_l != 1).
  const auto [err, err_u] = cgc_test::jacobian_error(PETSC_COMM_WORLD, p.get(), -0.8, sphere_field);
  CAPTURE(err, err_u);
  // Central differences with h = 1e-5 (jacobian_fd.hpp): truncation and roundoff ~1e-9 of |J v|
  // (measured 6.7e-9). Dropping the coupling to the neighbour's nodes leaves 3.2e-5, the
  // neighbour cells' J_l terms 4.7e-6, the face's own pointwise J_k terms 5.3e-6, the middle
  // node's normal in the curved segments' field 5.2e-6: each term checked is well above it.
  CHECK(err < 1e-7);
  CHECK(err_u < 1e-7);
}
