#pragma once
// The discretised surface of a deformable neighbour body (MODEL.md §1-2): for a point x of body k,
// its projection onto the neighbour's surface (the closest point, or along the normal field of an
// axisymmetric surface: NeighbourProjection), the signed distance r and the normal n_p that
// enter the traction t_k = T(r) n_p (E4), with their derivatives in x and in the nodes the
// projection depends on (the coupling terms of the linearised E6).
//
// Element kinds and orientation:
//  - axisymmetric: straight 2-node segments in the (r, z) half-plane, nodes ordered so that the body
//    lies to the left walking from node 0 to node 1; outward normal n = (t_z, -t_r)/|t|. At order
//    2 curved 3-node segments (node 0, node 1, the middle: the quadratic edges of Q2P1 rings),
//    which project along the normal field only (normal_field.hpp's CurvedFieldSegment).
//    Points and vectors are embedded in 3D as (r, 0, z): the meridian plane y = 0 of a frame whose
//    z axis is the symmetry axis, so obstacles written for 3D scenes serve unchanged.
//  - quad3d: bilinear 4-node quadrilaterals, nodes counterclockwise seen from outside (local
//    coordinates (xi, eta) in [-1, 1]^2, node order (-1,-1), (1,-1), (1,1), (-1,1)); outward
//    normal along a_xi x a_eta.
// The geometry on one element (r, n_p and their derivatives) is projection.hpp's (closest point)
// and normal_field.hpp's; this class finds the element, by a search in a tree of the elements'
// bounding boxes (box_tree.hpp), and knows each segment's neighbours.
//
// The surface may also know the body's cells under its elements (set_cells): then each element
// carries the neighbour's density beta_l = beta_0l / J_l (MODEL.md §1), J_l the mean dilatation
// of its cell (dilatation.hpp; of a 9-node ring, its mean dilatation too), kept current by update(); density_at gives J_l at a projection. The cells' other nodes are nodes of
// the surface too (they belong to no element), so that coordinates() and update() cover them.
#include <array>
#include <optional>
#include <vector>

#include <Eigen/Dense>

#include "cgc/core/math.hpp"
#include "cgc/element/box_tree.hpp"
#include "cgc/element/normal_field.hpp"
#include "cgc/element/projection.hpp"

namespace cgc::element {

enum class SurfaceKind { axisymmetric, quad3d };

// Where a point projects to: the closest point (projection.hpp), or along the surface's
// continuous normal field (normal_field.hpp; axisymmetric surfaces only), which keeps r and n_p
// continuous where the segments meet at a concave angle.
enum class NeighbourProjection { closest_point, normal_field };

// The cell under a surface element: its dilatation J and dJ/dy over its nodes' coordinates
// (node-major in kernel order; 8 of the 24 entries used for an axisymmetric quadrilateral, 18 for
// a 9-node ring), and the global ids of those nodes (the first nodes_per_cell()).
struct NeighbourCell {
  double J = 1;
  Eigen::Matrix<double, 24, 1> gradient = Eigen::Matrix<double, 24, 1>::Zero();
  std::array<int, 9> node_ids{};
};

// The neighbour's dilatation J_l at a projection point (the density beta_l = beta_0l / J_l): the
// mean dilatation of the cell under the element holding it (the closest point); along the normal
// field the node values (each node's the mean of the cells on either side of it) interpolated
// linearly in s, continuous where the projection passes from one element to the next. J_l is
// sum_k weights[k] J(cells[k]), cells[k] elements whose cells enter (-1: none); dJ_dx and dJ_dy
// (stencil columns, as SurfaceProjection's) are its derivatives through s at fixed cells.
struct NeighbourDensity {
  double J = 1;
  std::array<int, 3> cells{-1, -1, -1};
  std::array<double, 3> weights{0, 0, 0};
  Vec3 dJ_dx = Vec3::Zero();
  Eigen::Matrix<double, 1, 12> dJ_dy = Eigen::Matrix<double, 1, 12>::Zero();
};

class NeighbourSurface {
public:
  // coords: dofs_per_node() values per node ((r, z) or (x, y, z)) in the same layout as the
  // derivative columns; connectivity: nodes_per_element() local node indices per element, oriented
  // as above; global_ids: one per node; order 2: curved 3-node segments (axisymmetric only).
  // Throws std::invalid_argument on inconsistent input.
  NeighbourSurface(SurfaceKind kind, std::vector<double> coords, std::vector<int> connectivity,
                   std::vector<int> global_ids, int order = 1);

