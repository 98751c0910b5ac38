#pragma once
// Contact face elements of the surface-force (SF) formulation (MODEL.md §2, E5, E6): the element
// contact force f_c = - int_{Gamma_e} N^T t_k cos(alpha) da with t_k = T(r) n_p (E4), evaluated on
// the element's parameter domain through cos(alpha) da = -n_p . A dxi (deta), A the current area
// vector; its tangent d f_c / d x_e and, against a deformable neighbour, the coupling d f_c / d y
// with the nodes of each neighbour element that holds a projection point.
// With the current densities (MODEL.md §1) t_k carries 1/(J_k J_l): J_k the mean dilatation of
// the face's own cell (dilatation.hpp), given by the caller with its gradient (for the Q2P1 ring's
// edge also pointwise, its projected dilatation: the AxisymEdge3 overload); J_l that of the
// neighbour's cell under the projection point (NeighbourSurface::dilatation; 1 for a rigid
// obstacle or a surface without cells). The tangent then also has d f_c / d x over the face's
// cell through J_k, and the coupling d f_c / d y over the neighbour's cell through J_l.
// f_c is the term added to the residual: residual = f_int - f_ext + f_c.
#include <array>

#include <Eigen/Dense>

#include "cgc/element/coupling.hpp"
#include "cgc/element/dilatation.hpp"
#include "cgc/element/q2p1.hpp"
#include "cgc/model/law.hpp"
#include "cgc/model/obstacle.hpp"
#include "cgc/element/surface.hpp"

