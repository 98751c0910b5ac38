#include "cgc/assembly/problem.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "cgc/core/options.hpp"
#include "cgc/mesh/plex.hpp"
#include "cgc/element/surface.hpp"

namespace cgc::assembly {

struct Problem::Cell {
  int body;
  std::array<PetscInt, 8> nodes;  // local vertex indices in kernel order
};

struct Problem::Face {
  int body;
  std::array<PetscInt, 4> nodes;  // local vertex indices, outward-oriented
  const ContactSpec* contact;
};

// A deformable neighbour surface, gathered on every rank.
struct Problem::Surface {
  int body = 0;
  std::vector<PetscInt> vertex_global;  // surface node -> global vertex number (sorted)
  std::vector<PetscInt> dof_global;     // surface node dof -> global dof index, -1 if constrained
  std::vector<double> dof_drive;        // surface node dof -> d(value)/du
  std::vector<PetscInt> owned_local;    // local vertices this rank contributes ...
  std::vector<int> slot_of_rank_data;   // ... and the surface nodes of all contributions, in order
  std::vector<int> counts, displs;      // Allgatherv layout of the coordinates (doubles)
  std::vector<double> coords;
  std::unique_ptr<element::NeighbourSurface> mesh;
};

namespace {

template <int D>
struct FaceOf;
template <>
struct FaceOf<2> {
  using type = element::AxisymEdge;
};
template <>
struct FaceOf<3> {
  using type = element::QuadFace;
};

// Collects contact pressures of one face's quadrature points.
class SampleSink : public element::PointSink {
public:
  SampleSink(int dim, std::vector<PressureSample>* out) : dim_(dim), out_(out) {}
  void add(const element::ContactPoint& p) override {
    const double radius = dim_ == 2 ? p.x(0) : std::hypot(p.x(0), p.x(1));
    out_->push_back({radius, p.traction});
  }

private:
  int dim_;
  std::vector<PressureSample>* out_;
};

PetscErrorCode gather_samples(MPI_Comm comm, const std::vector<PressureSample>& mine,
                              std::vector<PressureSample>* all) {
  PetscMPIInt size;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  const int n = 2 * static_cast<int>(mine.size());
  std::vector<int> counts(size), displs(size, 0);
  PetscCallMPI(MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm));
  for (int r = 1; r < size; ++r) displs[r] = displs[r - 1] + counts[r - 1];
  std::vector<double> send(n), recv(displs.back() + counts.back());
  for (size_t i = 0; i < mine.size(); ++i) send[2 * i] = mine[i].radius, send[2 * i + 1] = mine[i].traction;
  PetscCallMPI(MPI_Allgatherv(send.data(), n, MPI_DOUBLE, recv.data(), counts.data(), displs.data(), MPI_DOUBLE, comm));
  all->resize(recv.size() / 2);
  for (size_t i = 0; i < all->size(); ++i) (*all)[i] = {recv[2 * i], recv[2 * i + 1]};
  std::sort(all->begin(), all->end(), [](const auto& a, const auto& b) { return a.radius < b.radius; });
  PetscFunctionReturn(0);
}

// The radius where the traction first turns from repulsive to attractive, going outward.
double contact_radius(const std::vector<PressureSample>& s) {
  for (size_t i = 0; i + 1 < s.size(); ++i)
    if (s[i].traction > 0 && s[i + 1].traction <= 0)
      return s[i].radius + s[i].traction * (s[i + 1].radius - s[i].radius) / (s[i].traction - s[i + 1].traction);
  return 0.0;
}

template <int N>
using RowMajor = Eigen::Matrix<double, N, N, Eigen::RowMajor>;

}  // namespace

Problem::Problem(DM dm, ProblemSpec spec) : dm_(dm), spec_(std::move(spec)) {
  PetscObjectReference((PetscObject)dm_);
}

Problem::~Problem() {
  VecDestroy(&x_template_);
  VecDestroy(&x_local_);
  VecDestroy(&r_local_);
  DMDestroy(&dm_);
}

MPI_Comm Problem::comm() const { return PetscObjectComm((PetscObject)dm_); }

PetscInt Problem::global_dofs() const {
  PetscInt n = 0;
  VecGetSize(x_template_, &n);
  return n;
}

std::vector<double> Problem::dof_positions() const {
  PetscInt lo, hi;
  VecGetOwnershipRange(x_template_, &lo, &hi);
  std::vector<double> out(4 * (hi - lo), 0.0);
  for (PetscInt off : node_offset_)
    for (int c = 0; c < dim_; ++c) {
      const PetscInt g = dof_global_[off + c];
      if (g < lo || g >= hi) continue;  // constrained, or owned by another rank
      double* key = &out[4 * (g - lo)];
      for (int k = 0; k < dim_; ++k) key[k] = reference_[off + k];
      key[3] = c;
    }
  return out;
}

PetscErrorCode Problem::setup() {
  PetscFunctionBeginUser;
  PetscCall(DMGetDimension(dm_, &dim_));
  spec_.law.validate();
  for (const auto& m : spec_.materials) m.validate();
  PetscCall(build_section());
  PetscCall(build_dof_tables());
  PetscCall(build_cells());
  PetscCall(build_faces());
  PetscCall(build_surfaces());
  PetscFunctionReturn(0);
}

// dim displacement dofs per vertex; Dirichlet components (labels bc_c) become constraints.
PetscErrorCode Problem::build_section() {
  PetscSection s;
  PetscInt pStart, pEnd, vStart, vEnd;
  DMLabel bc[3] = {nullptr, nullptr, nullptr};
  PetscFunctionBeginUser;
  const char* names[3] = {"bc_0", "bc_1", "bc_2"};
  for (int c = 0; c < dim_; ++c) PetscCall(DMGetLabel(dm_, names[c], &bc[c]));
  PetscCall(DMPlexGetChart(dm_, &pStart, &pEnd));
  PetscCall(DMPlexGetDepthStratum(dm_, 0, &vStart, &vEnd));
  PetscCall(PetscSectionCreate(comm(), &s));
  PetscCall(PetscSectionSetChart(s, pStart, pEnd));
  auto constrained = [&](PetscInt v, int c, PetscInt* value) {
    *value = -1;
    if (bc[c]) DMLabelGetValue(bc[c], v, value);
    return *value > 0;
  };
  for (PetscInt v = vStart; v < vEnd; ++v) {
    PetscInt ncons = 0, value;
    for (int c = 0; c < dim_; ++c) ncons += constrained(v, c, &value);
    PetscCall(PetscSectionSetDof(s, v, dim_));
    PetscCall(PetscSectionSetConstraintDof(s, v, ncons));
  }
  PetscCall(PetscSectionSetUp(s));
  for (PetscInt v = vStart; v < vEnd; ++v) {
    PetscInt idx[3], n = 0, value;
    for (int c = 0; c < dim_; ++c)
      if (constrained(v, c, &value)) idx[n++] = c;
    if (n) PetscCall(PetscSectionSetConstraintIndices(s, v, idx));
  }
  PetscCall(DMSetLocalSection(dm_, s));
  PetscCall(PetscSectionDestroy(&s));
  PetscCall(DMCreateGlobalVector(dm_, &x_template_));
  PetscCall(DMCreateLocalVector(dm_, &x_local_));
  PetscCall(VecDuplicate(x_local_, &r_local_));
  PetscFunctionReturn(0);
}

