#pragma once
// The options the scenes and the Maugis oracle share, each read and checked in one place: the
// model's two numbers (MODEL.md §2), an elastic body, the kinematics, the molecular densities,
// the partitioner and the output directory. Inside the caller's PetscOptionsBegin/End block; the values passed in are
// the defaults that -help shows.
#include <petscsys.h>

#include <string>

#include "cgc/assembly/problem.hpp"
#include "cgc/element/q1p0.hpp"
#include "cgc/mesh/plex.hpp"
#include "cgc/path/options.hpp"

namespace cgc::scene {

// Size gamma_L = R0 / r0 and strength gamma_W = E / w0 (-gamma_l, -gamma_w).
struct ModelNumbers {
  double gamma_L = 52.5;
  double gamma_W = 11.55;
  void validate() const;  // both > 0 (the scenes bound gamma_L further); throws naming the option
};
// `size_help`: -gamma_l's help (what R0 is in the scene, its range). `size_set`, if given: whether
// -gamma_l was given.
PetscErrorCode read_model_numbers(PetscOptionItems* PetscOptionsObject, const char* size_help, ModelNumbers* n,
                                  PetscBool* size_set = nullptr);

// -path auto (the scenes' default): how the path is followed, from the adhesion. Below
// trace_least_gamma_W the surface's front advances node by node in snaps on the meshes the
// hard-case matrix runs (the law's adhesive zone, a few gamma_W r0 wide, is not wider than the
// elements), and the trace often stops at one of the many sharp limit points where the
// experiment's path (jump) completes. The matrix (bench/results/hard_cases.md): at gamma_W = 10
// and 1000 every traced case completed; at 2.17 and 1 most traced cases stopped (every sphere
// case with the closest point, most along the normal field; 3 of the cone's 10), while the
// experiment's path completed in every cone case and every sphere case along the normal field.
// 5 lies between. Returns p with its `following` chosen (other than automatic, it is kept).
constexpr double trace_least_gamma_W = 5.0;
path::PathOptions chosen_path(const path::PathOptions& p, double gamma_W);
const char* following_name(path::PathOptions::Following f);  // "trace", "jump", "auto"
// One line on rank 0 when -path auto follows the experiment, naming why and the other mode.
PetscErrorCode say_chosen_following(MPI_Comm comm, const path::PathOptions& p, double gamma_W);

// A linear-elastic (or Neo-Hookean) body's moduli: -E<suffix>, -nu<suffix>.
struct ElasticBody {
  double E = 1.0;
  double nu = 0.0;
  // Throws naming -E<suffix> or -nu<suffix>; `may_be_rigid`: E = inf allowed.
  void validate(const std::string& suffix, bool may_be_rigid = false) const;
};
// `body`: what the body is, for the help ("sphere", "film").
PetscErrorCode read_elastic_body(PetscOptionItems* PetscOptionsObject, const std::string& suffix, const char* body,
                                 ElasticBody* b);

PetscErrorCode read_kinematics(PetscOptionItems* PetscOptionsObject, element::Kinematics* k);    // -kinematics
PetscErrorCode read_densities(PetscOptionItems* PetscOptionsObject, assembly::Densities* d);     // -densities
PetscErrorCode read_partitioner(PetscOptionItems* PetscOptionsObject, mesh::Partitioner* p);     // -partitioner
PetscErrorCode read_output_dir(PetscOptionItems* PetscOptionsObject, std::string* dir);          // -output_dir

}  // namespace cgc::scene
