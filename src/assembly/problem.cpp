#include "cgc/assembly/problem.hpp"

#include <algorithm>
#include <type_traits>

#include "cgc/assembly/element_matrix.hpp"
#include "cgc/assembly/log_events.hpp"
#include "cgc/assembly/solver_aids.hpp"
#include "cgc/core/options.hpp"
#include "cgc/mesh/faces.hpp"

namespace cgc::assembly {

namespace {

// A face's current area (axisymmetric: of the ring it sweeps).
// (A 3-node edge: of the ring its chord sweeps, ends 0 and 1; the output only shares it out.)
template <class FaceT>
double face_area(const typename FaceT::Nodes& x) {
  if constexpr (FaceT::dim == 2) return 2 * pi * 0.5 * (x(0, 0) + x(0, 1)) * (x.col(1) - x.col(0)).norm();
  else return 0.5 * (x.col(2) - x.col(0)).cross(x.col(3) - x.col(1)).norm();
}

// The finite-strain contact kernel of a face (against an obstacle or a neighbour: args) with its
// own density 1/J_k: J_k one value for the face, its cell's mean dilatation ...
template <class FaceT, class Dofs, class... Args>
element::FaceContact<FaceT> finite_contact(const Dofs& e, const element::FaceCellDilatation<FaceT>& own, Args&&... args) {
  return element::face_contact<FaceT>(e.x, own, std::forward<Args>(args)...);
}
// ... or, at order 2, the cell's projected dilatation theta (Q2P1's, in P1) at each of the face's
// quadrature points: the cell mean would be O(h) off wherever J varies across the cell and hold
// the pull-off to first order (docs/validation.md, "Q2P1 in the scenes").
template <class FaceT, class Dofs, class... Args>
element::FaceContact<FaceT> finite_contact(const Dofs& e, const element::ProjectedDilatation& own, Args&&... args) {
  return element::face_contact(e.X, e.x, own, std::forward<Args>(args)...);
}

}  // namespace

Problem::Problem(DM dm, ProblemSpec spec) : spec_(std::move(spec)) {
  // A constructor cannot return an error: without the reference dm_ stays empty and setup fails.
  if (PetscObjectReference((PetscObject)dm) == 0) dm_ = OwnedDM(dm);
}

MPI_Comm Problem::comm() const { return PetscObjectComm((PetscObject)dm_.get()); }

PetscErrorCode Problem::setup() {
  PetscFunctionBeginUser;
  PetscCheck(dm_, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "Problem: no DM (taking a reference failed)");
  PetscCall(DMGetDimension(dm_, &dim_));
  spec_.law.validate();
  for (const auto& m : spec_.materials) m.validate();
  PetscCall(dofs_.setup(dm_));
  PetscCall(DMCreateLocalVector(dm_, x_local_.address()));
  PetscCall(VecDuplicate(x_local_, r_local_.address()));
  PetscCall(build_cells());
  PetscCall(build_faces());
  std::vector<int> neighbours;
  for (const ContactSpec& cs : spec_.contacts)
    if (cs.neighbour > 0) neighbours.push_back(cs.neighbour);
  PetscCheck(dofs_.order() == 1 || spec_.formulation == Formulation::SF, comm(), PETSC_ERR_SUP,
             "meshes of order 2 carry the surface force (-formulation SF) only");
  PetscCheck(dofs_.order() == 1 || neighbours.empty() || spec_.kinematics == element::Kinematics::finite, comm(),
             PETSC_ERR_SUP, "meshes of order 2 meet a deformable neighbour with finite kinematics only");
  PetscCall(neighbours_.setup(dm_, dofs_, cells_, neighbours, current_densities()));
  if (spec_.kinematics == element::Kinematics::finite)
    for (int b : neighbours)
      PetscCall(guard(comm(), [&] { neighbours_.surface(b).mesh->set_projection(spec_.projection); }));
  if (spec_.kinematics == element::Kinematics::small) {
    PetscCheck(spec_.formulation == Formulation::SF, comm(), PETSC_ERR_SUP,
               "the linear theory (-kinematics small) is built for the surface force (-formulation SF) only");
    if (dim_ == 2) PetscCall(pair_faces<2>());
    else PetscCall(pair_faces<3>());
  }
  PetscFunctionReturn(0);
}

template <int D>
PetscErrorCode Problem::pair_faces() {
  using FaceT = typename KernelsOf<D>::Face;
  PetscFunctionBeginUser;
  for (const ContactSpec& cs : spec_.contacts)
    if (cs.neighbour > 0 && !reference_surfaces_.count(cs.neighbour))  // set up at the reference positions
      reference_surfaces_[cs.neighbour] = std::make_unique<element::NeighbourSurface>(*neighbours_.surface(cs.neighbour).mesh);
  PetscCall(VecZeroEntries(x_local_));
  const PetscScalar* xl;
  PetscCall(VecGetArrayRead(x_local_, &xl));
  face_pairs_.assign(faces_.size(), {});
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    if (faces_[i].contact->obstacle) continue;
    ElementDofs<D, FaceT::nodes> e;
    dofs_.element<D, FaceT::nodes>(first<FaceT::nodes>(faces_[i].nodes), xl, &e);
    PetscCall(guard(comm(), [&] {
      face_pairs_[i] = element::pair_face<FaceT>(e.X, *reference_surfaces_.at(faces_[i].contact->neighbour),
                                                 spec_.load_direction, spec_.contact_gauss);
    }));
  }
  PetscCall(VecRestoreArrayRead(x_local_, &xl));
  PetscFunctionReturn(0);
}

