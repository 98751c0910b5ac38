#pragma once
// The indent scene's film (scene_mesh.hpp) refined where the contact needs it: elements of size
// refine_h at the free surface, coarsening by 3 per level into the depth through conforming
// transition layers, down to the -mesh size R0/N at the substrate.
//
// Why conforming templates and not hanging nodes: the transitions are written here, by the mesh
// generator, so the CellMesh is an ordinary conforming Q1 mesh and nothing downstream of it
// changes (the dof map, the bulk and contact kernels' gather and scatter, the contact faces, the
// neighbour exchange, the DMPlex and its METIS partition, fields.xmf). Hanging nodes would need
// affine constraints in the dof map and in every gather/scatter, the contact faces' and the path's
// border row included.
//
// The construction. The lateral lines are today's graded lines (uniform size refine_h within
// refine_radius of the axis, growing by `growth` beyond), their count made a multiple of 3^L for
// L levels; level l keeps every 3^l-th line. Going down, each level has the same number of element
// layers as the finest (which reaches refine_depth), so the element size grows with the depth,
// the scale on which the fields vary below the contact. Between levels l and l+1 a transition
// layer of height 2 h_l joins three fine edges above to one coarse edge below by the classical
// four-quad template (per coarse edge: left, middle, right quads through two nodes at mid-height,
// and the bottom quad). In 3D the same template is used twice, extruded: first along y over the
// fine y lines (coarsening x), then along x over the coarse x lines (coarsening y); an extruded
// valid quad is a valid hexahedron with the quad's corner angles, so one template serves both
// dimensions and its quality bound carries over. Where the lateral size s equals h_l the
// template's quads have scaled Jacobians >= 1/sqrt(2) and aspect ratios <= 3; the graded lateral
// sizes are capped at 2 h_l (lateral_size_cap below), which keeps them >= 1/sqrt(5) and <= 6.
#include <vector>

#include "cgc/mesh/cell_mesh.hpp"
#include "cgc/scene/scene_mesh.hpp"

namespace cgc::scene {

// One layer of the film from the surface down: uniform (cells of level `level`) or the transition
// from level `level` to level + 1. Depths below the surface, in r0.
struct FilmLayer {
  int level;
  double top, bottom;
  bool transition;
};

struct RefinedFilmPlan {
  std::vector<double> lateral;   // the finest level's lines on [0, W]
  std::vector<FilmLayer> layers;
  int levels = 0;                // the number of transitions
};

// The largest lateral size, in h (at every level: 3^l h at level l). A transition 2 h_l high
// under lateral sizes s >> h_l flattens its bottom quad (corner angle atan(h_l / s)), and flat
// Q1P0 cells lock: on the cone (gamma_W = 1000, refine_h 0.5 r0, -mesh 4) P(0.5 R0) came out
// +2.5 % from the converged value with the free grading (s up to 13 h_l), +0.75 % capped at
// 4 h_l, +0.55 % at 3, +0.43 % at 2, +0.31 % with no grading at all (bench/results/refinement.md).
// At 2 the corners keep scaled Jacobians >= 1/sqrt(5) (h_l over sqrt(s^2 + h_l^2)).
constexpr double lateral_size_cap = 2;

// The lines 0 = x_0 < ... < x_N = length: size h up to `uniform_length`, growing by `growth`
// beyond up to lateral_size_cap h (graded_nodes, capped), N a multiple of `multiple` (the uniform
// zone widened by a few h to get it).
std::vector<double> lateral_lines(double length, double h, double uniform_length, double growth, int multiple);

RefinedFilmPlan refined_film_plan(const IndentMeshOptions& opt);
// The node count of refined_film_mesh(opt), from the plan alone (no mesh built).
long long refined_film_nodes(const RefinedFilmPlan& plan, bool axisymmetric);
// Needs opt.refine_h > 0; same bodies, faces and conditions as indent_scene_mesh.
mesh::CellMesh refined_film_mesh(const IndentMeshOptions& opt);

}  // namespace cgc::scene
