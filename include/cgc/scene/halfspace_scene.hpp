#pragma once
// The sphere scene (MODEL.md §3) as the half-space oracle sees it (model/halfspace.hpp): the same
// options as apps/sphere for the geometry, law, bodies and comparison (read by
// read_sphere_options; the finite-element ones are read and have no effect), plus -rings and
// -profile; the path through the whole S-curve and the states the sphere scene records.
// Reduced units: r0 = 1, E of the sphere (E1) = 1.
#include <petscsys.h>

#include <optional>
#include <vector>

#include "cgc/model/halfspace.hpp"
#include "cgc/model/halfspace_path.hpp"
#include "cgc/model/maugis.hpp"
#include "cgc/path/options.hpp"
#include "cgc/path/parts.hpp"
#include "cgc/scene/sphere_scene.hpp"

namespace cgc::scene {

struct HalfSpaceSceneOptions {
  // -gamma_l (R0 = the sphere radius), -gamma_w, -E1 -nu1 -E2 -nu2 (E*), -cutoff (the law),
  // -lambda and -record_a (the comparison), -u_start, -du_first, -ds_max, -ds_min, -max_steps
  // (the path), -fine_extent (the rings' fine zone), -block_width (the paraboloid's extent),
  // -output_dir. -rigid_flat keeps E* and so changes nothing here.
  SphereSceneOptions sphere = [] {
    SphereSceneOptions s;
    s.output_dir = "results/halfspace";
    return s;
  }();
  int rings = 400;  // -rings
  model::halfspace::Profile::Shape profile = model::halfspace::Profile::Shape::sphere;  // -profile

  void validate() const;  // throws std::invalid_argument naming the option
};

// Reads every option from the PETSc options database (defaults shown by -help).
PetscErrorCode read_halfspace_options(MPI_Comm comm, HalfSpaceSceneOptions* opt);

struct HalfSpaceScene {
  HalfSpaceSceneOptions opt;
  model::halfspace::HalfSpace system;  // R0, E*, the scene's law, rings to the outer radius
  model::maugis::Model maugis;         // at -lambda (sphere_maugis)
  model::maugis::Model implied;        // sigma0 = the law's maximum tension
  model::halfspace::TraceOptions trace;
  std::vector<path::RecordTarget> record;  // the sphere scene's (sphere_path_options)
  double a_report;                         // the contact radius of the P(a) report: 0.42 R0
};
HalfSpaceScene halfspace_scene(const HalfSpaceSceneOptions& opt);  // throws std::invalid_argument

// The oracle's path and what is located on it; nullopt where the path has no such state.
struct HalfSpaceResults {
  model::halfspace::Trace trace;
  model::halfspace::PathState load_pulloff;  // the least P along the path
  // The limit points of u: jump-in on approach, pull-off on retraction (displacement control),
  // and the stable states at the same u where the experiment lands.
  std::optional<model::halfspace::PathState> jump_in, jump_in_lands, pulloff, pulloff_lands;
  // How many limit points of u the path has: the S-curve's two, or none; more are the rings'
  // artefact (the contact edge held at each ring: too few rings for the edge's zone).
  int limit_points = 0;
  std::optional<model::halfspace::PathState> at_a_report;  // a = a_report on the stable contact branch
  // Per HalfSpaceScene::record: where the target is met on its part of the path, and where the
  // path reaches Maugis' approach u of the state on the target's branch (at_maugis_u).
  struct OnPart {
    model::halfspace::PathState state;
    path::Part part;  // (cgc/path/parts.hpp; the branch from the limit points of u before it)
  };
  std::vector<std::optional<OnPart>> recorded, at_maugis_u;
  double wall_seconds = 0;
};
HalfSpaceResults run_halfspace(const HalfSpaceScene& scene);

}  // namespace cgc::scene
