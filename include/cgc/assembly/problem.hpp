#pragma once
// The assembler of a scene on a distributed DMPlex (labels from plex.hpp): Q1P0 bulk elements
// (or, on an axisymmetric mesh of order 2, Q2P1 rings with 3-node contact edges) over the cells of each body and the contact term (E5), SF over the contact faces (E4) or BF
// over the cells near the surface (E3), against a rigid obstacle or a deformable neighbour
// body whose surface every rank sees (neighbour_exchange.hpp). Implements the
// EquilibriumSystem the path controller drives, with x laid out by a DofMap. Output sampling
// (the whole mesh with its fields) is field_sampler.hpp; the path's solver aids solver_aids.hpp.
#include <petscdmplex.h>

#include <map>
#include <memory>
#include <vector>

#include "cgc/assembly/dof_map.hpp"
#include "cgc/assembly/neighbour_exchange.hpp"
#include "cgc/assembly/pressure_profile.hpp"
#include "cgc/assembly/system.hpp"
#include "cgc/core/owned.hpp"
#include "cgc/element/bodyforce.hpp"
#include "cgc/element/contact.hpp"
#include "cgc/element/linear_contact.hpp"
#include "cgc/element/q1p0.hpp"
#include "cgc/mesh/cell_mesh.hpp"
#include "cgc/mesh/plex.hpp"
#include "cgc/model/law.hpp"
#include "cgc/model/material.hpp"
#include "cgc/model/obstacle.hpp"

namespace cgc::assembly {

struct ContactSpec {
  int body = 0;       // the faces of this body carry the traction
  int neighbour = 0;  // body id of the deformable neighbour, or 0 with `obstacle`
  std::shared_ptr<const model::RigidObstacle> obstacle;
};

// Surface-force (E4 over the contact faces) or body-force (E3 over the cells near the surface)
// formulation of the contact term (E5).
enum class Formulation { SF, BF };

// The molecular densities in the contact term (MODEL.md §1): the current ones beta_k = beta_0k /
// J_k, the traction (SF) and the body force (BF) divided by J_k J_l with J the mean dilatation of
// the cells on either side (element/dilatation.hpp); or the reference ones (J = 1), the
// variant kept to measure what the densities change. Small kinematics (the linear theory) always
// takes the reference densities.
enum class Densities { current, reference };

struct ProblemSpec {
  std::vector<model::NeoHookean> materials;  // material of body id b at index b - 1
  element::Kinematics kinematics = element::Kinematics::finite;
  model::InteractionLaw law;
  int contact_gauss = element::default_contact_gauss;
  Formulation formulation = Formulation::SF;
  int body_gauss = element::default_body_gauss;  // BF: Gauss points per direction in a cell
  Densities densities = Densities::current;
  // Finite kinematics against a deformable axisymmetric neighbour: the closest point or the
  // normal field (element/normal_field.hpp); small kinematics pairs on the reference surface.
  element::NeighbourProjection projection = element::NeighbourProjection::closest_point;
  std::vector<ContactSpec> contacts;
  int load_body = 1;                // P is the contact force on this body ...
  Vec3 load_direction{0, 0, 1};     // ... along this direction (with any symmetry factor)
};

class Problem : public EquilibriumSystem {
public:
  Problem(DM dm, ProblemSpec spec);  // takes a reference to dm
  Problem(const Problem&) = delete;
  Problem& operator=(const Problem&) = delete;

  PetscErrorCode setup();

  MPI_Comm comm() const override;
  Vec template_vector() const override { return dofs_.template_vector(); }
  PetscErrorCode initial_guess(double u, Vec x) override;
  PetscErrorCode residual(Vec x, double u, Vec r, bool* domain_error) override;
  PetscErrorCode jacobian(Vec x, double u, Mat J, PetscInt col_u, bool* domain_error) override;
  PetscErrorCode pattern(Vec x, double u, Mat prealloc, PetscInt col_u) override;
  PetscErrorCode metric_weights(Vec w) override;
  PetscErrorCode observe(Vec x, double u, Observation* obs) override;
  PetscErrorCode near_nullspace(MatNullSpace* space) override;

  // The contact tractions on `body`'s faces at (x, u), sorted by radius, on every rank (the
  // profile whose sign change observe() reports as the contact radius).
  PetscErrorCode pressure_profile(Vec x, double u, int body, std::vector<PressureSample>* out);
  // The full displacement (constrained dofs included) as a local vector of the DM.
  PetscErrorCode local_displacement(Vec x, double u, Vec local);
  // At (x, u), for output: per local dof the contact force of the SF faces (the residual term
  // -int N t da), per local vertex its share of those faces' current area (axisymmetric: of
  // their rings).
  PetscErrorCode contact_loads(Vec x, double u, std::vector<double>* force, std::vector<double>* area);

