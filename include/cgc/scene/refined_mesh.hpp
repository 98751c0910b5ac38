#pragma once
// The indent scene's film (scene_mesh.hpp) refined where the contact needs it: a fine box of
// elements of size refine_h (r0) at the surface, refine_radius (R0) wide and refine_depth (R0)
// deep, wrapped by levels 3 times coarser each, laterally and in depth, through conforming
// transition templates, out to the -mesh size R0/N.
//
// Why conforming templates and not hanging nodes: the transitions are written here, by the mesh
// generator, so the CellMesh is an ordinary conforming Q1 mesh and nothing downstream of it
// changes (the dof map, the bulk and contact kernels' gather and scatter, the contact faces, the
// neighbour exchange, the DMPlex and its METIS partition, fields.xmf). Hanging nodes would need
// affine constraints in the dof map and in every gather/scatter, the contact faces' and the path's
// border row included.
//
// The section (the cone's mesh; the 3D film's (x, z) section). Level l's box [0, X_l] x [0, Z_l]
// (depth) has lines of size h_l = 3^l refine_h; the transition to level l + 1 wraps it: under it a
// layer 2 h_l high joins three fine edges above to one coarse edge below by the classical
// four-quad template (per coarse edge: left, middle, right quads through two nodes at mid-height,
// and the bottom quad); beside it the same template turned on its side joins three fine depth
// edges to one; a square closes the corner (its sides are single edges of both templates). Level
// l + 1 adds n0 (the finest level's layer count) cells of h_{l+1} beyond, laterally and in depth;
// the last level fills the film to the far side and the substrate.
//
// The 3D film is the section swept along y, its cells' y lines those of their level: y_l is
// 3^l refine_h within the fine width and 3 h_0 .. 6 h_0 (graded, capped) beyond for l = 0, every
// 3^(l-1)-th line of y_1 for l >= 1. Where level l's y lines become level l + 1's, a chord of
// the section (a layer of quads 2 h_l across, wrapping the level's 2D transition, turning its
// corner by a diagonal rung) carries the same template in (y, across the chord): per coarse y
// edge four hexahedra, each a template quad swept along the chord quad. The chord's ends lie on
// the surface and the symmetry plane x = 0, and beyond the fine y lines its cells are single
// hexahedra, so the mesh is conforming with nothing else to match. What that costs: the fine box's
// section is swept over the whole width, at y sizes 3 h .. 6 h beyond the fine width (aspect
// ratio <= 6); a fine box in y as well needs 3D edge and corner templates where three directions
// coarsen at once.
//
// Quality (tested): every template quad, fine edges s in [2/3 h_l, 2 h_l] over a layer 2 h_l
// high, has corners of scaled Jacobian >= min(s / sqrt(s^2 + h_l^2), h_l / sqrt(s^2 + h_l^2))
// >= 1/sqrt(5); in 3D the y template's side quads on the chord's turned rung (their 45-degree
// corner on a rung at 45 degrees) reach 1/sqrt(6), a few cells per level at the fine box's lower
// edge x = X_l, away from the contact; the aspect ratios are <= 6 (the y tail).
#include <array>
#include <vector>

#include "cgc/mesh/cell_mesh.hpp"
#include "cgc/scene/scene_mesh.hpp"

namespace cgc::scene {

// A quad of the section: its corners (indices into RefinedFilmPlan::points), level and kind.
// Plain cells are counterclockwise in (s, z). A chord cell (3D only) lists its inner side (the
// fine y lines of its level) as corners 0, 1 and its outer side (level + 1's) as 3, 2: the rungs
// 0-3 and 1-2 cross the chord.
struct SectionCell {
  std::array<int, 4> corners;
  int level;
  bool chord;
};

struct RefinedFilmPlan {
  std::vector<std::array<double, 2>> points;  // (s, z), z = -depth, r0
  std::vector<SectionCell> cells;
  std::vector<std::vector<double>> y_lines;   // 3D: level l's lines on [0, W]
  int levels = 0;                             // the number of transitions
  double fine_width = 0, fine_depth = 0;      // the fine box, r0
};

// The largest lateral size of the y lines beyond the fine width, in the size of their level: a
// y-coarsening chord of height 2 h_l under y edges s >> h_l flattens its bottom quad (corner angle
// atan(h_l / s)), and flat Q1P0 cells lock: on the cone (gamma_W = 1000, refine_h 0.5 r0,
// -mesh 4) P(0.5 R0) came out +2.5 % from the converged value with free grading (s up to
// 13 h_l), +0.43 % capped at 2 (bench/results/refinement.md). At 2 the corners keep scaled
// Jacobians >= 1/sqrt(5) (h_l over sqrt(s^2 + h_l^2)).
constexpr double lateral_size_cap = 2;

// The lines 0 = x_0 < ... < x_N = length: size h up to `uniform_length`, growing by `growth`
// beyond up to lateral_size_cap h (graded_nodes, capped), N a multiple of `multiple` (the uniform
// zone widened by a few h to get it).
std::vector<double> lateral_lines(double length, double h, double uniform_length, double growth, int multiple);

// A section [0, width] x [-height, 0] (r0) refined at its corner (0, 0): the fine box
// fine_width x fine_depth of size h, levels 3 times coarser beyond it while the next size stays
// within `coarsest` and fits; `chords` adds the 3D film's y-coarsening chords. With `depth_alone`
// the levels go on below once the width is used up: that level fills the width, and its
// transitions coarsen under it only (a tail of one or two edges at the far side passes through
// uncoarsened). The film's section and the sphere scene's bodies (scene_mesh.hpp) are both such
// sections.
struct SectionRefinement {
  double width = 0, height = 0;
  double h = 0;
  double fine_width = 0, fine_depth = 0;
  double coarsest = 0;
  bool chords = false;
  bool depth_alone = false;
};
RefinedFilmPlan refined_section(const SectionRefinement& opt);

RefinedFilmPlan refined_film_plan(const IndentMeshOptions& opt);
// The node count of refined_film_mesh(opt), from the plan alone (no 3D mesh built).
long long refined_film_nodes(const RefinedFilmPlan& plan, bool axisymmetric);
// Needs opt.refine_h > 0; same bodies, faces and conditions as indent_scene_mesh.
mesh::CellMesh refined_film_mesh(const IndentMeshOptions& opt);

}  // namespace cgc::scene