// Per local dof: global index (or -1), the derivative of its prescribed value in u, and the
// reference coordinate.
PetscErrorCode Problem::build_dof_tables() {
  PetscSection ls, gs;
  PetscInt vStart, vEnd, nloc;
  DMLabel bc[3] = {nullptr, nullptr, nullptr};
  PetscFunctionBeginUser;
  const char* names[3] = {"bc_0", "bc_1", "bc_2"};
  for (int c = 0; c < dim_; ++c) PetscCall(DMGetLabel(dm_, names[c], &bc[c]));
  PetscCall(DMGetLocalSection(dm_, &ls));
  PetscCall(DMGetGlobalSection(dm_, &gs));
  PetscCall(DMPlexGetDepthStratum(dm_, 0, &vStart, &vEnd));
  PetscCall(VecGetLocalSize(x_local_, &nloc));
  node_offset_.assign(vEnd - vStart, -1);
  dof_global_.assign(nloc, -1);
  dof_drive_.assign(nloc, 0.0);
  reference_.assign(nloc, 0.0);
  Vec coords;
  PetscSection cs;
  const PetscScalar* X;
  PetscCall(DMGetCoordinatesLocal(dm_, &coords));
  PetscCall(DMGetCoordinateSection(dm_, &cs));
  PetscCall(VecGetArrayRead(coords, &X));
  for (PetscInt v = vStart; v < vEnd; ++v) {
    PetscInt off, goff, coff;
    PetscCall(PetscSectionGetOffset(ls, v, &off));
    PetscCall(PetscSectionGetOffset(gs, v, &goff));
    PetscCall(PetscSectionGetOffset(cs, v, &coff));
    if (goff < 0) goff = -(goff + 1);
    node_offset_[v - vStart] = off;
    PetscInt next = goff;
    for (int c = 0; c < dim_; ++c) {
      PetscInt value = -1;
      if (bc[c]) PetscCall(DMLabelGetValue(bc[c], v, &value));
      reference_[off + c] = PetscRealPart(X[coff + c]);
      if (value <= 0) {
        dof_global_[off + c] = next++;
        continue;
      }
      const auto kind = static_cast<mesh::Constraint>(value);
      dof_drive_[off + c] = kind == mesh::Constraint::driven_plus ? 1.0 : kind == mesh::Constraint::driven_minus ? -1.0 : 0.0;
      driven_dofs_.push_back(off + c);
    }
  }
  PetscCall(VecRestoreArrayRead(coords, &X));
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::build_cells() {
  PetscInt cStart, cEnd, vStart, vEnd;
  DMLabel body;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetHeightStratum(dm_, 0, &cStart, &cEnd));
  PetscCall(DMPlexGetDepthStratum(dm_, 0, &vStart, &vEnd));
  PetscCall(DMGetLabel(dm_, "body", &body));
  PetscCheck(body, comm(), PETSC_ERR_ARG_WRONG, "mesh has no 'body' label");
  const int npc = dim_ == 2 ? 4 : 8;
  for (PetscInt c = cStart; c < cEnd; ++c) {
    PetscInt n, *pts = nullptr, b;
    std::array<PetscInt, 8> closure{};
    int k = 0;
    PetscCall(DMPlexGetTransitiveClosure(dm_, c, PETSC_TRUE, &n, &pts));
    for (PetscInt i = 0; i < n; ++i)
      if (pts[2 * i] >= vStart && pts[2 * i] < vEnd && k < npc) closure[k++] = pts[2 * i] - vStart;
    PetscCall(DMPlexRestoreTransitiveClosure(dm_, c, PETSC_TRUE, &n, &pts));
    PetscCheck(k == npc, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "cell %d is not a %s", (int)c, dim_ == 2 ? "quadrilateral" : "hexahedron");
    PetscCall(DMLabelGetValue(body, c, &b));
    PetscCheck(b >= 1 && b <= (PetscInt)spec_.materials.size(), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
               "cell %d has body %d without a material", (int)c, (int)b);
    Cell cell{static_cast<int>(b), {}};
    for (int j = 0; j < npc; ++j) cell.nodes[j] = closure[mesh::closure_to_kernel(dim_, j)];
    cells_.push_back(cell);
  }
  PetscFunctionReturn(0);
}

namespace {
// Outward orientation of a face from the side of its cell: the body lies on the left of a 2D
// edge (normal (t_z, -t_r)); a 3D quad's a_xi x a_eta points out.
template <class Ref>
void orient(int dim, std::array<PetscInt, 4>& v, const Ref& ref, const Vec3& cell_centre) {
  Vec3 p[4], centre = Vec3::Zero();
  const int n = dim == 2 ? 2 : 4;
  for (int k = 0; k < n; ++k) {
    p[k] = ref(v[k]);
    centre += p[k] / n;
  }
  Vec3 normal;
  if (dim == 2) normal = Vec3(p[1](1) - p[0](1), -(p[1](0) - p[0](0)), 0);
  else normal = (p[2] - p[0]).cross(p[3] - p[1]);
  if (normal.dot(centre - cell_centre) >= 0) return;
  if (dim == 2) std::swap(v[0], v[1]);
  else std::swap(v[1], v[3]);
}
}  // namespace

