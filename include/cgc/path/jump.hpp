#pragma once
// Following::jump: the path as the displacement-controlled experiment goes (cgc/path/follower.hpp).
// Steps in u from stable state to stable state; where even a step of jump_du finds none, u has
// passed a limit point and the state relaxes at that u to the stable state that a damped motion
// from the last one reaches: pseudo-transient continuation, D (x - x_n) / tau + R(x) = 0, which
// follows the gradient flow of the energy downhill and ends on a minimum rather than on the
// saddle that Newton alone might find; its steps are stretched along themselves while the state
// creeps out of the saddle (stretch()). The softening of the stiffness along a branch
// extrapolates to the limit point ahead: where to shorten the steps, and P at the limit point.
// Where the traced path is a cascade of small snaps (a coarse surface snapping ring by ring
// onto a strongly adhesive indenter) this avoids tracing every unstable part.
#include "cgc/path/strategy.hpp"

namespace cgc::path {

class JumpStrategy : public Strategy {
public:
  using Strategy::Strategy;
  PetscErrorCode setup() override;
  std::vector<Jump> jumps() const override { return jumps_; }

private:
  enum class PseudoStep { full, solved, shortened, failed };
  PetscErrorCode start(bool* ok) override;
  PetscErrorCode advance(Outcome* outcome) override;
  PetscErrorCode after_state(bool* done) override;
  PetscErrorCode save(PathCheckpoint* cp) const override;
  PetscErrorCode restore(const PathCheckpoint& cp) override;
  PetscErrorCode minimum_direction(Vec dir) override;
  double next_u(const PathPoint& p) const;
  double short_of_limit(double step) const;
  PetscErrorCode predict(double u);
  PetscErrorCode measure_correction(double* correction, double* predicted);
  PetscErrorCode shorten(double u, double step);
  PetscErrorCode relax_past_limit(double u, const PathPoint& p, Candidate* c, bool* ok, bool* snapped);
  PetscErrorCode accept_static(const PathPoint& p, double step, Candidate* c, Outcome* outcome);
  PetscErrorCode static_step(double u, int max_its, Candidate* c, bool* ok);
  PetscErrorCode relaxation_damping();
  PetscErrorCode relax(double u, Vec from, Candidate* c, bool* ok);
  PetscErrorCode pseudo_step(double tau, PseudoStep* outcome, int* its);
  PetscErrorCode damped_iteration(PseudoStep* outcome, int* its);
  static const char* name(PseudoStep outcome);
  PetscErrorCode stretch(bool after_full, double* alpha);
  PetscErrorCode farthest_downhill(double* alpha);
  PetscErrorCode stretch_kept(bool* kept);
  PetscErrorCode motion(double* moved, double* travelled);
  PetscErrorCode settle(double u, int* its, bool* ok);
  PetscErrorCode record_jump(const PathPoint& from, const Candidate& to);
  PetscErrorCode track_softening(bool smooth);
  double limit_point_distance() const;
  double limit_point_force() const;

  std::vector<Jump> jumps_;
  // The damping of relax(): the stiffness diagonal at the first state (elastic only: the
  // bodies apart) on the contact surface dofs, 0 elsewhere and on u; the anchor of the pseudo-
  // time step, and the state the relaxation started from.
  OwnedVec damping_, anchor_, relax_start_;
  // stretch(): the step, a point along it, R there; the state before the last stretch and that
  // stretch; the last full step; stretches on in this relaxation, and one made in it
  // (stretch_kept).
  OwnedVec stretch_dir_, stretch_trial_, stretch_residual_, unstretched_, last_stretch_, previous_step_;
  bool stretching_ = true, stretched_ = false;
  PseudoStep last_pseudo_step_ = PseudoStep::full;  // (pseudo_step)
  OwnedVec work_, soft_rhs_, soft_mode_;  // differences of states; track_softening's solve
  OwnedVec crossed_;  // accept_static: the state that crossed a target, while landing on it
  bool tangent_known_ = false;  // T_ holds dX/du at the last state
  // The squared least eigenvalue of the stiffness at the last state and at the one before it on
  // the same branch (0: unknown), which extrapolate to the limit point ahead (track_softening,
  // limit_point_distance).
  double softness_ = 0, softness_before_ = 0;
};

}  // namespace cgc::path