namespace cgc::element {

// 3D bilinear quadrilateral face: nodes counterclockwise seen from outside the body, outward
// normal along a_xi x a_eta, area vector A = a_xi x a_eta; 3 dofs (x, y, z) per node. Its cell
// is a hexahedron (8 nodes, 24 dofs).
struct QuadFace {
  static constexpr int nodes = 4, dim = 3, ndof = 12;
  static constexpr int cell_nodes = 8, cell_ndof = 24;
  static constexpr SurfaceKind neighbour_kind = SurfaceKind::quad3d;
  // A projection onto a neighbour quad depends on its 4 nodes (surface.hpp).
  static constexpr int neighbour_nodes = 4, neighbour_ndof = 12;
  using Nodes = Eigen::Matrix<double, 3, 4>;  // column a: current position of node a
};

// Axisymmetric 2-node edge in the (r, z) half-plane: body on the left walking from node 0 to node 1,
// outward normal (t_z, -t_r)/|t|, area vector A = 2 pi r_x (t_z, -t_r) per unit xi; 2 dofs (r, z)
// per node. Points meet the obstacle embedded as (r, 0, z) (see surface.hpp). Its cell is an
// axisymmetric quadrilateral (4 nodes, 8 dofs).
struct AxisymEdge {
  static constexpr int nodes = 2, dim = 2, ndof = 4;
  static constexpr int cell_nodes = 4, cell_ndof = 8;
  static constexpr SurfaceKind neighbour_kind = SurfaceKind::axisymmetric;
  // A projection onto a neighbour segment depends on its 2 nodes and, along the normal field
  // (normal_field.hpp), on the nodes before and after it: the stencil (a, b, p, q).
  static constexpr int neighbour_nodes = 4, neighbour_ndof = 8;
  using Nodes = Eigen::Matrix<double, 2, 2>;  // column a: (r, z) of node a
};

// Axisymmetric 3-node quadratic edge, the contact face of the second-order ring (Q2P1, q2p1.hpp):
// nodes (end 0, end 1, middle), body on the left walking from end 0 to end 1 as AxisymEdge's;
// xi in [-1, 1] with end 0 at -1, end 1 at +1 and the middle at 0 (shape_q2.hpp's QuadraticEdge).
// Position, tangent t = dx/dxi and area vector A = 2 pi r(xi) (t_z, -t_r) vary along the curved
// edge; 2 dofs (r, z) per node. Its cell is the 9-node ring (18 dofs). A deformable neighbour is
// of order 2 too: its curved 3-node segments (surface.hpp), onto which a point projects along
// the normal field; the projection depends on the segment's stencil (a, b, m, p, q:
// normal_field.hpp's CurvedFieldSegment), and the cells under the segments are 9-node rings.
struct AxisymEdge3 {
  static constexpr int nodes = 3, dim = 2, ndof = 6;
  static constexpr int cell_nodes = 9, cell_ndof = 18;
  static constexpr SurfaceKind neighbour_kind = SurfaceKind::axisymmetric;
  static constexpr int neighbour_nodes = 5, neighbour_ndof = 10;
  using Nodes = Eigen::Matrix<double, 2, 3>;  // column a: (r, z) of node a
};

// Gauss-Legendre points per direction: accepted range and default (see bench/contact.cpp).
constexpr int max_contact_gauss = 32;
constexpr int default_contact_gauss = 6;

enum class Linearise { no, yes };

template <class Face>
struct FaceContact {
  using Vector = Eigen::Matrix<double, Face::ndof, 1>;
  using Matrix = Eigen::Matrix<double, Face::ndof, Face::ndof>;
  Vector force = Vector::Zero();    // f_c (E6), dofs node-major
  Matrix tangent = Matrix::Zero();  // d f_c / d x_e (zero unless Linearise::yes)
  // d f_c / d x over the dofs of the face's cell through J_k (zero unless Linearise::yes); the
  // whole tangent in the cell's dofs is this plus `tangent` in the face's columns.
  Eigen::Matrix<double, Face::ndof, Face::cell_ndof> cell_tangent =
      Eigen::Matrix<double, Face::ndof, Face::cell_ndof>::Zero();
  // int t_k cos(alpha) da, the force on this face from the neighbour (axisymmetric: components
  // (r, 0, z) integrated around the ring; only z is a net force).
  Vec3 total_force = Vec3::Zero();
  double normal_force = 0;  // int T(r) / (J_k J_l) cos(alpha) da: positive when repulsive
  int active_points = 0;    // quadrature points inside the law's cut-off
};

// One quadrature point inside the cut-off, for output of the contact pressure.
struct ContactPoint {
  Vec3 x;           // current position (axisymmetric: (r, 0, z))
  double r;         // signed distance to the neighbour
  double traction;  // T(r) / (J_k J_l), the contact pressure (positive: repulsive)
  Vec3 n_p;         // neighbour's normal at the projection point
  double area;      // its share of the face: weight * cos(alpha) da (axisymmetric: incl. 2 pi r)
};

class PointSink {
public:
  virtual ~PointSink() = default;
  virtual void add(const ContactPoint& point) = 0;
};

// Receives d f_c / d y, one block per neighbour element (coupling.hpp): rows the face's dofs.
template <class Face>
using FaceCouplingSink = CouplingSink<Face::ndof, Face>;

// The dilatation J_k of the face's cell with its gradient in that cell's dofs.
template <class Face>
using FaceCellDilatation = Dilatation<Face::cell_ndof>;

// Contact of face x of a cell with dilatation `own` against a rigid obstacle (its derivatives in
// the obstacle's position are not part of the tangent). n_gauss in [1, max_contact_gauss] per
// direction; throws otherwise.
template <class Face>
FaceContact<Face> face_contact(const typename Face::Nodes& x, const FaceCellDilatation<Face>& own,
                               const model::InteractionLaw& law, const model::RigidObstacle& obstacle, int n_gauss,
                               Linearise linearise, PointSink* points = nullptr);

// Contact of face x of a cell with dilatation `own` against a deformable neighbour surface of
// matching kind; with Linearise::yes the coupling blocks go to `coupling` (if given).
template <class Face>
FaceContact<Face> face_contact(const typename Face::Nodes& x, const FaceCellDilatation<Face>& own,
                               const model::InteractionLaw& law, const NeighbourSurface& neighbour, int n_gauss,
                               Linearise linearise, FaceCouplingSink<Face>* coupling = nullptr,
                               PointSink* points = nullptr);

// Contact of the 3-node face x of a Q2P1 ring against a rigid obstacle, with J_k the ring's
// projected dilatation theta (q2p1.hpp) at each quadrature point: J_k = theta(X(xi)), X(xi) the
// point's reference position on the face's reference nodes X (the cell's reference nodes of this
// edge, in the face's order), the traction divided by it there, and the tangent's own-density term
// per point, d f_point / d x_cell = -f_point dtheta(X(xi))^T / theta(X(xi)), in cell_tangent.
// Why pointwise: a density constant over the cell (the overload above with the mean dilatation)
// is a first-order approximation of the current density, which limits the pull-off of a second-
// order discretisation to first-order convergence (docs/validation.md, "Q2P1 in the scenes");
// theta is the ring's own P1 dilatation, exact wherever det F is linear in the reference
// position. Same n_gauss range, throws and outputs as the overload above.
FaceContact<AxisymEdge3> face_contact(const AxisymEdge3::Nodes& X, const AxisymEdge3::Nodes& x,
                                      const ProjectedDilatation& own, const model::InteractionLaw& law,
                                      const model::RigidObstacle& obstacle, int n_gauss, Linearise linearise,
                                      PointSink* points = nullptr);

// The same against a deformable neighbour surface of order 2 (AxisymEdge3 above); J_l is the
// neighbour's (NeighbourSurface::density_at). Throws std::invalid_argument unless the surface is
// an axisymmetric one of order 2.
FaceContact<AxisymEdge3> face_contact(const AxisymEdge3::Nodes& X, const AxisymEdge3::Nodes& x,
                                      const ProjectedDilatation& own, const model::InteractionLaw& law,
                                      const NeighbourSurface& neighbour, int n_gauss, Linearise linearise,
                                      FaceCouplingSink<AxisymEdge3>* coupling = nullptr, PointSink* points = nullptr);

// The same for a face of a body at its reference density (J_k = 1).
template <class Face>
FaceContact<Face> face_contact(const typename Face::Nodes& x, const model::InteractionLaw& law,
                               const model::RigidObstacle& obstacle, int n_gauss, Linearise linearise,
                               PointSink* points = nullptr) {
  return face_contact<Face>(x, FaceCellDilatation<Face>{}, law, obstacle, n_gauss, linearise, points);
}
template <class Face>
FaceContact<Face> face_contact(const typename Face::Nodes& x, const model::InteractionLaw& law,
                               const NeighbourSurface& neighbour, int n_gauss, Linearise linearise,
                               FaceCouplingSink<Face>* coupling = nullptr, PointSink* points = nullptr) {
  return face_contact<Face>(x, FaceCellDilatation<Face>{}, law, neighbour, n_gauss, linearise, coupling, points);
}

extern template FaceContact<QuadFace> face_contact<QuadFace>(const QuadFace::Nodes&, const FaceCellDilatation<QuadFace>&,
                                                             const model::InteractionLaw&, const model::RigidObstacle&,
                                                             int, Linearise, PointSink*);
extern template FaceContact<AxisymEdge> face_contact<AxisymEdge>(const AxisymEdge::Nodes&,
                                                                 const FaceCellDilatation<AxisymEdge>&,
                                                                 const model::InteractionLaw&,
                                                                 const model::RigidObstacle&, int, Linearise, PointSink*);
extern template FaceContact<AxisymEdge3> face_contact<AxisymEdge3>(const AxisymEdge3::Nodes&,
                                                                   const FaceCellDilatation<AxisymEdge3>&,
                                                                   const model::InteractionLaw&,
                                                                   const model::RigidObstacle&, int, Linearise,
                                                                   PointSink*);
extern template FaceContact<QuadFace> face_contact<QuadFace>(const QuadFace::Nodes&, const FaceCellDilatation<QuadFace>&,
                                                             const model::InteractionLaw&, const NeighbourSurface&, int,
                                                             Linearise, FaceCouplingSink<QuadFace>*, PointSink*);
extern template FaceContact<AxisymEdge> face_contact<AxisymEdge>(const AxisymEdge::Nodes&,
                                                                 const FaceCellDilatation<AxisymEdge>&,
                                                                 const model::InteractionLaw&, const NeighbourSurface&,
                                                                 int, Linearise, FaceCouplingSink<AxisymEdge>*,
                                                                 PointSink*);
extern template FaceContact<AxisymEdge3> face_contact<AxisymEdge3>(const AxisymEdge3::Nodes&,
                                                                   const FaceCellDilatation<AxisymEdge3>&,
                                                                   const model::InteractionLaw&,
                                                                   const NeighbourSurface&, int, Linearise,
                                                                   FaceCouplingSink<AxisymEdge3>*, PointSink*);

}  // namespace cgc::element
