#include "cgc/assembly/field_sampler.hpp"

#include <cmath>

#include "cgc/assembly/element_matrix.hpp"
#include "cgc/assembly/log_events.hpp"
#include "cgc/core/gather.hpp"
#include "cgc/core/owned.hpp"

namespace cgc::assembly {

namespace {

// What each rank sends to rank 0, one record after another:
//   vertex   global id, reference position (dim), displacement (dim)     owned vertices
//   contact  global id, contact force (dim), area                        every local vertex with an area
//   cell     global ids of its nodes (npc), body, sigma (9), sigma_r     every local cell
// Contact records come from every rank that holds a vertex's faces, and add up on rank 0.
struct Records {
  std::vector<double> vertex, contact, cell;
};

double global_id(const PetscInt* gnum, PetscInt v) { return static_cast<double>(gnum[v] < 0 ? -(gnum[v] + 1) : gnum[v]); }

void pack_vertices(const DofMap& dofs, const PetscInt* gnum, const PetscScalar* xl, const std::vector<double>& force,
                   const std::vector<double>& area, Records* r) {
  const int dim = dofs.dim();
  for (PetscInt v = 0; v < dofs.num_vertices(); ++v) {
    const PetscInt off = dofs.offset(v);
    if (gnum[v] >= 0) {
      r->vertex.push_back(global_id(gnum, v));
      for (int c = 0; c < dim; ++c) r->vertex.push_back(dofs.reference(off + c));
      for (int c = 0; c < dim; ++c) r->vertex.push_back(PetscRealPart(xl[off + c]));
    }
    if (area[v] > 0) {
      r->contact.push_back(global_id(gnum, v));
      for (int c = 0; c < dim; ++c) r->contact.push_back(force[off + c]);
      r->contact.push_back(area[v]);
    }
  }
}

// The Cauchy stress at each cell's centre (NaN where the element is inverted), and its radial
// component from `radial_centre` at the cell's current centre.
template <int D>
void pack_cells(const Problem& p, const PetscInt* gnum, const PetscScalar* xl, const Vec3* radial_centre, Records* r) {
  constexpr int npc = D == 2 ? 4 : 8;
  for (const mesh::PlexCell& cell : p.cells()) {
    ElementDofs<D, npc> e;
    p.dofs().element<D, npc>(first<npc>(cell.nodes), xl, &e);
    Mat3 s;
    if (q1p0_centre_stress(p.spec().materials[cell.body - 1], p.spec().kinematics, e.X, e.x, &s) != element::ElementStatus::ok)
      s.setConstant(NAN);
    for (int j = 0; j < npc; ++j) r->cell.push_back(global_id(gnum, cell.nodes[j]));
    r->cell.push_back(cell.body);
    for (int i = 0; i < 9; ++i) r->cell.push_back(s(i / 3, i % 3));
    double sr = NAN;
    if (radial_centre) {
      Vec3 centre = Vec3::Zero();
      for (int j = 0; j < npc; ++j)
        for (int c = 0; c < D; ++c) centre(c) += e.x(c, j) / npc;
      const Vec3 n = (centre - *radial_centre).normalized();
      sr = n.dot(s * n);
    }
    r->cell.push_back(sr);
  }
}

// Rank 0: coordinates, displacement and contact traction per global vertex.
void unpack_points(int D, const Records& r, mesh::FieldMesh* out) {
  const int vrec = 1 + 2 * D, crec = 2 + D;
  const size_t n = r.vertex.size() / vrec;
  out->coords.assign(n * D, 0.0);
  mesh::Field disp{"displacement", D, std::vector<double>(n * D, 0.0)};
  mesh::Field traction{"contact_traction", D, std::vector<double>(n * D, 0.0)};
  std::vector<double> area(n, 0.0);
  for (size_t k = 0; k < n; ++k) {
    const size_t id = static_cast<size_t>(r.vertex[k * vrec]);
    for (int c = 0; c < D; ++c) {
      disp.values[id * D + c] = r.vertex[k * vrec + 1 + D + c];
      out->coords[id * D + c] = r.vertex[k * vrec + 1 + c] + disp.values[id * D + c];
    }
  }
  for (size_t k = 0; k < r.contact.size() / crec; ++k) {
    const size_t id = static_cast<size_t>(r.contact[k * crec]);
    for (int c = 0; c < D; ++c) traction.values[id * D + c] += r.contact[k * crec + 1 + c];
    area[id] += r.contact[k * crec + 1 + D];
  }
  // f_c is the residual term -int N t da: the traction on the body is -f_c / area.
  for (size_t id = 0; id < n; ++id)
    for (int c = 0; c < D; ++c) traction.values[id * D + c] = area[id] > 0 ? -traction.values[id * D + c] / area[id] : 0.0;
  out->point_fields = {disp, traction};
}

// Rank 0: the cells and their fields, in rank order.
void unpack_cells(int D, const Records& r, bool radial, mesh::FieldMesh* out) {
  const int npc = D == 2 ? 4 : 8, cellrec = npc + 11;
  mesh::Field stress{"cauchy_stress", 9, {}}, sz{"sigma_z", 1, {}}, body{"body", 1, {}}, sr{"sigma_r", 1, {}};
  for (size_t k = 0; k < r.cell.size() / cellrec; ++k) {
    const double* rec = &r.cell[k * cellrec];
    for (int j = 0; j < npc; ++j) out->cells.push_back(static_cast<int>(rec[j]));
    body.values.push_back(rec[npc]);
    stress.values.insert(stress.values.end(), rec + npc + 1, rec + npc + 10);
    sz.values.push_back(rec[npc + 1 + (D == 2 ? 4 : 8)]);  // (z, z): axisymmetric order (r, z, theta)
    sr.values.push_back(rec[npc + 10]);
  }
  out->cell_fields = {stress, sz, body};
  if (radial) out->cell_fields.push_back(sr);
}

// This rank's records at (x, u).
PetscErrorCode pack(Problem& p, Vec x, double u, const Vec3* radial_centre, Records* r) {
  std::vector<double> force, area;
  LocalVec local(p.dm());
  IS numbering;
  const PetscInt* gnum;
  const PetscScalar* xl;
  PetscFunctionBeginUser;
  PetscCall(p.contact_loads(x, u, &force, &area));
  PetscCall(local.get());
  PetscCall(p.local_displacement(x, u, local));
  PetscCall(DMPlexGetVertexNumbering(p.dm(), &numbering));
  PetscCall(ISGetIndices(numbering, &gnum));
  PetscCall(VecGetArrayRead(local, &xl));
  pack_vertices(p.dofs(), gnum, xl, force, area, r);
  if (p.dofs().dim() == 2) pack_cells<2>(p, gnum, xl, radial_centre, r);
  else pack_cells<3>(p, gnum, xl, radial_centre, r);
  PetscCall(VecRestoreArrayRead(local, &xl));
  PetscCall(ISRestoreIndices(numbering, &gnum));
  PetscFunctionReturn(0);
}

}  // namespace

PetscErrorCode field_mesh(Problem& problem, Vec x, double u, mesh::FieldMesh* out, const Vec3* radial_centre) {
  const LogEvents* events;
  Records mine, all;
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCall(log_events(&events));
  PetscCall(PetscLogEventBegin(events->output, 0, 0, 0, 0));
  PetscCallMPI(MPI_Comm_rank(problem.comm(), &rank));
  PetscCall(pack(problem, x, u, radial_centre, &mine));
  PetscCall(gather_to_root(problem.comm(), mine.vertex, &all.vertex));
  PetscCall(gather_to_root(problem.comm(), mine.contact, &all.contact));
  PetscCall(gather_to_root(problem.comm(), mine.cell, &all.cell));
  *out = mesh::FieldMesh();
  out->dim = problem.dofs().dim();
  if (rank == 0) {
    unpack_points(out->dim, all, out);
    unpack_cells(out->dim, all, radial_centre != nullptr, out);
  }
  PetscCall(PetscLogEventEnd(events->output, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

}  // namespace cgc::assembly