bool Problem::current_densities() const {
  return spec_.densities == Densities::current && spec_.kinematics == element::Kinematics::finite;
}

PetscErrorCode Problem::build_cells() {
  PetscFunctionBeginUser;
  PetscCall(mesh::kernel_cells(dm_, &cells_));
  for (size_t c = 0; c < cells_.size(); ++c)
    PetscCheck(cells_[c].body >= 1 && cells_[c].body <= (int)spec_.materials.size(), PETSC_COMM_SELF,
               PETSC_ERR_ARG_WRONG, "cell %d has body %d without a material", (int)c, cells_[c].body);
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::build_faces() {
  std::vector<std::array<PetscInt, 4>> nodes;
  std::vector<int> face_cells;
  PetscFunctionBeginUser;
  for (const ContactSpec& cs : spec_.contacts) {
    PetscCheck((cs.neighbour > 0) != (cs.obstacle != nullptr), comm(), PETSC_ERR_ARG_WRONG,
               "contact of body %d needs exactly one of a neighbour body and an obstacle", cs.body);
    PetscCall(mesh::contact_faces(dm_, cs.body, cells_, &nodes, &face_cells));
    for (size_t f = 0; f < nodes.size(); ++f) faces_.push_back({cs.body, nodes[f], face_cells[f], &cs});
  }
  PetscFunctionReturn(0);
}

// x_local_ = the displacement of every local dof: free ones from x, prescribed ones u * drive.
PetscErrorCode Problem::fill_local(Vec x, double u) {
  PetscScalar* xl;
  PetscFunctionBeginUser;
  PetscCall(DMGlobalToLocal(dm_, x, INSERT_VALUES, x_local_));
  PetscCall(VecGetArray(x_local_, &xl));
  dofs_.prescribe(u, xl);
  PetscCall(VecRestoreArray(x_local_, &xl));
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::prepare(Vec x, double u) {
  const LogEvents* events;
  const PetscScalar* xl;
  PetscFunctionBeginUser;
  PetscCall(fill_local(x, u));
  PetscCall(log_events(&events));
  PetscCall(PetscLogEventBegin(events->contact_search, 0, 0, 0, 0));
  PetscCall(VecGetArrayRead(x_local_, &xl));
  PetscCall(neighbours_.update(xl));
  PetscCall(VecRestoreArrayRead(x_local_, &xl));
  PetscCall(PetscLogEventEnd(events->contact_search, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

int Problem::face_nodes() const { return mesh::nodes_per_face(dim_) + (dofs_.order() == 2 ? 1 : 0); }

template <class K>
PetscErrorCode Problem::assemble_bulk(const Request& q, const PetscScalar* xl, PetscScalar* rl) {
  constexpr int D = K::dim, npc = K::cell_nodes, nd = D * npc;
  PetscFunctionBeginUser;
  for (const mesh::PlexCell& cell : cells_) {
    ElementDofs<D, npc> e;
    dofs_.element<D, npc>(first<npc>(cell.nodes), xl, &e);
    Eigen::Matrix<double, nd, 1> force;
    Eigen::Matrix<double, nd, nd> Ke;
    double energy;
    const element::ElementStatus status =
        bulk_element(spec_.materials[cell.body - 1], spec_.kinematics, e.X, e.x, energy, force, q.J ? &Ke : nullptr);
    if (status != element::ElementStatus::ok) {
      *q.domain_error = true;
      continue;
    }
    if (rl)
      for (int i = 0; i < nd; ++i) rl[e.dof[i]] += force(i);
    if (q.J) PetscCall((add_block<nd, nd>(q.J, e.gidx, e.gidx, Ke, e.drive, q.col_u)));
  }
  PetscFunctionReturn(0);
}

template <int N, class Dofs, class Result>
PetscErrorCode Problem::add_interaction(const Request& q, const Dofs& e, const Result& res, int body, PetscScalar* rl,
                                        bool* added) const {
  PetscFunctionBeginUser;
  *added = res.force.allFinite() && res.tangent.allFinite();
  if (!*added) {
    *q.domain_error = true;  // a penetration the law cannot represent
    PetscFunctionReturn(0);
  }
  if (rl)
    for (int i = 0; i < N; ++i) rl[e.dof[i]] += res.force(i);
  if (q.J) PetscCall((add_block<N, N>(q.J, e.gidx, e.gidx, res.tangent, e.drive, q.col_u)));
  if (q.load_force && body == spec_.load_body) *q.load_force += res.total_force;
  PetscFunctionReturn(0);
}

template <class K>
PetscErrorCode Problem::assemble_contact(const Request& q, const PetscScalar* xl, PetscScalar* rl) {
  using FaceT = typename K::Face;
  constexpr int D = K::dim, nf = FaceT::ndof, npc = FaceT::cell_nodes;
  PetscFunctionBeginUser;
  // With BF the faces only sample the traction for output (contact radius, pressure).
  const bool bf = spec_.formulation == Formulation::BF, current = current_densities();
  if (bf && !q.samples) PetscFunctionReturn(0);
  const element::Linearise lin = q.J && !bf ? element::Linearise::yes : element::Linearise::no;
  for (std::size_t i = 0; i < faces_.size(); ++i) {
    const Face& face = faces_[i];
    ElementDofs<D, FaceT::nodes> e;
    dofs_.element<D, FaceT::nodes>(first<FaceT::nodes>(face.nodes), xl, &e);
    ElementDofs<D, npc> cell;  // the face's cell, whose J_k the traction divides by
    if (current) dofs_.element<D, npc>(first<npc>(cells_[face.cell].nodes), xl, &cell);
    SampleSink sink(D, q.samples);
    element::PointSink* points = q.samples && face.body == q.sample_body ? &sink : nullptr;
    element::FaceContact<FaceT> res;
    if constexpr (std::is_same_v<FaceT, element::AxisymEdge3>) {  // J_k pointwise (finite_contact)
      element::ProjectedDilatation theta;
      if (current && element::axisym_q2p1_dilatation(element::Kinematics::finite, cell.X, cell.x, &theta) !=
                         element::ElementStatus::ok) {
        *q.domain_error = true;  // an inverted cell
        continue;
      }
      PetscCall(face_force(i, e, theta, q, lin, points, &res));
    } else {
      element::FaceCellDilatation<FaceT> own;
      if (current) own = element::mean_dilatation(cell.X, cell.x);
      PetscCall(face_force(i, e, own, q, lin, points, &res));
    }
    if (bf) continue;
    bool added;
    PetscCall(add_interaction<nf>(q, e, res, face.body, rl, &added));
    if (!added) continue;
    if (q.J && current) PetscCall((add_block<nf, D * npc>(q.J, e.gidx, cell.gidx, res.cell_tangent, cell.drive, q.col_u)));
    add_face_output<FaceT>(q, face, e, res);
  }
  PetscFunctionReturn(0);
}

template <class FaceT, class Dofs, class Own>
PetscErrorCode Problem::face_force(std::size_t i, const Dofs& e, const Own& own, const Request& q,
                                   element::Linearise lin, element::PointSink* points,
                                   element::FaceContact<FaceT>* res) {
  const Face& face = faces_[i];
  const bool small = spec_.kinematics == element::Kinematics::small;
  PetscFunctionBeginUser;
  if (!face.contact->obstacle) PetscCall(neighbour_face_force(i, e, own, q, lin, points, res));
  else if (small)
    *res = element::linear_face_contact<FaceT>(e.X, e.x, spec_.law, *face.contact->obstacle, spec_.load_direction,
                                               spec_.contact_gauss, lin, points);
  else
    *res = finite_contact<FaceT>(e, own, spec_.law, *face.contact->obstacle, spec_.contact_gauss, lin, points);
  PetscFunctionReturn(0);
}

template <class FaceT, class Dofs, class Own>
PetscErrorCode Problem::neighbour_face_force(std::size_t i, const Dofs& e, const Own& own, const Request& q,
                                             element::Linearise lin, element::PointSink* points,
                                             element::FaceContact<FaceT>* res) {
  constexpr int nf = FaceT::ndof;
  const Face& face = faces_[i];
  const bool linearise = lin == element::Linearise::yes;
  PetscFunctionBeginUser;
  const GatheredSurface& s = neighbours_.surface(face.contact->neighbour);
  CouplingToMatrix<nf, FaceT> coupling(q.J, e.gidx, s, q.col_u);
  element::FaceCouplingSink<FaceT>* sink = linearise ? &coupling : nullptr;
  if constexpr (FaceT::nodes == 3) {  // finite kinematics only (setup)
    *res = finite_contact<FaceT>(e, own, spec_.law, *s.mesh, spec_.contact_gauss, lin, sink, points);
  } else if (spec_.kinematics == element::Kinematics::small) {
    *res = element::linear_face_contact<FaceT>(e.X, e.x, spec_.law, face_pairs_[i],
                                               *reference_surfaces_.at(face.contact->neighbour), *s.mesh,
                                               spec_.contact_gauss, lin, sink, points);
  } else {
    *res = finite_contact<FaceT>(e, own, spec_.law, *s.mesh, spec_.contact_gauss, lin, sink, points);
  }
  PetscCall(coupling.error);
  PetscFunctionReturn(0);
}

// A 3-node edge's loads go to its ends (the output samples the vertices): each end its own force,
// half the middle's and half the area, so the sampled traction keeps the face's total.
template <class FaceT, class Dofs>
void Problem::add_face_output(const Request& q, const Face& face, const Dofs& e, const element::FaceContact<FaceT>& res) const {
  constexpr int ends = FaceT::nodes == 3 ? 2 : FaceT::nodes, D = FaceT::dim;
  if (q.contact_force)
    for (int a = 0; a < ends; ++a)
      for (int c = 0; c < D; ++c) {
        double f = res.force(a * D + c);
        if constexpr (FaceT::nodes == 3) f += 0.5 * res.force(2 * D + c);
        (*q.contact_force)[e.dof[a * D + c]] += f;
      }
  if (q.contact_area) {
    const double area = face_area<FaceT>(e.x);
    for (int a = 0; a < ends; ++a) (*q.contact_area)[face.nodes[a]] += area / ends;
  }
}

// The BF contact term (E3, E5): every cell of a contact body within the law's cut-off of its
// neighbour integrates the body force through its volume.
template <int D>
PetscErrorCode Problem::assemble_body_force(const Request& q, const PetscScalar* xl, PetscScalar* rl) {
  using CellT = typename KernelsOf<D>::Cell;
  constexpr int npc = CellT::nodes, nd = CellT::ndof;
  PetscFunctionBeginUser;
  const element::Linearise lin = q.J ? element::Linearise::yes : element::Linearise::no;
  for (const ContactSpec& cs : spec_.contacts)
    for (const mesh::PlexCell& cell : cells_) {
      if (cell.body != cs.body) continue;
      ElementDofs<D, npc> e;
      dofs_.element<D, npc>(first<npc>(cell.nodes), xl, &e);
      element::BodyContact<CellT> res;
      if (cs.obstacle) {
        if (!element::cell_within<CellT>(e.x, *cs.obstacle, spec_.law.cutoff)) continue;
        res = element::body_contact<CellT>(e.x, own_dilatation<CellT>(e), spec_.law, *cs.obstacle, spec_.body_gauss, lin);
      } else {
        const GatheredSurface& s = neighbours_.surface(cs.neighbour);
        if (!element::cell_within<CellT>(e.x, *s.mesh, spec_.law.cutoff)) continue;
        CouplingToMatrix<nd, typename CellT::Face> coupling(q.J, e.gidx, s, q.col_u);
        res = element::body_contact<CellT>(e.x, own_dilatation<CellT>(e), spec_.law, *s.mesh, spec_.body_gauss, lin,
                                           q.J ? &coupling : nullptr);
        PetscCall(coupling.error);
      }
      bool added;
      PetscCall(add_interaction<nd>(q, e, res, cs.body, rl, &added));
    }
  PetscFunctionReturn(0);
}

template <class CellT, class Dofs>
element::CellDilatation<CellT> Problem::own_dilatation(const Dofs& e) const {
  if (!current_densities()) return {};
  return element::mean_dilatation(e.X, e.x);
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
  if (dofs_.order() == 2) {  // SF only (setup)
    PetscCall(assemble_bulk<Q2Kernels>(q, xl, rl));
    PetscCall(assemble_contact<Q2Kernels>(q, xl, rl));
  } else if (dim_ == 2) {
    PetscCall(assemble_bulk<KernelsOf<2>>(q, xl, rl));
    PetscCall(assemble_contact<KernelsOf<2>>(q, xl, rl));
    if (bf) PetscCall(assemble_body_force<2>(q, xl, rl));
  } else {
    PetscCall(assemble_bulk<KernelsOf<3>>(q, xl, rl));
    PetscCall(assemble_contact<KernelsOf<3>>(q, xl, rl));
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

PetscErrorCode Problem::residual(Vec x, double u, Vec r, bool* domain_error) {
  const LogEvents* events;
  PetscFunctionBeginUser;
  PetscCall(log_events(&events));
  PetscCall(PetscLogEventBegin(events->residual, 0, 0, 0, 0));
  PetscCall(prepare(x, u));
  Request q;
  q.r = r;
  q.domain_error = domain_error;
  PetscCall(assemble(q));
  PetscCall(PetscLogEventEnd(events->residual, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::jacobian(Vec x, double u, Mat J, PetscInt col_u, bool* domain_error) {
  const LogEvents* events;
  PetscFunctionBeginUser;
  PetscCall(log_events(&events));
  PetscCall(PetscLogEventBegin(events->jacobian, 0, 0, 0, 0));
  PetscCall(prepare(x, u));
  Request q;
  q.J = J;
  q.col_u = col_u;
  q.domain_error = domain_error;
  PetscCall(assemble(q));
  PetscCall(PetscLogEventEnd(events->jacobian, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::pattern(Vec x, double u, Mat prealloc, PetscInt col_u) {
  bool ignored = false;
  return jacobian(x, u, prealloc, col_u, &ignored);
}

// One pass at (x, u) that also collects the tractions on q.sample_body; *all: every rank's.
PetscErrorCode Problem::sample_profile(Vec x, double u, Request q, std::vector<PressureSample>* all) {
  bool ignored = false;
  std::vector<PressureSample> mine;
  PetscFunctionBeginUser;
  PetscCall(prepare(x, u));
  q.domain_error = &ignored;
  q.samples = &mine;
  PetscCall(assemble(q));
  PetscCall(gather_samples(comm(), mine, all));
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::observe(Vec x, double u, Observation* obs) {
  Vec3 force = Vec3::Zero(), total;
  std::vector<PressureSample> all;
  PetscFunctionBeginUser;
  Request q;
  q.load_force = &force;
  q.sample_body = spec_.load_body;
  PetscCall(sample_profile(x, u, q, &all));
  PetscCallMPI(MPI_Allreduce(force.data(), total.data(), 3, MPI_DOUBLE, MPI_SUM, comm()));
  obs->P = spec_.load_direction.dot(total);
  obs->a = contact_radius(all);
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::pressure_profile(Vec x, double u, int body, std::vector<PressureSample>* out) {
  const LogEvents* events;
  PetscFunctionBeginUser;
  PetscCall(log_events(&events));
  PetscCall(PetscLogEventBegin(events->output, 0, 0, 0, 0));
  Request q;
  q.sample_body = body;
  PetscCall(sample_profile(x, u, q, out));
  PetscCall(PetscLogEventEnd(events->output, 0, 0, 0, 0));
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::contact_loads(Vec x, double u, std::vector<double>* force, std::vector<double>* area) {
  bool ignored = false;
  PetscFunctionBeginUser;
  PetscCall(prepare(x, u));
  force->assign(dofs_.local_size(), 0.0);
  area->assign(dofs_.num_nodes(), 0.0);
  Request q;
  q.domain_error = &ignored;
  q.contact_force = force;
  q.contact_area = area;
  PetscCall(assemble(q));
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
  for (const mesh::PlexCell& cell : cells_)
    for (PetscInt v : cell.nodes)
      for (int c = 0; c < dim_ && v >= 0; ++c) {
        const double g = dofs_.drive(dofs_.offset(v) + c);
        hi[3 * (cell.body - 1) + c] = std::max(hi[3 * (cell.body - 1) + c], g);
        lo[3 * (cell.body - 1) + c] = std::min(lo[3 * (cell.body - 1) + c], g);
      }
  PetscCallMPI(MPI_Allreduce(hi.data(), ghi.data(), 3 * nb, MPI_DOUBLE, MPI_MAX, comm()));
  PetscCallMPI(MPI_Allreduce(lo.data(), glo.data(), 3 * nb, MPI_DOUBLE, MPI_MIN, comm()));
  PetscCall(VecZeroEntries(x_local_));
  PetscCall(VecGetArray(x_local_, &xl));
  for (const mesh::PlexCell& cell : cells_)
    for (PetscInt v : cell.nodes)
      for (int c = 0; c < dim_ && v >= 0; ++c) {
        const int k = 3 * (cell.body - 1) + c;
        xl[dofs_.offset(v) + c] = u * (ghi[k] > 0 ? ghi[k] : glo[k]);
      }
  PetscCall(VecRestoreArray(x_local_, &xl));
  PetscCall(DMLocalToGlobal(dm_, x_local_, INSERT_VALUES, x));
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::metric_weights(Vec w) {
  std::vector<PetscInt> vertices;
  PetscFunctionBeginUser;
  for (const Face& f : faces_) vertices.insert(vertices.end(), f.nodes.begin(), f.nodes.begin() + face_nodes());
  PetscCall(contact_metric_weights(dm_, dofs_, vertices, w));
  PetscFunctionReturn(0);
}

PetscErrorCode Problem::near_nullspace(MatNullSpace* space) {
  PetscFunctionBeginUser;
  PetscCall(rigid_body_modes(dm_, dofs_, space));
  PetscFunctionReturn(0);
}

PetscErrorCode make_problem(MPI_Comm comm, const mesh::CellMesh& mesh, mesh::Partitioner partitioner, ProblemSpec spec,
                            std::unique_ptr<Problem>* problem) {
  OwnedDM dm;
  PetscFunctionBeginUser;
  PetscCall(mesh::create_plex(comm, mesh, partitioner, dm.address()));
  *problem = std::make_unique<Problem>(dm, std::move(spec));
  PetscCall(dm.destroy());
  PetscCall((*problem)->setup());
  PetscFunctionReturn(0);
}

}  // namespace cgc::assembly