// The oriented local vertices of every face labelled contact = body.
static PetscErrorCode contact_faces_of(DM dm, int dim, int body, const std::vector<PetscInt>& node_offset,
                                       const std::vector<double>& reference,
                                       std::vector<std::array<PetscInt, 4>>* out) {
  IS is;
  PetscInt n = 0, vStart, vEnd;
  const PetscInt* faces;
  PetscFunctionBeginUser;
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  PetscCall(DMGetStratumIS(dm, "contact", body, &is));
  if (!is) PetscFunctionReturn(0);
  PetscCall(ISGetLocalSize(is, &n));
  PetscCall(ISGetIndices(is, &faces));
  auto ref = [&](PetscInt v) {
    Vec3 x = Vec3::Zero();
    for (int c = 0; c < dim; ++c) x(c) = reference[node_offset[v] + c];
    return x;
  };
  for (PetscInt i = 0; i < n; ++i) {
    PetscInt np, *pts = nullptr, ns;
    const PetscInt* supp;
    std::array<PetscInt, 4> v{};
    int k = 0;
    PetscCall(DMPlexGetTransitiveClosure(dm, faces[i], PETSC_TRUE, &np, &pts));
    for (PetscInt j = 0; j < np; ++j)
      if (pts[2 * j] >= vStart && pts[2 * j] < vEnd && k < 4) v[k++] = pts[2 * j] - vStart;
    PetscCall(DMPlexRestoreTransitiveClosure(dm, faces[i], PETSC_TRUE, &np, &pts));
    PetscCall(DMPlexGetSupportSize(dm, faces[i], &ns));
    PetscCheck(ns == 1, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "contact face %d is not on the boundary", (int)faces[i]);
    PetscCall(DMPlexGetSupport(dm, faces[i], &supp));
    Vec3 centre = Vec3::Zero();
    int nc = 0;
    PetscCall(DMPlexGetTransitiveClosure(dm, supp[0], PETSC_TRUE, &np, &pts));
    for (PetscInt j = 0; j < np; ++j)
      if (pts[2 * j] >= vStart && pts[2 * j] < vEnd) centre += ref(pts[2 * j] - vStart), ++nc;
    PetscCall(DMPlexRestoreTransitiveClosure(dm, supp[0], PETSC_TRUE, &np, &pts));
    orient(dim, v, ref, centre / nc);
    out->push_back(v);
  }
  PetscCall(ISRestoreIndices(is, &faces));
  PetscCall(ISDestroy(&is));
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::build_faces() {
  PetscFunctionBeginUser;
  for (const ContactSpec& cs : spec_.contacts) {
    PetscCheck((cs.neighbour > 0) != (cs.obstacle != nullptr), comm(), PETSC_ERR_ARG_WRONG,
               "contact of body %d needs exactly one of a neighbour body and an obstacle", cs.body);
    std::vector<std::array<PetscInt, 4>> v;
    PetscCall(contact_faces_of(dm_, dim_, cs.body, node_offset_, reference_, &v));
    for (const auto& f : v) faces_.push_back({cs.body, f, &cs});
  }
  PetscFunctionReturn(0);
}

// Gathers the faces of a neighbour body on every rank; the nodes' owners later send positions.
PetscErrorCode Problem::build_surfaces() {
  PetscMPIInt size;
  IS numbering;
  const PetscInt* gnum;
  PetscInt vStart, vEnd;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm(), &size));
  PetscCall(DMPlexGetDepthStratum(dm_, 0, &vStart, &vEnd));
  PetscCall(DMPlexGetVertexNumbering(dm_, &numbering));
  PetscCall(ISGetIndices(numbering, &gnum));
  auto global_vertex = [&](PetscInt v) { return gnum[v] < 0 ? -(gnum[v] + 1) : gnum[v]; };
  auto allgather = [&](const std::vector<PetscInt>& mine, std::vector<PetscInt>* all) {
    int n = static_cast<int>(mine.size());
    std::vector<int> counts(size), displs(size, 0);
    MPI_Allgather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, comm());
    for (int r = 1; r < size; ++r) displs[r] = displs[r - 1] + counts[r - 1];
    all->resize(displs.back() + counts.back());
    return MPI_Allgatherv(mine.data(), n, MPIU_INT, all->data(), counts.data(), displs.data(), MPIU_INT, comm());
  };
  surfaces_.resize(spec_.materials.size());
  const int npf = dim_ == 2 ? 2 : 4;
  for (const ContactSpec& cs : spec_.contacts) {
    if (cs.neighbour <= 0 || surfaces_[cs.neighbour - 1]) continue;
    auto s = std::make_unique<Surface>();
    s->body = cs.neighbour;
    std::vector<std::array<PetscInt, 4>> local_faces;
    PetscCall(contact_faces_of(dm_, dim_, cs.neighbour, node_offset_, reference_, &local_faces));
    std::vector<PetscInt> conn_mine, conn;
    for (const auto& f : local_faces)
      for (int k = 0; k < npf; ++k) conn_mine.push_back(global_vertex(f[k]));
    PetscCallMPI(allgather(conn_mine, &conn));
    s->vertex_global = conn;
    std::sort(s->vertex_global.begin(), s->vertex_global.end());
    s->vertex_global.erase(std::unique(s->vertex_global.begin(), s->vertex_global.end()), s->vertex_global.end());
    auto slot = [&](PetscInt g) {
      return static_cast<int>(std::lower_bound(s->vertex_global.begin(), s->vertex_global.end(), g) - s->vertex_global.begin());
    };
    std::vector<int> connectivity(conn.size()), ids(s->vertex_global.size());
    for (size_t i = 0; i < conn.size(); ++i) connectivity[i] = slot(conn[i]);
    for (size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<int>(i);
    // Owners contribute their surface nodes: slot, global dofs and drives, once here.
    std::vector<PetscInt> slots_mine, slots, dofs_mine, dofs;
    std::vector<PetscInt> drive_mine, drive;
    for (PetscInt v = 0; v < vEnd - vStart; ++v) {
      if (gnum[v] < 0 || !std::binary_search(s->vertex_global.begin(), s->vertex_global.end(), gnum[v])) continue;
      s->owned_local.push_back(v);
      slots_mine.push_back(slot(gnum[v]));
      for (int c = 0; c < dim_; ++c) {
        dofs_mine.push_back(dof_global_[node_offset_[v] + c]);
        drive_mine.push_back(static_cast<PetscInt>(dof_drive_[node_offset_[v] + c]));
      }
    }
    PetscCallMPI(allgather(slots_mine, &slots));
    PetscCallMPI(allgather(dofs_mine, &dofs));
    PetscCallMPI(allgather(drive_mine, &drive));
    const size_t nn = s->vertex_global.size();
    PetscCheck(slots.size() == nn, comm(), PETSC_ERR_PLIB, "surface of body %d: %d nodes owned, %d expected",
               cs.neighbour, (int)slots.size(), (int)nn);
    s->slot_of_rank_data.assign(slots.begin(), slots.end());
    s->dof_global.assign(nn * dim_, -1);
    s->dof_drive.assign(nn * dim_, 0.0);
    for (size_t i = 0; i < nn; ++i)
      for (int c = 0; c < dim_; ++c) {
        s->dof_global[slots[i] * dim_ + c] = dofs[i * dim_ + c];
        s->dof_drive[slots[i] * dim_ + c] = static_cast<double>(drive[i * dim_ + c]);
      }
    const int n = dim_ * static_cast<int>(s->owned_local.size());
    s->counts.resize(size);
    s->displs.assign(size, 0);
    PetscCallMPI(MPI_Allgather(&n, 1, MPI_INT, s->counts.data(), 1, MPI_INT, comm()));
    for (int r = 1; r < size; ++r) s->displs[r] = s->displs[r - 1] + s->counts[r - 1];
    s->coords.assign(nn * dim_, 0.0);
    PetscCall(gather_positions(*s, nullptr));
    PetscCall(guard(comm(), [&] {
      s->mesh = std::make_unique<element::NeighbourSurface>(dim_ == 2 ? element::SurfaceKind::axisymmetric : element::SurfaceKind::quad3d,
                                                   s->coords, connectivity, ids);
    }));
    surfaces_[cs.neighbour - 1] = std::move(s);
  }
  PetscCall(ISRestoreIndices(numbering, &gnum));
  PetscFunctionReturn(0);
}

