// The path options: their checks, and reading the ones every app offers.
#include "cgc/path/options.hpp"

#include <cmath>
#include <iterator>
#include <stdexcept>

#include "cgc/core/options.hpp"

namespace cgc::path {

namespace {
// -path's choices, in the order of PathOptions::Following.
constexpr const char* following_names[] = {"trace", "jump", "auto"};
// -predictor's, in the order of PathOptions::Prediction.
constexpr const char* prediction_names[] = {"tangent", "quadratic"};
}  // namespace

const char* to_string(RecordTarget::Quantity q) {
  return q == RecordTarget::Quantity::u ? "u" : q == RecordTarget::Quantity::P ? "P" : "a";
}

const char* to_string(RecordTarget::Branch b) {
  switch (b) {
    case RecordTarget::Branch::apart: return "apart";
    case RecordTarget::Branch::unstable: return "unstable";
    case RecordTarget::Branch::contact: return "contact";
    case RecordTarget::Branch::any: break;
  }
  return "any";
}

const char* to_string(RecordTarget::Side s) {
  switch (s) {
    case RecordTarget::Side::before_least_load: return "before the least load";
    case RecordTarget::Side::beyond_least_load: return "beyond the least load";
    case RecordTarget::Side::any: break;
  }
  return "any";
}

void PathOptions::validate() const {
  auto need = [](bool ok, const char* msg) {
    if (!ok) throw std::invalid_argument(msg);
  };
  need(du_first != 0 && std::isfinite(du_first), "path: the first step du_first must be finite and nonzero");
  need(ds_max > 0 && ds_min > 0 && ds_min < ds_max, "-ds_min and -ds_max: need 0 < ds_min < ds_max");
  need(growth >= 1, "path: the step growth must be >= 1");
  need(corrector_atol > 0 && std::isfinite(corrector_atol), "-corrector_atol must be > 0 and finite");
  need(easy_iterations >= 1 && max_steps >= 2, "-max_steps must be >= 2 (and easy_iterations >= 1)");
  need(max_iterations > easy_iterations, "path: max_iterations must exceed easy_iterations");
  need(limit_ds >= ds_min && limit_ds <= ds_max, "path: limit_ds must lie in [ds_min, ds_max] (-ds_min, -ds_max)");
  need(turn_cos > 0 && turn_cos < 1, "path: turn_cos must lie in (0, 1)");
  need(a_turn >= 0, "path: a_turn (contact radius to turn at) must be >= 0");
  need(a_turn > 0 || u_turn > u_start, "path: u_turn must exceed u_start when a_turn is 0");
  need(u_stop < u_turn, "path: u_stop must lie below u_turn");
  need(record_tol > 0, "path: record_tol must be > 0");
  need(start_backoff >= 0 && max_backoff >= 0, "path: start_backoff and max_backoff must be >= 0");
  need(jump_du > 0 && jump_du < ds_max, "-jump_du: need 0 < jump_du < ds_max");
  need(minimum_du >= 0, "-minimum_du must be >= 0 (0: minima of P not located)");
  need(following != Following::automatic, "-path auto: the scene chooses trace or jump (scene::chosen_path)");
  need(reuse_its >= 0, "-reuse_its must be >= 0 (0: factor at every Newton iteration)");
}

PetscErrorCode read_path_options(PetscOptionItems* PetscOptionsObject, MPI_Comm, PathOptions* p) {
  PetscInt following = static_cast<PetscInt>(p->following), prediction = static_cast<PetscInt>(p->prediction);
  PetscFunctionBeginUser;
  PetscCall(PetscOptionsReal("-ds_max", "largest path step (trace: deformation metric, r0; jump: in u), > ds_min", "", p->ds_max, &p->ds_max, nullptr));
  PetscCall(PetscOptionsReal("-ds_min", "smallest path step before the run stops", "", p->ds_min, &p->ds_min, nullptr));
  PetscCall(PetscOptionsInt("-max_steps", "most path steps, >= 2", "", p->max_steps, &p->max_steps, nullptr));
  PetscCall(PetscOptionsInt("-reuse_its", "keep the factorisation while GMRES needs at most this many iterations more than after it (0: factor at every Newton iteration)", "", p->reuse_its, &p->reuse_its, nullptr));
  PetscCall(read_choice_index(PetscOptionsObject, "-path", "trace (the whole path, unstable parts too), jump (stable states and jumps, as the experiment) or auto (the scene chooses from gamma_W)", {std::begin(following_names), std::end(following_names)}, &following));
  PetscCall(PetscOptionsReal("-jump_du", "path jump: limit points located to this step in u, r0", "", p->jump_du, &p->jump_du, nullptr));
  PetscCall(PetscOptionsReal("-minimum_du", "local minima of P (pull-off, attraction) located to this tolerance in u, r0 (0: off)", "", p->minimum_du, &p->minimum_du, nullptr));
  PetscBool monitor = p->monitor ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(PetscOptionsBool("-path_monitor", "path trace: print every step tried, its Newton iterations and its predictor's error", "", monitor, &monitor, nullptr));
  p->monitor = monitor;
  PetscBool floor = p->residual_floor ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(PetscOptionsBool("-residual_floor", "Newton converged where the residual meets the roundoff floor earlier solves stalled at (false: at -snes_atol only)", "", floor, &floor, nullptr));
  p->residual_floor = floor;
  PetscCall(PetscOptionsReal("-corrector_atol", "path trace: the correctors' Newton converges at this residual norm, E r0^2 (other solves: at -snes_atol; a -snes_atol given holds for all)", "", p->corrector_atol, &p->corrector_atol, nullptr));
  PetscCall(read_choice_index(PetscOptionsObject, "-predictor", "path trace: the next state along the tangent, or on the parabola through the state before too", {std::begin(prediction_names), std::end(prediction_names)}, &prediction));
  p->following = static_cast<PathOptions::Following>(following);
  p->prediction = static_cast<PathOptions::Prediction>(prediction);
  PetscFunctionReturn(0);
}

}  // namespace cgc::path
