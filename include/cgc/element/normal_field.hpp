#pragma once
// The projection of a point x onto an axisymmetric neighbour surface along a continuous normal
// field (MODEL.md §1-2), the alternative to the closest point (projection.hpp).
//
// Why: on a surface of straight segments the closest point jumps from one segment to the next
// where the surface is concave seen from x, and n_p jumps with it by the angle between them. The
// traction T(r) n_p, and so the residual, is then discontinuous in the positions: after a contact
// front has snapped (two deformable bodies at finite strain, strong adhesion) Newton and the
// relaxations stall against those jumps. Here each node carries a normal (the chord through its
// two neighbours rotated outward), the normal is interpolated linearly along each segment, and x
// projects to the point y(s) of the segment whose interpolated normal passes through x:
//   (x - y(s)) x n~(s) = 0,  y(s) = (1 - s) y_a + s y_b,  n~(s) = (1 - s) n_a + s n_b,  s in [0, 1],
// a quadratic in s. Neighbouring segments share their node's normal, so the projection point,
// n_p = n~/|n~| and r = (x - y(s)) . n_p are continuous across nodes, concave or convex.
//
// The node normals couple a segment (a, b) to the nodes before a (p) and after b (q): the
// derivatives run over the stencil (a, b, p, q). At the end of a surface p = a (or q = b), which
// makes the end normal the end segment's own; a node on the symmetry axis (r = 0) has the normal
// of the mirrored surface, along z.
#include <Eigen/Dense>

#include "cgc/core/math.hpp"
#include "cgc/element/projection.hpp"

namespace cgc::element {

// One segment with its stencil, embedded points (r, 0, z).
struct NormalFieldSegment {
  Vec3 a, b, p, q;
  bool a_on_axis = false, b_on_axis = false;
};

// The point of the segment whose interpolated normal passes through x, as a face candidate
// (c.s, c.x_p, dist2 = |x - y(s)|^2, cos = the side); nothing if no s in [0, 1] has one (x
// outside the segment's wedge of normals).
bool normal_field_candidate(const Vec3& x, const NormalFieldSegment& seg, ProjectionCandidate& c);

// r, n_p and their derivatives in x and in the stencil's node coordinates at the candidate c:
// columns 2k, 2k + 1 of p.dr_dy and p.dn_dy are (r, z) of stencil node k in the order a, b, p, q.
void normal_field_derivatives(const Vec3& x, const NormalFieldSegment& seg, const ProjectionCandidate& c,
                              SurfaceProjection& p);

// The same on a curved 3-node segment (the quadratic edge of a second-order surface, nodes a, b
// at its ends and m in its middle, shape_q2.hpp's QuadraticEdge in s = (xi + 1)/2):
//   y(s) = L_a(s) a + L_b(s) b + L_m(s) m,  n~(s) = L_a(s) n_a + L_b(s) n_b + L_m(s) n_m,
// the node normals those of the chain of nodes ... p, a, m, b, q ... (each the chord through its
// two neighbours rotated outward: n_a from p to m, n_m from a to b, n_b from m to q), so that
// neighbouring segments again share their end normals and r, n_p stay continuous at the nodes.
// n_m is the quadratic's own normal at its middle; the projection sees the curved surface, not
// its chords, which is what a second-order surface's gap needs (its chords are O(h^2) off).
// (x - y(s)) x n~(s) = 0 is a quartic in s: its roots in [0, 1] are found by sign changes on a
// fine sampling, then Newton with bisection. The stencil is (a, b, m, p, q): p is the middle
// of the segment before (a at an end), q that of the segment after (b at an end).
struct CurvedFieldSegment {
  Vec3 a, b, m, p, q;
  bool a_on_axis = false, b_on_axis = false;
};

bool normal_field_candidate(const Vec3& x, const CurvedFieldSegment& seg, ProjectionCandidate& c);

// Columns 2k, 2k + 1 of p.dr_dy, p.dn_dy and p.ds_dy: stencil node k in the order a, b, m, p, q.
void normal_field_derivatives(const Vec3& x, const CurvedFieldSegment& seg, const ProjectionCandidate& c,
                              SurfaceProjection& p);

}  // namespace cgc::element