// x_local_ = the displacement of every local dof: free ones from x, prescribed ones u * drive.
PetscErrorCode Problem::fill_local(Vec x, double u) {
  PetscScalar* xl;
  PetscFunctionBeginUser;
  PetscCall(DMGlobalToLocal(dm_, x, INSERT_VALUES, x_local_));
  PetscCall(VecGetArray(x_local_, &xl));
  for (PetscInt d : driven_dofs_) xl[d] = u * dof_drive_[d];
  PetscCall(VecRestoreArray(x_local_, &xl));
  PetscFunctionReturn(0);
}

// The current positions of a surface's nodes on every rank (displacement null: reference).
PetscErrorCode Problem::gather_positions(Surface& s, const PetscScalar* displacement) {
  PetscFunctionBeginUser;
  std::vector<double> mine;
  mine.reserve(s.owned_local.size() * dim_);
  for (PetscInt v : s.owned_local)
    for (int c = 0; c < dim_; ++c) {
      const PetscInt d = node_offset_[v] + c;
      mine.push_back(reference_[d] + (displacement ? PetscRealPart(displacement[d]) : 0.0));
    }
  std::vector<double> all(s.coords.size());
  PetscCallMPI(MPI_Allgatherv(mine.data(), static_cast<int>(mine.size()), MPI_DOUBLE, all.data(), s.counts.data(),
                              s.displs.data(), MPI_DOUBLE, comm()));
  for (size_t i = 0; i < s.slot_of_rank_data.size(); ++i)
    for (int c = 0; c < dim_; ++c) s.coords[s.slot_of_rank_data[i] * dim_ + c] = all[i * dim_ + c];
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::update_surfaces() {
  const PetscScalar* xl;
  PetscFunctionBeginUser;
  PetscCall(VecGetArrayRead(x_local_, &xl));
  for (auto& s : surfaces_) {
    if (!s) continue;
    PetscCall(gather_positions(*s, xl));
    PetscCall(guard(comm(), [&] { s->mesh->update(s->coords); }));
  }
  PetscCall(VecRestoreArrayRead(x_local_, &xl));
  PetscFunctionReturn(0);
}

namespace {

element::ElementStatus q1p0(const model::NeoHookean& m, element::Kinematics k, const element::AxisymCoords& X, const element::AxisymCoords& x,
                   double& e, element::AxisymVector& f, element::AxisymMatrix* K) {
  return element::axisym_q1p0(m, k, X, x, e, f, K);
}
element::ElementStatus q1p0(const model::NeoHookean& m, element::Kinematics k, const element::HexCoords& X, const element::HexCoords& x,
                   double& e, element::HexVector& f, element::HexMatrix* K) {
  return element::hex_q1p0(m, k, X, x, e, f, K);
}


// The first N entries of a node array (cells keep 8 slots, faces 4, whatever their kind).
template <int N, size_t M>
std::array<PetscInt, N> first(const std::array<PetscInt, M>& a) {
  std::array<PetscInt, N> out;
  std::copy(a.begin(), a.begin() + N, out.begin());
  return out;
}

// K into J at (rows, cols), and K * drive (the derivative through prescribed values) into col_u.
template <int N, int M>
PetscErrorCode add_block(Mat J, const std::array<PetscInt, N>& rows, const std::array<PetscInt, M>& cols,
                         const Eigen::Matrix<double, N, M>& K, const Eigen::Matrix<double, M, 1>& drive,
                         PetscInt col_u) {
  PetscFunctionBeginUser;
  const Eigen::Matrix<double, N, M, Eigen::RowMajor> rm = K;
  PetscCall(MatSetValues(J, N, rows.data(), M, cols.data(), rm.data(), ADD_VALUES));
  if (!drive.isZero()) {
    const Eigen::Matrix<double, N, 1> column = K * drive;
    PetscCall(MatSetValues(J, N, rows.data(), 1, &col_u, column.data(), ADD_VALUES));
  }
  PetscFunctionReturn(0);
}

// Receives the neighbour couplings of one face (SF) or cell (BF) and adds them to J: rows the
// element's dofs, columns the dofs of the neighbour surface element's nodes.
template <int NR, class Face>
class CouplingToMatrix : public element::CouplingSink<NR, Face> {
public:
  CouplingToMatrix(Mat J, const std::array<PetscInt, NR>& rows, const std::vector<PetscInt>& dof_global,
                   const std::vector<double>& dof_drive, PetscInt col_u)
      : J_(J), rows_(rows), dof_global_(dof_global), dof_drive_(dof_drive), col_u_(col_u) {}
  void add(const element::CouplingBlock<NR, Face>& b) override {
    std::array<PetscInt, Face::ndof> cols;
    Eigen::Matrix<double, Face::ndof, 1> drive;
    for (int a = 0; a < Face::nodes; ++a)
      for (int c = 0; c < Face::dim; ++c) {
        cols[a * Face::dim + c] = dof_global_[b.node_ids[a] * Face::dim + c];
        drive(a * Face::dim + c) = dof_drive_[b.node_ids[a] * Face::dim + c];
      }
    if (!error) error = add_block<NR, Face::ndof>(J_, rows_, cols, b.block, drive, col_u_);
  }
  PetscErrorCode error = 0;

private:
  Mat J_;
  const std::array<PetscInt, NR>& rows_;
  const std::vector<PetscInt>& dof_global_;
  const std::vector<double>& dof_drive_;
  PetscInt col_u_;
};

template <class FaceT>
using FaceCoupling = CouplingToMatrix<FaceT::ndof, FaceT>;

}  // namespace

// Contact force per dof and the face's current area shared among its nodes (axisymmetric:
// the ring's area), stored after the dofs at index ndofs + local vertex.
template <class FaceT>
void Problem::add_nodal_contact(const typename FaceT::Nodes& x, const std::array<PetscInt, FaceT::ndof>& dof,
                                const Eigen::Matrix<double, FaceT::ndof, 1>& force,
                                const std::array<PetscInt, 4>& nodes, std::vector<double>* out) const {
  constexpr int D = FaceT::dim;
  double area;
  if constexpr (D == 2) {
    area = 2 * 3.14159265358979323846 * 0.5 * (x(0, 0) + x(0, 1)) * (x.col(1) - x.col(0)).norm();
  } else {
    area = 0.5 * (x.col(2) - x.col(0)).cross(x.col(3) - x.col(1)).norm();
  }
  const size_t ndofs = dof_global_.size();
  for (int i = 0; i < FaceT::ndof; ++i) (*out)[dof[i]] += force(i);
  for (int a = 0; a < FaceT::nodes; ++a) (*out)[ndofs + nodes[a]] += area / FaceT::nodes;
}

// One element's view of the local vectors: local dofs, global indices, drives, reference and
// current positions of its N nodes (node-major dofs).
template <int D, int N>
struct ElementDofs {
  std::array<PetscInt, D * N> dof, gidx;
  Eigen::Matrix<double, D * N, 1> drive;
  Eigen::Matrix<double, D, N> X, x;
};

template <int D, int N>
void Problem::gather(const std::array<PetscInt, N>& nodes, const PetscScalar* xl, ElementDofs<D, N>* e) const {
  for (int j = 0; j < N; ++j)
    for (int c = 0; c < D; ++c) {
      const PetscInt d = node_offset_[nodes[j]] + c;
      e->dof[j * D + c] = d;
      e->gidx[j * D + c] = dof_global_[d];
      e->drive(j * D + c) = dof_drive_[d];
      e->X(c, j) = reference_[d];
      e->x(c, j) = e->X(c, j) + PetscRealPart(xl[d]);
    }
}

template <int D>
PetscErrorCode Problem::assemble_bulk(const Request& q, const PetscScalar* xl, PetscScalar* rl) {
  constexpr int npc = D == 2 ? 4 : 8, nd = D * npc;
  PetscFunctionBeginUser;
  for (const Cell& cell : cells_) {
    ElementDofs<D, npc> e;
    gather<D, npc>(first<npc>(cell.nodes), xl, &e);
    Eigen::Matrix<double, nd, 1> force;
    Eigen::Matrix<double, nd, nd> K;
    double energy;
    const element::ElementStatus status = q1p0(spec_.materials[cell.body - 1], spec_.kinematics, e.X, e.x, energy, force, q.J ? &K : nullptr);
    if (status != element::ElementStatus::ok) {
      *q.domain_error = true;
      continue;
    }
    if (rl)
      for (int i = 0; i < nd; ++i) rl[e.dof[i]] += force(i);
    if (q.J) PetscCall((add_block<nd, nd>(q.J, e.gidx, e.gidx, K, e.drive, q.col_u)));
  }
  PetscFunctionReturn(0);
}

template <int D>
PetscErrorCode Problem::assemble_contact(const Request& q, const PetscScalar* xl, PetscScalar* rl) {
  using FaceT = typename FaceOf<D>::type;
  constexpr int nf = FaceT::ndof;
  PetscFunctionBeginUser;
  // With BF the faces only sample the traction for output (contact radius, pressure).
  const bool bf = spec_.formulation == Formulation::BF;
  if (bf && !q.samples) PetscFunctionReturn(0);
  const element::Linearise lin = q.J && !bf ? element::Linearise::yes : element::Linearise::no;
  for (const Face& face : faces_) {
    ElementDofs<D, FaceT::nodes> e;
    gather<D, FaceT::nodes>(first<FaceT::nodes>(face.nodes), xl, &e);
    const typename FaceT::Nodes& x = e.x;
    SampleSink sink(D, q.samples);
    element::PointSink* points = q.samples && face.body == q.sample_body ? &sink : nullptr;
    element::FaceContact<FaceT> res;
    if (face.contact->obstacle) {
      res = element::face_contact<FaceT>(x, spec_.law, *face.contact->obstacle, spec_.contact_gauss, lin, points);
    } else {
      const Surface& s = *surfaces_[face.contact->neighbour - 1];
      FaceCoupling<FaceT> coupling(q.J, e.gidx, s.dof_global, s.dof_drive, q.col_u);
      res = element::face_contact<FaceT>(x, spec_.law, *s.mesh, spec_.contact_gauss, lin, q.J && !bf ? &coupling : nullptr, points);
      PetscCall(coupling.error);
    }
    if (bf) continue;
    if (!res.force.allFinite() || !res.tangent.allFinite()) {
      *q.domain_error = true;  // a penetration the law cannot represent
      continue;
    }
    if (rl)
      for (int i = 0; i < nf; ++i) rl[e.dof[i]] += res.force(i);
    if (q.J) PetscCall((add_block<nf, nf>(q.J, e.gidx, e.gidx, res.tangent, e.drive, q.col_u)));
    if (q.load_force && face.body == spec_.load_body) *q.load_force += res.total_force;
    if (q.nodal_contact) add_nodal_contact<FaceT>(x, e.dof, res.force, face.nodes, q.nodal_contact);
  }
  PetscFunctionReturn(0);
}

namespace {
template <int D>
struct CellOf;
template <>
struct CellOf<2> {
  using type = element::AxisymCell;
};
template <>
struct CellOf<3> {
  using type = element::HexCell;
};

template <class CellT>
using CellCoupling = CouplingToMatrix<CellT::ndof, typename CellT::Face>;
}  // namespace

// The BF contact term (E3, E5): every cell of a contact body within the law's cut-off of its
// neighbour integrates the body force through its volume.
template <int D>
PetscErrorCode Problem::assemble_body_force(const Request& q, const PetscScalar* xl, PetscScalar* rl) {
  using CellT = typename CellOf<D>::type;
  constexpr int npc = CellT::nodes, nd = CellT::ndof;
  PetscFunctionBeginUser;
  const element::Linearise lin = q.J ? element::Linearise::yes : element::Linearise::no;
  for (const ContactSpec& cs : spec_.contacts)
    for (const Cell& cell : cells_) {
      if (cell.body != cs.body) continue;
      ElementDofs<D, npc> e;
      gather<D, npc>(first<npc>(cell.nodes), xl, &e);
      const typename CellT::Nodes& x = e.x;
      element::BodyContact<CellT> res;
      if (cs.obstacle) {
        if (!element::cell_within<CellT>(x, *cs.obstacle, spec_.law.cutoff)) continue;
        res = element::body_contact<CellT>(x, spec_.law, *cs.obstacle, spec_.body_gauss, lin);
      } else {
        const Surface& s = *surfaces_[cs.neighbour - 1];
        if (!element::cell_within<CellT>(x, *s.mesh, spec_.law.cutoff)) continue;
        CellCoupling<CellT> coupling(q.J, e.gidx, s.dof_global, s.dof_drive, q.col_u);
        res = element::body_contact<CellT>(x, spec_.law, *s.mesh, spec_.body_gauss, lin, q.J ? &coupling : nullptr);
        PetscCall(coupling.error);
      }
      if (!res.force.allFinite() || !res.tangent.allFinite()) {
        *q.domain_error = true;
        continue;
      }
      if (rl)
        for (int i = 0; i < nd; ++i) rl[e.dof[i]] += res.force(i);
      if (q.J) PetscCall((add_block<nd, nd>(q.J, e.gidx, e.gidx, res.tangent, e.drive, q.col_u)));
      if (q.load_force && cs.body == spec_.load_body) *q.load_force += res.total_force;
    }
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::assemble(const Request& q) {
  const PetscScalar* xl;
  PetscScalar* rl = nullptr;
  PetscFunctionBeginUser;
  PetscCall(VecGetArrayRead(x_local_, &xl));
  if (q.r) {
    PetscCall(VecZeroEntries(r_local_));
    PetscCall(VecGetArray(r_local_, &rl));
  }
  const bool bf = spec_.formulation == Formulation::BF;
  if (dim_ == 2) {
    PetscCall(assemble_bulk<2>(q, xl, rl));
    PetscCall(assemble_contact<2>(q, xl, rl));
    if (bf) PetscCall(assemble_body_force<2>(q, xl, rl));
  } else {
    PetscCall(assemble_bulk<3>(q, xl, rl));
    PetscCall(assemble_contact<3>(q, xl, rl));
    if (bf) PetscCall(assemble_body_force<3>(q, xl, rl));
  }
  PetscCall(VecRestoreArrayRead(x_local_, &xl));
  if (q.r) {
    PetscCall(VecRestoreArray(r_local_, &rl));
    PetscCall(VecZeroEntries(q.r));
    PetscCall(DMLocalToGlobal(dm_, r_local_, ADD_VALUES, q.r));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::prepare(Vec x, double u) {
  PetscFunctionBeginUser;
  PetscCall(fill_local(x, u));
  PetscCall(update_surfaces());
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::residual(Vec x, double u, Vec r, bool* domain_error) {
  PetscFunctionBeginUser;
  PetscCall(prepare(x, u));
  Request q;
  q.r = r;
  q.domain_error = domain_error;
  PetscCall(assemble(q));
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::jacobian(Vec x, double u, Mat J, PetscInt col_u, bool* domain_error) {
  PetscFunctionBeginUser;
  PetscCall(prepare(x, u));
  Request q;
  q.J = J;
  q.col_u = col_u;
  q.domain_error = domain_error;
  PetscCall(assemble(q));
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::pattern(Vec x, double u, Mat prealloc, PetscInt col_u) {
  bool ignored = false;
  return jacobian(x, u, prealloc, col_u, &ignored);
}

PetscErrorCode Problem::observe(Vec x, double u, Observation* obs) {
  bool ignored = false;
  Vec3 force = Vec3::Zero(), total;
  std::vector<PressureSample> mine, all;
  PetscFunctionBeginUser;
  PetscCall(prepare(x, u));
  Request q;
  q.domain_error = &ignored;
  q.load_force = &force;
  q.samples = &mine;
  q.sample_body = spec_.load_body;
  PetscCall(assemble(q));
  PetscCallMPI(MPI_Allreduce(force.data(), total.data(), 3, MPI_DOUBLE, MPI_SUM, comm()));
  PetscCall(gather_samples(comm(), mine, &all));
  obs->P = spec_.load_direction.dot(total);
  obs->a = contact_radius(all);
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::pressure_profile(Vec x, double u, int body, std::vector<PressureSample>* out) {
  bool ignored = false;
  std::vector<PressureSample> mine;
  PetscFunctionBeginUser;
  PetscCall(prepare(x, u));
  Request q;
  q.domain_error = &ignored;
  q.samples = &mine;
  q.sample_body = body;
  PetscCall(assemble(q));
  PetscCall(gather_samples(comm(), mine, out));
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::local_displacement(Vec x, double u, Vec local) {
  PetscFunctionBeginUser;
  PetscCall(fill_local(x, u));
  PetscCall(VecCopy(x_local_, local));
  PetscFunctionReturn(0);
}

// The guess moves every body that carries driven dofs rigidly with them.
PetscErrorCode Problem::initial_guess(double u, Vec x) {
  const int nb = static_cast<int>(spec_.materials.size());
  std::vector<double> hi(3 * nb, 0.0), lo(3 * nb, 0.0), ghi(3 * nb), glo(3 * nb);
  PetscScalar* xl;
  PetscFunctionBeginUser;
  for (const Cell& cell : cells_)
    for (PetscInt v : cell.nodes)
      for (int c = 0; c < dim_ && v >= 0; ++c) {
        const double g = dof_drive_[node_offset_[v] + c];
        hi[3 * (cell.body - 1) + c] = std::max(hi[3 * (cell.body - 1) + c], g);
        lo[3 * (cell.body - 1) + c] = std::min(lo[3 * (cell.body - 1) + c], g);
      }
  PetscCallMPI(MPI_Allreduce(hi.data(), ghi.data(), 3 * nb, MPI_DOUBLE, MPI_MAX, comm()));
  PetscCallMPI(MPI_Allreduce(lo.data(), glo.data(), 3 * nb, MPI_DOUBLE, MPI_MIN, comm()));
  PetscCall(VecZeroEntries(x_local_));
  PetscCall(VecGetArray(x_local_, &xl));
  const int npc = dim_ == 2 ? 4 : 8;
  for (const Cell& cell : cells_)
    for (int j = 0; j < npc; ++j)
      for (int c = 0; c < dim_; ++c) {
        const int k = 3 * (cell.body - 1) + c;
        xl[node_offset_[cell.nodes[j]] + c] = u * (ghi[k] > 0 ? ghi[k] : glo[k]);
      }
  PetscCall(VecRestoreArray(x_local_, &xl));
  PetscCall(DMLocalToGlobal(dm_, x_local_, INSERT_VALUES, x));
  PetscFunctionReturn(0);
}

// The path metric counts the free dofs of the contact surfaces, each with weight 1/n.
PetscErrorCode Problem::metric_weights(Vec w) {
  PetscScalar* wl;
  PetscFunctionBeginUser;
  PetscCall(VecZeroEntries(r_local_));
  PetscCall(VecGetArray(r_local_, &wl));
  const int npf = dim_ == 2 ? 2 : 4;
  for (const Face& f : faces_)
    for (int a = 0; a < npf; ++a)
      for (int c = 0; c < dim_; ++c) wl[node_offset_[f.nodes[a]] + c] = 1.0;
  PetscCall(VecRestoreArray(r_local_, &wl));
  PetscCall(VecZeroEntries(w));
  PetscCall(DMLocalToGlobal(dm_, r_local_, ADD_VALUES, w));
  PetscInt n;
  PetscScalar* wg;
  PetscCall(VecGetLocalSize(w, &n));
  PetscCall(VecGetArray(w, &wg));
  double count = 0, total;
  for (PetscInt i = 0; i < n; ++i) {
    wg[i] = PetscRealPart(wg[i]) > 0 ? 1.0 : 0.0;
    count += PetscRealPart(wg[i]);
  }
  PetscCall(VecRestoreArray(w, &wg));
  PetscCallMPI(MPI_Allreduce(&count, &total, 1, MPI_DOUBLE, MPI_SUM, comm()));
  PetscCheck(total > 0, comm(), PETSC_ERR_ARG_WRONG, "no contact surface dofs for the path metric");
  PetscCall(VecScale(w, 1.0 / total));
  PetscFunctionReturn(0);
}

// Rigid translations and rotations of the reference positions, restricted to the free dofs
// (the constraints make none of them an exact null vector, but multigrid needs them to build
// coarse spaces that can represent the smooth, nearly rigid part of an elastic solution).
PetscErrorCode Problem::near_nullspace(MatNullSpace* space) {
  const int nmodes = dim_ == 2 ? 3 : 6;
  std::vector<Vec> modes(nmodes);
  PetscFunctionBeginUser;
  for (int m = 0; m < nmodes; ++m) {
    PetscScalar* vl;
    PetscCall(VecDuplicate(x_template_, &modes[m]));
    PetscCall(VecZeroEntries(r_local_));
    PetscCall(VecGetArray(r_local_, &vl));
    for (PetscInt off : node_offset_) {
      if (off < 0) continue;
      const double* X = &reference_[off];
      if (m < dim_) {
        vl[off + m] = 1.0;
      } else if (dim_ == 2) {
        vl[off] = -X[1], vl[off + 1] = X[0];
      } else {  // rotation about axis m - 3: e_a x X
        const int a = m - 3, b = (a + 1) % 3, c = (a + 2) % 3;
        vl[off + b] = -X[c], vl[off + c] = X[b];
      }
    }
    PetscCall(VecRestoreArray(r_local_, &vl));
    PetscCall(DMLocalToGlobal(dm_, r_local_, INSERT_VALUES, modes[m]));
    // Gram-Schmidt, twice for the rotations that are nearly translations far from the origin.
    for (int pass = 0; pass < 2; ++pass)
      for (int k = 0; k < m; ++k) {
        PetscScalar d;
        PetscCall(VecDot(modes[m], modes[k], &d));
        PetscCall(VecAXPY(modes[m], -d, modes[k]));
      }
    PetscReal norm;
    PetscCall(VecNormalize(modes[m], &norm));
    PetscCheck(norm > 0, comm(), PETSC_ERR_PLIB, "near-nullspace mode %d vanishes on the free dofs", m);
  }
  PetscCall(MatNullSpaceCreate(comm(), PETSC_FALSE, nmodes, modes.data(), space));
  for (Vec& v : modes) PetscCall(VecDestroy(&v));
  PetscFunctionReturn(0);
}

}  // namespace cgc::assembly

namespace cgc::assembly {

namespace {
element::ElementStatus q1p0_centre_stress(const model::NeoHookean& m, element::Kinematics k, const element::AxisymCoords& X, const element::AxisymCoords& x,
                                 Mat3* sigma) {
  element::AxisymStress s;
  const element::ElementStatus st = element::axisym_q1p0_stress(m, k, X, x, s);
  *sigma = s.centre;
  return st;
}
element::ElementStatus q1p0_centre_stress(const model::NeoHookean& m, element::Kinematics k, const element::HexCoords& X, const element::HexCoords& x,
                                 Mat3* sigma) {
  element::HexStress s;
  const element::ElementStatus st = element::hex_q1p0_stress(m, k, X, x, s);
  *sigma = s.centre;
  return st;
}

// Concatenates every rank's values on rank 0.
PetscErrorCode gather_to_root(MPI_Comm comm, const std::vector<double>& mine, std::vector<double>* all) {
  PetscMPIInt size, rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  const int n = static_cast<int>(mine.size());
  std::vector<int> counts(size), displs(size, 0);
  PetscCallMPI(MPI_Gather(&n, 1, MPI_INT, counts.data(), 1, MPI_INT, 0, comm));
  for (int r = 1; r < size; ++r) displs[r] = displs[r - 1] + counts[r - 1];
  all->assign(rank == 0 ? displs.back() + counts.back() : 0, 0.0);
  PetscCallMPI(MPI_Gatherv(mine.data(), n, MPI_DOUBLE, all->data(), counts.data(), displs.data(), MPI_DOUBLE, 0, comm));
  PetscFunctionReturn(0);
}
}  // namespace

template <int D>
PetscErrorCode Problem::cell_stresses(const PetscScalar* xl, std::vector<Mat3>* sigma) const {
  constexpr int npc = D == 2 ? 4 : 8;
  PetscFunctionBeginUser;
  sigma->clear();
  for (const Cell& cell : cells_) {
    ElementDofs<D, npc> e;
    gather<D, npc>(first<npc>(cell.nodes), xl, &e);
    Mat3 s;
    if (q1p0_centre_stress(spec_.materials[cell.body - 1], spec_.kinematics, e.X, e.x, &s) != element::ElementStatus::ok)
      s.setConstant(NAN);
    sigma->push_back(s);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::field_mesh(Vec x, double u, mesh::FieldMesh* out, const Vec3* radial_centre) {
  bool ignored = false;
  IS numbering;
  const PetscInt* gnum;
  PetscInt vStart, vEnd;
  PetscMPIInt rank;
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm(), &rank));
  PetscCall(prepare(x, u));
  PetscCall(DMPlexGetDepthStratum(dm_, 0, &vStart, &vEnd));
  const size_t ndofs = dof_global_.size(), nv = vEnd - vStart;
  std::vector<double> nodal(ndofs + nv, 0.0);
  Request q;
  q.domain_error = &ignored;
  q.nodal_contact = &nodal;
  PetscCall(assemble(q));
  const PetscScalar* xl;
  std::vector<Mat3> sigma;
  PetscCall(VecGetArrayRead(x_local_, &xl));
  if (dim_ == 2) PetscCall(cell_stresses<2>(xl, &sigma));
  else PetscCall(cell_stresses<3>(xl, &sigma));
  PetscCall(DMPlexGetVertexNumbering(dm_, &numbering));
  PetscCall(ISGetIndices(numbering, &gnum));
  auto gid = [&](PetscInt v) { return static_cast<double>(gnum[v] < 0 ? -(gnum[v] + 1) : gnum[v]); };
  // Owned vertices: id, reference position, displacement. Contact: id, force, area (all local
  // vertices, summed on rank 0 since faces of two ranks share vertices).
  std::vector<double> verts, contact, cells;
  for (PetscInt v = 0; v < static_cast<PetscInt>(nv); ++v) {
    if (gnum[v] >= 0) {
      verts.push_back(gid(v));
      for (int c = 0; c < dim_; ++c) verts.push_back(reference_[node_offset_[v] + c]);
      for (int c = 0; c < dim_; ++c) verts.push_back(PetscRealPart(xl[node_offset_[v] + c]));
    }
    if (nodal[ndofs + v] > 0) {
      contact.push_back(gid(v));
      for (int c = 0; c < dim_; ++c) contact.push_back(nodal[node_offset_[v] + c]);
      contact.push_back(nodal[ndofs + v]);
    }
  }
  const int npc = dim_ == 2 ? 4 : 8;
  for (size_t k = 0; k < cells_.size(); ++k) {
    for (int j = 0; j < npc; ++j) cells.push_back(gid(cells_[k].nodes[j]));
    cells.push_back(cells_[k].body);
    for (int i = 0; i < 9; ++i) cells.push_back(sigma[k](i / 3, i % 3));
    double sr = NAN;
    if (radial_centre) {
      Vec3 centre = Vec3::Zero();
      for (int j = 0; j < npc; ++j)
        for (int c = 0; c < dim_; ++c) {
          const PetscInt d = node_offset_[cells_[k].nodes[j]] + c;
          centre(c) += (reference_[d] + PetscRealPart(xl[d])) / npc;
        }
      const Vec3 e = (centre - *radial_centre).normalized();
      sr = e.dot(sigma[k] * e);
    }
    cells.push_back(sr);
  }
  PetscCall(ISRestoreIndices(numbering, &gnum));
  PetscCall(VecRestoreArrayRead(x_local_, &xl));
  std::vector<double> all_v, all_c, all_cells;
  PetscCall(gather_to_root(comm(), verts, &all_v));
  PetscCall(gather_to_root(comm(), contact, &all_c));
  PetscCall(gather_to_root(comm(), cells, &all_cells));
  *out = mesh::FieldMesh();
  out->dim = dim_;
  if (rank != 0) PetscFunctionReturn(0);
  assemble_field_mesh(all_v, all_c, all_cells, radial_centre != nullptr, out);
  PetscFunctionReturn(0);
}

// Rank 0: the gathered records into a FieldMesh (layouts as packed in field_mesh).
void Problem::assemble_field_mesh(const std::vector<double>& verts, const std::vector<double>& contact,
                                  const std::vector<double>& cells, bool radial, mesh::FieldMesh* out) const {
  const int D = dim_, npc = D == 2 ? 4 : 8, vrec = 1 + 2 * D, crec = 2 + D, cellrec = npc + 11;
  const size_t n = verts.size() / vrec;
  out->coords.assign(n * D, 0.0);
  mesh::Field disp{"displacement", D, std::vector<double>(n * D, 0.0)};
  mesh::Field traction{"contact_traction", D, std::vector<double>(n * D, 0.0)};
  std::vector<double> area(n, 0.0);
  for (size_t k = 0; k < n; ++k) {
    const size_t id = static_cast<size_t>(verts[k * vrec]);
    for (int c = 0; c < D; ++c) {
      disp.values[id * D + c] = verts[k * vrec + 1 + D + c];
      out->coords[id * D + c] = verts[k * vrec + 1 + c] + disp.values[id * D + c];
    }
  }
  for (size_t k = 0; k < contact.size() / crec; ++k) {
    const size_t id = static_cast<size_t>(contact[k * crec]);
    for (int c = 0; c < D; ++c) traction.values[id * D + c] += contact[k * crec + 1 + c];
    area[id] += contact[k * crec + 1 + D];
  }
  // f_c is the residual term -int N t da: the traction on the body is -f_c / area.
  for (size_t id = 0; id < n; ++id)
    for (int c = 0; c < D; ++c) traction.values[id * D + c] = area[id] > 0 ? -traction.values[id * D + c] / area[id] : 0.0;
  out->point_fields = {disp, traction};
  const size_t nc = cells.size() / cellrec;
  mesh::Field stress{"cauchy_stress", 9, {}}, sz{"sigma_z", 1, {}}, body{"body", 1, {}}, sr{"sigma_r", 1, {}};
  for (size_t k = 0; k < nc; ++k) {
    const double* rec = &cells[k * cellrec];
    for (int j = 0; j < npc; ++j) out->cells.push_back(static_cast<int>(rec[j]));
    body.values.push_back(rec[npc]);
    stress.values.insert(stress.values.end(), rec + npc + 1, rec + npc + 10);
    sz.values.push_back(rec[npc + 1 + (D == 2 ? 4 : 8)]);  // (z, z): axisymmetric order (r, z, theta)
    sr.values.push_back(rec[npc + 10]);
  }
  out->cell_fields = {stress, sz, body};
  if (radial) out->cell_fields.push_back(sr);
}

PetscErrorCode make_problem(MPI_Comm comm, const mesh::CellMesh& mesh, mesh::Partitioner partitioner, ProblemSpec spec,
                            std::unique_ptr<Problem>* problem) {
  DM dm;
  PetscFunctionBeginUser;
  PetscCall(mesh::create_plex(comm, mesh, partitioner, &dm));
  *problem = std::make_unique<Problem>(dm, std::move(spec));
  PetscCall(DMDestroy(&dm));
  PetscCall((*problem)->setup());
  PetscFunctionReturn(0);
}

}  // namespace cgc::assembly