  DM dm() const { return dm_; }
  const ProblemSpec& spec() const { return spec_; }
  const DofMap& dofs() const { return dofs_; }
  const std::vector<mesh::PlexCell>& cells() const { return cells_; }
  PetscInt global_dofs() const { return dofs_.global_dofs(); }
  // Per free dof of x on this rank: the key of DofMap::dof_positions (the checkpoint's).
  std::vector<double> dof_positions() const { return dofs_.dof_positions(); }

private:
  struct Face {
    int body;
    std::array<PetscInt, 4> nodes;  // local node numbers, outward-oriented (order 2: ends, middle)
    int cell;                       // the cell it bounds, index in cells_
    const ContactSpec* contact;
  };
  // What one pass over the cells and contact faces produces; null members are skipped.
  struct Request {
    Vec r = nullptr;                             // residual (global)
    Mat J = nullptr;                             // Jacobian, with dR/du in column col_u
    PetscInt col_u = -1;
    bool* domain_error = nullptr;
    Vec3* load_force = nullptr;                  // contact force on load_body (this rank)
    std::vector<PressureSample>* samples = nullptr;  // tractions on sample_body (this rank)
    int sample_body = 0;
    std::vector<double>* contact_force = nullptr;  // per local dof, SF faces
    std::vector<double>* contact_area = nullptr;   // per local vertex, SF faces
  };

  // Whether the contact term divides by J_k J_l: the current densities, with finite kinematics.
  bool current_densities() const;
  PetscErrorCode build_cells();
  PetscErrorCode build_faces();
  int face_nodes() const;  // per contact face: 2 (segment), 3 (order 2), 4 (quadrilateral)
  PetscErrorCode fill_local(Vec x, double u);
  PetscErrorCode prepare(Vec x, double u);
  PetscErrorCode assemble(const Request& q);
  PetscErrorCode sample_profile(Vec x, double u, Request q, std::vector<PressureSample>* all);
  // Over the kernels K of the mesh's kind (element_matrix.hpp: KernelsOf<D>, Q2Kernels).
  template <class K>
  PetscErrorCode assemble_bulk(const Request& q, const PetscScalar* xl, PetscScalar* rl);
  template <class K>
  PetscErrorCode assemble_contact(const Request& q, const PetscScalar* xl, PetscScalar* rl);
  // Face i's contact force by the kinematics' kernel (finite: E6 on the current surfaces;
  // small: the linear theory, linear_contact.hpp). `own`: the face's own density with finite
  // kinematics and the current densities, its cell's mean dilatation (FaceCellDilatation) or, at
  // order 2, its projected dilatation (element::ProjectedDilatation), taken pointwise.
  template <class FaceT, class Dofs, class Own>
  PetscErrorCode face_force(std::size_t i, const Dofs& e, const Own& own, const Request& q, element::Linearise lin,
                            element::PointSink* points, element::FaceContact<FaceT>* res);
  // The same against the face's deformable neighbour.
  template <class FaceT, class Dofs, class Own>
  PetscErrorCode neighbour_face_force(std::size_t i, const Dofs& e, const Own& own, const Request& q,
                                      element::Linearise lin, element::PointSink* points,
                                      element::FaceContact<FaceT>* res);
  // -kinematics small: each contact face's quadrature points paired along the load axis with
  // the neighbour's reference surface, once (the pairing of the linear theory never changes).
  template <int D>
  PetscErrorCode pair_faces();
  template <int D>
  PetscErrorCode assemble_body_force(const Request& q, const PetscScalar* xl, PetscScalar* rl);
  // The contact force and area of an SF face for output (Request::contact_force, contact_area).
  template <class FaceT, class Dofs>
  void add_face_output(const Request& q, const Face& face, const Dofs& e, const element::FaceContact<FaceT>& res) const;
  // The BF cell's J_k (J = 1 with the reference densities).
  template <class CellT, class Dofs>
  element::CellDilatation<CellT> own_dilatation(const Dofs& e) const;
  // An interaction element's (SF face or BF cell of `body`) force and tangent into the residual,
  // the Jacobian and the load; a state the law cannot represent is a domain error instead
  // (*added false).
  template <int N, class Dofs, class Result>
  PetscErrorCode add_interaction(const Request& q, const Dofs& e, const Result& res, int body, PetscScalar* rl,
                                 bool* added) const;

  OwnedDM dm_;
  ProblemSpec spec_;
  int dim_ = 0;
  DofMap dofs_;
  OwnedVec x_local_, r_local_;  // the current displacement and residual, local layout
  std::vector<mesh::PlexCell> cells_;
  std::vector<Face> faces_;
  NeighbourExchange neighbours_;
  // -kinematics small: the neighbours' reference surfaces (by body) and each face's pairs.
  std::map<int, std::unique_ptr<element::NeighbourSurface>> reference_surfaces_;
  std::vector<std::vector<element::AxialPair>> face_pairs_;
};

// The usual way in: `mesh` (read on rank 0) distributed by `partitioner`, assembled with
// `spec`, set up.
PetscErrorCode make_problem(MPI_Comm comm, const mesh::CellMesh& mesh, mesh::Partitioner partitioner, ProblemSpec spec,
                            std::unique_ptr<Problem>* problem);

}  // namespace cgc::assembly
