#pragma once
// Contact elements of the body-force (BF) formulation (MODEL.md §1, E3, E5): for one bulk element
// Omega_e of body k, the element contact force
//   f_b = - int_{Omega_e} N^T B(r) n_p dv,   B = body_force(law, r) (E3, force per current volume),
// over the current volume dv = det(F) dV, which for both element kinds is the current
// configuration's own measure: hexahedron dv = det(dx/dxi) dxi; axisymmetric ring, with the hoop
// stretch r/R in F and dV = 2 pi R dA, dv = 2 pi r det(d(r, z)/dxi) dxi. Also its tangent
// d f_b / d x_e (through r(x), n_p(x) and dv) and, against a deformable neighbour, the coupling
// d f_b / d y with the nodes of each neighbour element that holds a projection point.
// With the current densities (MODEL.md §1) B carries 1/(J_k J_l): J_k the cell's own mean
// dilatation (dilatation.hpp), given by the caller with its gradient, so that the tangent gains
// d(1/J_k)/dx_e; J_l that of the neighbour's cell under the projection point (1 for a rigid
// obstacle or a surface without cells), whose derivative joins the coupling (coupling.hpp).
// f_b is added to the residual like the SF force f_c (contact.hpp): residual = f_int - f_ext + f_b.
#include <array>

#include <Eigen/Dense>

#include "cgc/element/contact.hpp"
#include "cgc/element/dilatation.hpp"
#include "cgc/element/q1p0.hpp"
#include "cgc/model/law.hpp"
#include "cgc/model/obstacle.hpp"
#include "cgc/element/surface.hpp"

