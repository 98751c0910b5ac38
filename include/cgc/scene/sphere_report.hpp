#pragma once
// The sphere scene's results beside Maugis-Dugdale: curve.csv as the path grows, maugis.csv,
// states.csv (pressure profiles at the recorded states), fields.h5/.xmf (the bodies at those
// states: displacement, Cauchy stress, sigma_z, contact traction) and summary.json with the errors
// against Maugis (MODEL.md §3: P(a) relative to |P_c| for 0.05 <= a <= 0.2 R0, pull-off forces,
// approach), the states paired with Maugis' or why not (cgc/scene/maugis_pairing.hpp; also one
// line each on stdout) and the cost of the run.
#include <optional>
#include <string>
#include <vector>

#include "cgc/io/fields.hpp"
#include "cgc/io/output.hpp"
#include "cgc/path/follower.hpp"
#include "cgc/assembly/problem.hpp"
#include "cgc/scene/maugis_pairing.hpp"
#include "cgc/scene/sphere_scene.hpp"

namespace cgc::scene {

// Maugis' curve as a function of the sign-change radius r_s (the CGC contact radius).
struct MaugisByContactRadius {
  std::vector<double> r_s, P, u;  // u = delta - equilibrium gap (CGC approach), ascending r_s
  bool interpolate(double r, double* P_out, double* u_out) const;
};
MaugisByContactRadius maugis_by_contact_radius(const model::maugis::Model& model, double a_max);

// Errors of a traced path against Maugis, in the units of the report (R0, E R0^2).
struct MaugisComparison {
  double P_error_max = 0;         // max |P - P_M(a)| / |P_c| for 0.05 <= a/R0 <= 0.2 (approach)
  double u_error_max = 0;         // max |u - u_M(a)| / R0 over the same states
  int compared_states = 0;
  double pulloff_load = 0;        // min P over the path (its states and located minima)
  double pulloff_displacement = 0;  // P where the retraction jumps off
  double jumpin_u = 0;            // u where the approach jumps in
  bool has_pulloff_displacement = false, has_jumpin = false;
};
// `jumps`: the experiment's jumps along the path (PathFollower::jumps); `minima`: the minima of
// P located between its states (PathFollower::minima, with -minimum_du).
MaugisComparison compare_with_maugis(const std::vector<path::PathPoint>& path, const std::vector<path::Jump>& jumps,
                                     const model::maugis::Model& model, double R,
                                     const std::vector<path::PathPoint>& minima = {});

class SphereReport {
public:
  SphereReport(MPI_Comm comm, const SphereSceneOptions& opt, const model::maugis::Model& model);
  PetscErrorCode open();  // creates the output directory and the files that grow as the path does
  PetscErrorCode point(const path::PathPoint& p);
  PetscErrorCode state(assembly::Problem& problem, const path::RecordTarget& target, const path::PathPoint& p, Vec x);
  PetscErrorCode finish(assembly::Problem& problem, const path::PathFollower& path, double wall_seconds);

private:
  PetscErrorCode write_maugis_curve();
  io::Json states_json(const std::vector<path::PathPoint>& path) const;
  PetscErrorCode report_pairing(const std::vector<path::PathPoint>& path) const;
  PetscErrorCode advise_projection(const std::string& diagnosis) const;

  MPI_Comm comm_;
  const SphereSceneOptions& opt_;
  const model::maugis::Model& model_;
  std::string dir_;
  io::CsvFile curve_, states_;
  std::vector<path::RecordTarget> targets_;            // sphere_path_options'
  std::vector<std::optional<path::PathPoint>> paired_;  // per target: the state recorded for it
  std::vector<std::pair<double, mesh::FieldMesh>> fields_;  // rank 0: the recorded states, by Maugis a/R0
};

}  // namespace cgc::scene
