#pragma once
// Assembly of a scene on a distributed DMPlex (labels from plex.hpp): Q1P0 bulk elements over
// the cells of each body and SF contact elements over the contact faces, against a rigid
// obstacle or a deformable neighbour body whose surface is gathered from all ranks at every
// evaluation. Implements the EquilibriumSystem the path controller drives.
#include <petscdmplex.h>

#include <memory>
#include <vector>

#include "cgc/element/bodyforce.hpp"
#include "cgc/element/contact.hpp"
#include "cgc/element/q1p0.hpp"
#include "cgc/io/fields.hpp"
#include "cgc/model/law.hpp"
#include "cgc/model/material.hpp"
#include "cgc/scene/scene_mesh.hpp"
#include "cgc/model/obstacle.hpp"
#include "cgc/mesh/plex.hpp"
#include "cgc/assembly/system.hpp"

namespace cgc::assembly {

template <int D, int N>
struct ElementDofs;  // one element's dofs and positions (src/problem.cpp)

struct ContactSpec {
  int body = 0;       // the faces of this body carry the traction
  int neighbour = 0;  // body id of the deformable neighbour, or 0 with `obstacle`
  std::shared_ptr<const model::RigidObstacle> obstacle;
};

// Surface-force (E4 over the contact faces) or body-force (E3 over the cells near the surface)
// formulation of the contact term (E5).
enum class Formulation { SF, BF };

struct ProblemSpec {
  std::vector<model::NeoHookean> materials;  // material of body id b at index b - 1
  element::Kinematics kinematics = element::Kinematics::finite;
  model::InteractionLaw law;
  int contact_gauss = element::default_contact_gauss;
  Formulation formulation = Formulation::SF;
  int body_gauss = element::default_body_gauss;  // BF: Gauss points per direction in a cell
  std::vector<ContactSpec> contacts;
  int load_body = 1;                // P is the contact force on this body ...
  Vec3 load_direction{0, 0, 1};     // ... along this direction (with any symmetry factor)
};

// The contact traction at one quadrature point, for output.
struct PressureSample {
  double radius;    // distance from the symmetry axis
  double traction;  // T(r) > 0 repulsive
};

class Problem : public EquilibriumSystem {
public:
  Problem(DM dm, ProblemSpec spec);  // takes a reference to dm
  ~Problem() override;
  Problem(const Problem&) = delete;
  Problem& operator=(const Problem&) = delete;

  PetscErrorCode setup();

  MPI_Comm comm() const override;
  Vec template_vector() const override { return x_template_; }
  PetscErrorCode initial_guess(double u, Vec x) override;
  PetscErrorCode residual(Vec x, double u, Vec r, bool* domain_error) override;
  PetscErrorCode jacobian(Vec x, double u, Mat J, PetscInt col_u, bool* domain_error) override;
  PetscErrorCode pattern(Vec x, double u, Mat prealloc, PetscInt col_u) override;
  PetscErrorCode metric_weights(Vec w) override;
  PetscErrorCode observe(Vec x, double u, Observation* obs) override;
  PetscErrorCode near_nullspace(MatNullSpace* space) override;

  // The contact tractions on `body`'s faces at (x, u), sorted by radius, on every rank.
  PetscErrorCode pressure_profile(Vec x, double u, int body, std::vector<PressureSample>* out);
  // The whole mesh at (x, u) on rank 0 (empty elsewhere), for output: current coordinates;
  // point fields displacement and contact_traction (the nodal contact force per tributary
  // area); cell fields cauchy_stress (9, row-major; axisymmetric order r, z, theta), sigma_z,
  // body and, if `radial_centre` is given, sigma_r (radial from that point, e.g. a tip).
  PetscErrorCode field_mesh(Vec x, double u, mesh::FieldMesh* out, const Vec3* radial_centre = nullptr);
  // The full displacement (constrained dofs included) as a local vector of the DM.
  PetscErrorCode local_displacement(Vec x, double u, Vec local);
  DM dm() const { return dm_; }
  PetscInt global_dofs() const;
  // Per free dof of x on this rank, in x's local order: the reference position of its node
  // (x, y, z; z = 0 in 2D) and its component, 4 values each. A dof's key whatever the partition.
  std::vector<double> dof_positions() const;

private:
  struct Cell;
  struct Face;
  struct Surface;
  struct Workspace;