namespace cgc::element {

// Trilinear hexahedron, nodes in the VTK order of shape.hpp, dofs [x0, y0, z0, x1, ...]; its
// neighbour is a quad3d surface (QuadFace elements, 12 dofs).
struct HexCell {
  static constexpr int nodes = 8, dim = 3, ndof = 24;
  using Nodes = HexCoords;
  using Face = QuadFace;
};

// Axisymmetric bilinear quadrilateral in (r, z), nodes counterclockwise as in shape.hpp, dofs
// [r0, z0, r1, ...]; the full 360-degree ring. Points meet the neighbour embedded as (r, 0, z);
// its neighbour is an axisymmetric surface (AxisymEdge elements, 4 dofs).
struct AxisymCell {
  static constexpr int nodes = 4, dim = 2, ndof = 8;
  using Nodes = AxisymCoords;
  using Face = AxisymEdge;
};

// Gauss-Legendre points per direction (the hexahedron uses n^3): the law varies over a fraction
// of r0 while elements are about r0, so the bulk rule of 2 is far too coarse; accepted range and
// default (convergence in tests/unit/test_bodyforce.cpp, cost in bench/bodyforce.cpp).
constexpr int max_body_gauss = 16;
constexpr int default_body_gauss = 6;

template <class Cell>
struct BodyContact {
  using Vector = Eigen::Matrix<double, Cell::ndof, 1>;
  using Matrix = Eigen::Matrix<double, Cell::ndof, Cell::ndof>;
  Vector force = Vector::Zero();    // f_b, dofs node-major
  Matrix tangent = Matrix::Zero();  // d f_b / d x_e (zero unless Linearise::yes)
  // int B n_p dv, the force on this element from the neighbour (axisymmetric: components
  // (r, 0, z) integrated around the ring; only z is a net force).
  Vec3 total_force = Vec3::Zero();
  double normal_force = 0;  // int B dv: positive when repulsive
  int active_points = 0;    // quadrature points inside the law's cut-off
};

// Receives d f_b / d y, one block per neighbour element (coupling.hpp): rows the cell's dofs.
template <class Cell>
using CellCouplingSink = CouplingSink<Cell::ndof, typename Cell::Face>;

// The cell's own dilatation J_k with its gradient in the cell's dofs.
template <class Cell>
using CellDilatation = Dilatation<Cell::ndof>;

// Body force on cell x with dilatation `own` from a rigid obstacle (its derivatives in the
// obstacle's position are not part of the tangent). n_gauss in [1, max_body_gauss] per
// direction; throws otherwise.
template <class Cell>
BodyContact<Cell> body_contact(const typename Cell::Nodes& x, const CellDilatation<Cell>& own,
                               const model::InteractionLaw& law, const model::RigidObstacle& obstacle, int n_gauss,
                               Linearise linearise);

// Body force on cell x with dilatation `own` from a deformable neighbour surface of matching
// kind; with Linearise::yes the coupling blocks go to `coupling` (if given).
template <class Cell>
BodyContact<Cell> body_contact(const typename Cell::Nodes& x, const CellDilatation<Cell>& own,
                               const model::InteractionLaw& law, const NeighbourSurface& neighbour, int n_gauss,
                               Linearise linearise, CellCouplingSink<Cell>* coupling = nullptr);

// The same for a cell of a body at its reference density (J_k = 1).
template <class Cell>
BodyContact<Cell> body_contact(const typename Cell::Nodes& x, const model::InteractionLaw& law,
                               const model::RigidObstacle& obstacle, int n_gauss, Linearise linearise) {
  return body_contact<Cell>(x, CellDilatation<Cell>{}, law, obstacle, n_gauss, linearise);
}
template <class Cell>
BodyContact<Cell> body_contact(const typename Cell::Nodes& x, const model::InteractionLaw& law,
                               const NeighbourSurface& neighbour, int n_gauss, Linearise linearise,
                               CellCouplingSink<Cell>* coupling = nullptr) {
  return body_contact<Cell>(x, CellDilatation<Cell>{}, law, neighbour, n_gauss, linearise, coupling);
}

// Cheap conservative test whether any point of cell x may lie within `distance` of the obstacle
// or surface (signed distance r < distance): false only if none does. One closest-point query at
// the centre of the nodes' bounding box, less the box's half-diagonal (r is 1-Lipschitz in x).
// The assembly's filter for body_contact with distance = law.cutoff.
template <class Cell>
bool cell_within(const typename Cell::Nodes& x, const model::RigidObstacle& obstacle, double distance);
template <class Cell>
bool cell_within(const typename Cell::Nodes& x, const NeighbourSurface& neighbour, double distance);

extern template BodyContact<HexCell> body_contact<HexCell>(const HexCell::Nodes&, const CellDilatation<HexCell>&,
                                                           const model::InteractionLaw&, const model::RigidObstacle&,
                                                           int, Linearise);
extern template BodyContact<AxisymCell> body_contact<AxisymCell>(const AxisymCell::Nodes&,
                                                                 const CellDilatation<AxisymCell>&,
                                                                 const model::InteractionLaw&,
                                                                 const model::RigidObstacle&, int, Linearise);
extern template BodyContact<HexCell> body_contact<HexCell>(const HexCell::Nodes&, const CellDilatation<HexCell>&,
                                                           const model::InteractionLaw&, const NeighbourSurface&, int,
                                                           Linearise, CellCouplingSink<HexCell>*);
extern template BodyContact<AxisymCell> body_contact<AxisymCell>(const AxisymCell::Nodes&,
                                                                 const CellDilatation<AxisymCell>&,
                                                                 const model::InteractionLaw&, const NeighbourSurface&,
                                                                 int, Linearise, CellCouplingSink<AxisymCell>*);
extern template bool cell_within<HexCell>(const HexCell::Nodes&, const model::RigidObstacle&, double);
extern template bool cell_within<AxisymCell>(const AxisymCell::Nodes&, const model::RigidObstacle&, double);
extern template bool cell_within<HexCell>(const HexCell::Nodes&, const NeighbourSurface&, double);
extern template bool cell_within<AxisymCell>(const AxisymCell::Nodes&, const NeighbourSurface&, double);

}  // namespace cgc::element
