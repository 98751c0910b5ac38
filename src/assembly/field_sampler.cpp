#include "cgc/assembly/field_sampler.hpp"

#include <cmath>

#include "cgc/assembly/element_matrix.hpp"
#include "cgc/assembly/log_events.hpp"
#include "cgc/core/owned.hpp"

namespace cgc::assembly {

namespace {

double global_id(const PetscInt* gnum, PetscInt v) { return static_cast<double>(gnum[v] < 0 ? -(gnum[v] + 1) : gnum[v]); }

// This rank's owned vertices in local order, which is the order of the global numbering: DMPlex
// numbers each rank's owned vertices consecutively, rank after rank (check_numbering).
void owned_points(const DofMap& dofs, const PetscInt* gnum, const PetscScalar* xl, mesh::FieldMesh* out,
                  mesh::Field* disp) {
  const int dim = dofs.dim();
  for (PetscInt v = 0; v < dofs.num_vertices(); ++v) {
    if (gnum[v] < 0) continue;
    const PetscInt off = dofs.offset(v);
    for (int c = 0; c < dim; ++c) {
      const double d = PetscRealPart(xl[off + c]);
      disp->values.push_back(d);
      out->coords.push_back(dofs.reference(off + c) + d);
    }
  }
}

// The owned vertices' global ids must start at the sum of the lower ranks' counts and follow
// each other: the writer places this rank's nodes by that sum.
PetscErrorCode check_numbering(MPI_Comm comm, const PetscInt* gnum, PetscInt nvertices, PetscInt owned) {
  PetscInt before = 0;
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Exscan(&owned, &before, 1, MPIU_INT, MPI_SUM, comm));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscInt expected = rank == 0 ? 0 : before;  // (MPI_Exscan leaves rank 0's undefined)
  for (PetscInt v = 0; v < nvertices; ++v) {
    if (gnum[v] < 0) continue;
    PetscCheck(gnum[v] == expected, PETSC_COMM_SELF, PETSC_ERR_PLIB,
               "field_mesh: owned vertex %" PetscInt_FMT " numbered %" PetscInt_FMT ", expected %" PetscInt_FMT, v,
               gnum[v], expected);
    ++expected;
  }
  PetscFunctionReturn(0);
}

// The traction on the body at each owned vertex, -f_c / area (f_c is the residual term
// -int N t da): the loads and areas of every rank holding one of the vertex's faces added up on
// the vertex's owner, in a vector laid out as the owned vertices are numbered.
PetscErrorCode contact_traction(MPI_Comm comm, const DofMap& dofs, const PetscInt* gnum, PetscInt owned,
                                const std::vector<double>& force, const std::vector<double>& area, mesh::Field* out) {
  const int dim = dofs.dim(), rec = dim + 1;
  Vec sums;
  const PetscScalar* s;
  PetscFunctionBeginUser;
  PetscCall(VecCreateMPI(comm, owned * rec, PETSC_DETERMINE, &sums));
  for (PetscInt v = 0; v < dofs.num_vertices(); ++v) {
    if (!(area[v] > 0)) continue;
    const PetscInt first = static_cast<PetscInt>(global_id(gnum, v)) * rec, off = dofs.offset(v);
    for (int c = 0; c < dim; ++c) PetscCall(VecSetValue(sums, first + c, force[off + c], ADD_VALUES));
    PetscCall(VecSetValue(sums, first + dim, area[v], ADD_VALUES));
  }
  PetscCall(VecAssemblyBegin(sums));
  PetscCall(VecAssemblyEnd(sums));
  PetscCall(VecGetArrayRead(sums, &s));
  out->values.assign(static_cast<size_t>(owned * dim), 0.0);
  for (PetscInt k = 0; k < owned; ++k) {
    const double a = PetscRealPart(s[k * rec + dim]);
    for (int c = 0; c < dim; ++c) out->values[k * dim + c] = a > 0 ? -PetscRealPart(s[k * rec + c]) / a : 0.0;
  }
  PetscCall(VecRestoreArrayRead(sums, &s));
  PetscCall(VecDestroy(&sums));
  PetscFunctionReturn(0);
}

// The Cauchy stress at each local cell's centre (NaN where the element is inverted), and its
// radial component from `radial_centre` at the cell's current centre; nodes by global id. A Q2
// cell is written as the quadrilateral of its corners (the output samples the vertices).
template <class K>
void local_cells(const Problem& p, const PetscInt* gnum, const PetscScalar* xl, const Vec3* radial_centre,
                 mesh::FieldMesh* out) {
  constexpr int D = K::dim, npc = K::cell_nodes, corners = D == 2 ? 4 : 8;
  mesh::Field stress{"cauchy_stress", 9, {}}, sz{"sigma_z", 1, {}}, body{"body", 1, {}}, sr{"sigma_r", 1, {}};
  for (const mesh::PlexCell& cell : p.cells()) {
    ElementDofs<D, npc> e;
    p.dofs().element<D, npc>(first<npc>(cell.nodes), xl, &e);
    Mat3 s;
    if (centre_stress(p.spec().materials[cell.body - 1], p.spec().kinematics, e.X, e.x, &s) != element::ElementStatus::ok)
      s.setConstant(NAN);
    for (int j = 0; j < corners; ++j) out->cells.push_back(static_cast<int>(global_id(gnum, cell.nodes[j])));
    body.values.push_back(cell.body);
    for (int i = 0; i < 9; ++i) stress.values.push_back(s(i / 3, i % 3));
    sz.values.push_back(D == 2 ? s(1, 1) : s(2, 2));  // (z, z): axisymmetric order (r, z, theta)
    if (radial_centre) {
      Vec3 centre = Vec3::Zero();
      for (int j = 0; j < corners; ++j)
        for (int c = 0; c < D; ++c) centre(c) += e.x(c, j) / corners;
      const Vec3 n = (centre - *radial_centre).normalized();
      sr.values.push_back(n.dot(s * n));
    }
  }
  out->cell_fields = {stress, sz, body};
  if (radial_centre) out->cell_fields.push_back(sr);
}

// This rank's piece at (x, u).
PetscErrorCode piece(Problem& p, Vec x, double u, const Vec3* radial_centre, mesh::FieldMesh* out) {
  std::vector<double> force, area;
  LocalVec local(p.dm());
  IS numbering;
  const PetscInt* gnum;
  const PetscScalar* xl;
  const int D = p.dofs().dim();
  mesh::Field disp{"displacement", D, {}}, traction{"contact_traction", D, {}};
  PetscFunctionBeginUser;
  PetscCall(p.contact_loads(x, u, &force, &area));
  PetscCall(local.get());
  PetscCall(p.local_displacement(x, u, local));
  PetscCall(DMPlexGetVertexNumbering(p.dm(), &numbering));
  PetscCall(ISGetIndices(numbering, &gnum));
  PetscCall(VecGetArrayRead(local, &xl));
  owned_points(p.dofs(), gnum, xl, out, &disp);
  const PetscInt owned = static_cast<PetscInt>(disp.values.size()) / D;
  PetscCall(check_numbering(p.comm(), gnum, p.dofs().num_vertices(), owned));
  PetscCall(contact_traction(p.comm(), p.dofs(), gnum, owned, force, area, &traction));
  out->point_fields = {disp, traction};
  if (p.dofs().order() == 2) local_cells<Q2Kernels>(p, gnum, xl, radial_centre, out);
  else if (D == 2) local_cells<KernelsOf<2>>(p, gnum, xl, radial_centre, out);
  else local_cells<KernelsOf<3>>(p, gnum, xl, radial_centre, out);
  PetscCall(VecRestoreArrayRead(local, &xl));
  PetscCall(ISRestoreIndices(numbering, &gnum));
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode field_mesh(Problem& problem, Vec x, double u, mesh::FieldMesh* out, const Vec3* radial_centre) {
  const LogEvents* events;
  PetscFunctionBeginUser;
  PetscCall(log_events(&events));
  PetscCall(PetscLogEventBegin(events->output, 0, 0, 0, 0));
  *out = mesh::FieldMesh();
  out->dim = problem.dofs().dim();
  PetscCall(piece(problem, x, u, radial_centre, out));
  PetscCall(PetscLogEventEnd(events->output, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

}  // namespace cgc::assembly