  PetscErrorCode build_section();
  PetscErrorCode build_dof_tables();
  PetscErrorCode build_cells();
  PetscErrorCode build_faces();
  PetscErrorCode build_surfaces();
  // What one pass over the cells and contact faces produces; null members are skipped.
  struct Request {
    Vec r = nullptr;                             // residual (global)
    Mat J = nullptr;                             // Jacobian, with dR/du in column col_u
    PetscInt col_u = -1;
    bool* domain_error = nullptr;
    Vec3* load_force = nullptr;                  // contact force on load_body (this rank)
    std::vector<PressureSample>* samples = nullptr;  // tractions on sample_body (this rank)
    int sample_body = 0;
    std::vector<double>* nodal_contact = nullptr;  // per local dof: contact force; per vertex: area
  };
  PetscErrorCode fill_local(Vec x, double u);
  PetscErrorCode update_surfaces();
  PetscErrorCode gather_positions(Surface& s, const PetscScalar* displacement);
  template <int D, int N>
  void gather(const std::array<PetscInt, N>& nodes, const PetscScalar* xl, ElementDofs<D, N>* e) const;
  template <class FaceT>
  void add_nodal_contact(const typename FaceT::Nodes& x, const std::array<PetscInt, FaceT::ndof>& dof,
                         const Eigen::Matrix<double, FaceT::ndof, 1>& force, const std::array<PetscInt, 4>& nodes,
                         std::vector<double>* out) const;
  void assemble_field_mesh(const std::vector<double>& verts, const std::vector<double>& contact,
                           const std::vector<double>& cells, bool radial, mesh::FieldMesh* out) const;
  template <int D>
  PetscErrorCode cell_stresses(const PetscScalar* xl, std::vector<Mat3>* sigma) const;
  PetscErrorCode prepare(Vec x, double u);
  PetscErrorCode assemble(const Request& q);
  template <int D>
  PetscErrorCode assemble_bulk(const Request& q, const PetscScalar* xl, PetscScalar* rl);
  template <int D>
  PetscErrorCode assemble_contact(const Request& q, const PetscScalar* xl, PetscScalar* rl);
  template <int D>
  PetscErrorCode assemble_body_force(const Request& q, const PetscScalar* xl, PetscScalar* rl);

  DM dm_;
  ProblemSpec spec_;
  int dim_ = 0;
  Vec x_template_ = nullptr, x_local_ = nullptr, r_local_ = nullptr;
  std::vector<PetscInt> node_offset_;   // local vertex index -> offset in the local vector
  std::vector<PetscInt> dof_global_;    // local dof -> global index, -1 where constrained
  std::vector<double> dof_drive_;       // local dof -> d(value)/du for constrained dofs
  std::vector<double> reference_;       // local dof -> reference coordinate
  std::vector<PetscInt> driven_dofs_;   // local dofs with a prescribed value
  std::vector<Cell> cells_;
  std::vector<Face> faces_;
  std::vector<std::unique_ptr<Surface>> surfaces_;  // neighbour surfaces, by body id - 1
};

// The usual way in: `mesh` (read on rank 0) distributed by `partitioner`, assembled with
// `spec`, set up.
PetscErrorCode make_problem(MPI_Comm comm, const mesh::CellMesh& mesh, mesh::Partitioner partitioner, ProblemSpec spec,
                            std::unique_ptr<Problem>* problem);

}  // namespace cgc::assembly
