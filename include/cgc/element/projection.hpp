#pragma once
// The projection of a point x onto one element of a deformable neighbour's surface (MODEL.md
// §1-2): the closest point x_p on a bilinear quad patch or a straight axisymmetric segment, the
// signed distance r and the normal n_p there, and their derivatives in x and in the element's
// node positions y (the coupling terms of the linearised E6). Element kinds, node orders and the
// (r, 0, z) embedding of axisymmetric points are those of surface.hpp; NeighbourSurface finds
// the element, these functions do the geometry on it.
//
// On an element interior n_p is the element normal. On an edge or node (shared or not) n_p is
// sign * (x - x_p)/|x - x_p|, which is continuous across elements; the sign comes from the outward
// normal of the element holding x_p.
#include <array>

#include <Eigen/Dense>

#include "cgc/core/math.hpp"
#include "cgc/model/obstacle.hpp"

namespace cgc::element {

// Where on its element the closest point lies.
enum class Feature { face, edge, node };

struct SurfaceProjection {
  model::Closest closest;                // r, n_p, dr/dx, dn_p/dx (3D; axisymmetric: (r, 0, z) embedded)
  Vec3 x_p = Vec3::Zero();        // the closest point
  int element = -1;               // index of the neighbour element holding x_p
  Feature feature = Feature::face;
  Eigen::Vector2d xi = Eigen::Vector2d::Zero();  // local coordinates of x_p (segments: xi(0))
  // Global ids of the nodes r and n_p depend on: a quad's 4; a segment's stencil (a, b, p, q),
  // its 2 nodes and those before and after it (normal_field.hpp; the closest point uses a, b);
  // a curved 3-node segment's (a, b, m, p, q).
  std::array<int, 5> node_ids{};
  int n_dofs = 0;                 // columns used below: 8 (segment), 10 (curved segment) or 12 (quad3d)
  // Derivatives in the element's node coordinates, node-major: column d*a + c is component c of
  // node a, with d = 2 components (r, z) per node (axisymmetric) or 3 (x, y, z) (quad3d).
  Eigen::Matrix<double, 1, 12> dr_dy = Eigen::Matrix<double, 1, 12>::Zero();
  Eigen::Matrix<double, 3, 12> dn_dy = Eigen::Matrix<double, 3, 12>::Zero();
  // Along the normal field (normal_field.hpp): the segment parameter s of x_p and its derivatives
  // (what the neighbour's density, interpolated along the segment, varies with); else zero.
  bool along_field = false;
  double s = 0;
  Vec3 ds_dx = Vec3::Zero();
  Eigen::Matrix<double, 1, 12> ds_dy = Eigen::Matrix<double, 1, 12>::Zero();
};

// The closest point on one element before its derivatives: what the search compares.
struct ProjectionCandidate {
  double dist2 = 0;  // |x - x_p|^2
  double cos = 0;    // (x - x_p) . n_e / |x - x_p|: sign = side, size breaks ties at edges/nodes
  int element = -1;  // set by the caller, which knows the element's index
  Feature feature = Feature::face;
  int a = 0, b = 0;  // local nodes of the edge from a to b, or the node a
  double s = 0;      // edge parameter from a (0) to b (1)
  Eigen::Vector2d xi = Eigen::Vector2d::Zero();
  Vec3 x_p = Vec3::Zero();
  // Along the normal field (normal_field.hpp): the closest point taken where x lies outside
  // every segment's wedge of normals (beyond a surface's end); any candidate on the field wins.
  bool off_field = false;
  int chord = -1;  // a curved segment's closest point off the field: on its chord a-m (0) or m-b (1)
};

// A quad's nodes, counterclockwise seen from outside.
using QuadNodes = std::array<Vec3, 4>;

// The closest point of x on the quad y (interior by a local Newton, else its edges and nodes)
// and on the segment from y0 to y1 (embedded points).
ProjectionCandidate quad_candidate(const Vec3& x, const QuadNodes& y);
ProjectionCandidate segment_candidate(const Vec3& x, const Vec3& y0, const Vec3& y1);

// Whether c is closer than best; at equal distances (to roundoff: shared edges and nodes) the
// element that sees x most squarely.
bool better(const ProjectionCandidate& c, const ProjectionCandidate& best);

// r, n_p and their derivatives at the candidate c of x: fills p.closest, p.dr_dy and p.dn_dy.
void quad_derivatives(const Vec3& x, const QuadNodes& y, const ProjectionCandidate& c,
                      SurfaceProjection& p);
void segment_derivatives(const Vec3& x, const Vec3& y0, const Vec3& y1, const ProjectionCandidate& c,
                         SurfaceProjection& p);

}  // namespace cgc::element