  SurfaceKind kind() const { return kind_; }
  int dofs_per_node() const { return kind_ == SurfaceKind::axisymmetric ? 2 : 3; }
  int nodes_per_element() const { return kind_ == SurfaceKind::axisymmetric ? (order_ == 2 ? 3 : 2) : 4; }
  int order() const { return order_; }
  int n_nodes() const { return static_cast<int>(nodes_.size()); }
  int n_elements() const { return static_cast<int>(elements_.size()); }
  const std::vector<double>& coordinates() const { return coords_; }
  // Local node indices of element e (the first nodes_per_element() entries are used).
  const std::array<int, 4>& element_nodes(int e) const { return elements_[e]; }

  // Moves the nodes to the current configuration (same layout as the constructor) and refits
  // the search tree's boxes and the cells' dilatations, O(number of elements).
  void update(const std::vector<double>& coords);

  // The cell under each element: nodes_per_cell local node indices per element (kernel order:
  // the axisymmetric quadrilateral (4) or the 9-node ring of Q2P1 (9, under each chord of its
  // 3-node edge), the hexahedron (8)) and its reference volume. Throws std::invalid_argument on
  // inconsistent input.
  void set_cells(std::vector<int> cells, std::vector<double> reference_volumes, int nodes_per_cell);
  void set_cells(std::vector<int> cells, std::vector<double> reference_volumes) {
    set_cells(std::move(cells), std::move(reference_volumes), kind_ == SurfaceKind::axisymmetric ? 4 : 8);
  }
  int nodes_per_cell() const { return nodes_per_cell_; }
  bool has_cells() const { return !cells_.empty(); }
  const NeighbourCell& cell(int e) const { return cells_[e]; }  // has_cells() only
  // J_l of element e's cell; 1 (the reference density) without cells.
  double dilatation(int e) const { return cells_.empty() ? 1.0 : cells_[e].J; }
  // J_l at the projection s (see NeighbourDensity); J = 1 and no cells without cells.
  NeighbourDensity density_at(const SurfaceProjection& s) const;

  // How points project (closest_point unless set; order 2: normal_field). Throws
  // std::invalid_argument for normal_field on a quad3d surface and for closest_point at order 2
  // (the closest point on curved segments is not built).
  void set_projection(NeighbourProjection projection);
  NeighbourProjection projection() const { return projection_; }

  // The closest point over all elements (a search of the box tree: O(log n) elements' boxes).
  // `hint`: an element likely to be near (e.g. that of a neighbouring query point), tried first;
  // it only speeds the search up, the result is the same.
  SurfaceProjection project(const Vec3& x, int hint = -1) const;
  // The closest point if it lies within max_distance of x, nothing otherwise; cheap when no
  // element is near (the use: max_distance = the law's cut-off).
  std::optional<SurfaceProjection> project_within(const Vec3& x, double max_distance, int hint = -1) const;
  // Reference search over every element, O(number of elements) per query.
  SurfaceProjection project_brute_force(const Vec3& x) const;

private:
  using Candidate = ProjectionCandidate;

  Candidate candidate(const Vec3& x, int e) const;
  void link_segments();
  NormalFieldSegment field_segment(int e) const;
  CurvedFieldSegment curved_segment(int e) const;
  // Local nodes of segment e's stencil: a, b, p, q (-1 after); order 2: a, b, m, p, q.
  std::array<int, 5> stencil(int e) const;
  Candidate chord_candidate(const Vec3& x, int e) const;
  void chord_derivatives(const Vec3& x, const Candidate& c, SurfaceProjection& p) const;
  void consider(const Vec3& x, int e, double limit2, std::optional<Candidate>& best) const;
  std::optional<Candidate> search(const Vec3& x, double limit, int hint) const;
  SurfaceProjection finish(const Vec3& x, const Candidate& c) const;
  void fit_boxes();
  void measure_cells();

  SurfaceKind kind_;
  int order_ = 1;
  std::vector<double> coords_;
  std::vector<Vec3> nodes_;  // embedded current positions
  std::vector<std::array<int, 4>> elements_;
  NeighbourProjection projection_ = NeighbourProjection::closest_point;
  std::vector<std::array<int, 2>> adjacent_;  // segments: the one before and the one after, -1 at an end
  std::vector<std::array<bool, 2>> on_axis_;  // segments: whether an end node lies on the axis (as built)
  std::vector<int> global_ids_;
  std::vector<Box> boxes_;  // each element's bounding box
  BoxTree tree_;
  int nodes_per_cell_ = 0;
  std::vector<int> cell_nodes_;  // nodes_per_cell() local node indices per element
  std::vector<double> cell_volumes_;
  std::vector<NeighbourCell> cells_;
};

}  // namespace cgc::element
