#pragma once
// Scene meshes as plain arrays (no PETSc): node coordinates, cells in the element kernels' node
// order, the body of each cell, boundary faces of the contact surfaces and per-node Dirichlet
// conditions (mesh/cell_mesh.hpp), contact faces as faces of their cells (mesh/faces.hpp).
#include <string>
#include <vector>

#include "cgc/mesh/cell_mesh.hpp"

namespace cgc::scene {

// Node positions on [0, length]: sizes h up to `uniform_length`, then growing by `growth` per
// element; the last element absorbs the remainder (between half and one and a half sizes).
std::vector<double> graded_nodes(double length, double h, double uniform_length, double growth);

// Sphere scene (MODEL.md §3), axisymmetric, reduced units (r0 = 1). The lower half of a sphere
// of radius R with its pole at the origin (centre at z = R), loaded at the equatorial cut
// (u_z = -u there); below it, unless `rigid_flat`, a block [0, width] x [-depth, 0] fixed at its
// bottom. Both have size h at the contact, over fine_extent R from the axis. With fine_depth = 0
// they are tensor meshes graded from there (their lines run through the body at the contact's
// spacing); with fine_depth > 0 that size fills a layer fine_depth deep only, and beneath and
// beside it levels 3 times coarser each (refined_mesh.hpp's conforming templates) reach sizes
// up to `coarsest` R.
struct SphereMeshOptions {
  double R = 52.5;              // sphere radius (gamma_L r0)
  double h = 0.5;               // element size at the contact zone
  double fine_extent = 0.6;     // radius of the zone of size h, in R
  double growth = 1.15;         // size ratio of neighbouring elements outside it
  double fine_depth = 3;        // r0, rounded to a multiple of 3 cells (at least 3); 0: graded
  double coarsest = 0.3;        // in R, the refined mesh's largest level size
  double block_width = 3.0;     // in R
  double block_depth = 3.0;     // in R
  bool rigid_flat = false;      // no block: the sphere meets a rigid flat at z = 0

  void validate() const;        // throws std::invalid_argument naming the option
};

// Body ids of the sphere scene.
constexpr int sphere_body = 1;
constexpr int block_body = 2;

mesh::CellMesh sphere_scene_mesh(const SphereMeshOptions& opt);

// Indent scene (MODEL.md §4), reduced units: the quarter segment [0, W]^2 x [-R0, 0] (W = width
// R0, 3 R0 as MODEL.md has it) of a film of thickness R0 whose top z = 0 faces the indenter;
// symmetry planes x = 0 and y = 0. The substrate side z = -R0 is driven up by u (u_z = +u,
// u_x = u_y = 0): in the indenter's frame that is the indenter's travel u. Elements have size
// h = R0 / elements_per_R0 under the indenter (within fine_extent R0 of the axis), graded to the
// far sides x = W and y = W. `axisymmetric`: the (r, z) section [0, W] x [-R0, 0] of a round film
// instead (for a cone), u_r = 0 on the axis, its far side the rim r = W.
//
// The far sides, which MODEL.md leaves open: free (the film ends there), roller (the normal
// displacement held, the tangential ones free: the square's mirror image, a periodic array of
// indents 2W apart; the round film's rim against a smooth rigid wall) or clamped (held as the
// substrate is, bonded to the same rigid frame). At a given travel the elastic energy of a wider
// film lies between the free segment's (its restriction is admissible there) and the clamped
// one's (the clamped field, extended by the substrate's motion, is admissible for it).
enum class FarSide { free, roller, clamped };
const char* far_side_name(FarSide side);  // "free", "roller", "clamped"

struct IndentMeshOptions {
  double R0 = 25.0;             // film thickness (gamma_L r0)
  int elements_per_R0 = 10;     // "coarse" 10, "fine" 25
  double fine_extent = 1.5;     // in R0
  double width = 3.0;           // the segment's half-width W (-segment), in R0
  double growth = 1.2;
  bool grade_depth = false;     // uniform through the thickness unless set
  bool axisymmetric = false;
  FarSide far_side = FarSide::free;
  // Local refinement (refined_mesh.hpp), off when refine_h = 0: size refine_h (r0) in a box at
  // the surface refine_radius (R0) wide and refine_depth (R0) deep, coarsening by 3 per level
  // beyond it and below it down to the -mesh size R0/elements_per_R0. fine_extent and
  // grade_depth are then not used. The radius covers the contact edge at the turn (the cone's
  // contact radius at u = 0.5 R0 is 1.33 R0; at the pull-off it is smaller); 0.4 r0 there gives
  // the cone's gamma_W = 2.17 pull-off to 0.1 % (bench/results/refinement.md).
  double refine_h = 0;
  double refine_radius = 1.5;
  double refine_depth = 0.1;

  void validate() const;        // throws std::invalid_argument naming the option
};

constexpr int film_body = 1;

mesh::CellMesh indent_scene_mesh(const IndentMeshOptions& opt);
// The node count of indent_scene_mesh(opt), without building it (for the memory estimate).
long long indent_scene_nodes(const IndentMeshOptions& opt);

}  // namespace cgc::scene
