#include "cgc/path/follower.hpp"

#include "cgc/path/bordered.hpp"
#include "cgc/path/jump.hpp"
#include "cgc/path/trace.hpp"

namespace cgc::path {

namespace {
const PathOptions& validated(const PathOptions& options) {
  options.validate();
  return options;
}
}  // namespace

PathFollower::PathFollower(assembly::EquilibriumSystem& system, const PathOptions& options)
    : opt_(validated(options)), bordered_(std::make_unique<BorderedSystem>(system, opt_.reuse_its, opt_.corrector_atol)) {
  bordered_->converge_at_floor(opt_.residual_floor);
  if (opt_.following == PathOptions::Following::jump) strategy_ = std::make_unique<JumpStrategy>(*bordered_, opt_);
  else strategy_ = std::make_unique<TraceStrategy>(*bordered_, opt_);
}

PathFollower::~PathFollower() = default;

PetscErrorCode PathFollower::setup() {
  PetscFunctionBeginUser;
  PetscCall(bordered_->setup());
  PetscCall(strategy_->setup());
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::run(const PointCallback& on_point, const StateCallback& on_state,
                                 const SettledCallback& on_settled) {
  PetscFunctionBeginUser;
  if (strategy_->completed()) PetscFunctionReturn(0);  // (resumed from a run that had completed)
  PetscCall(strategy_->run(PathCallbacks{on_point, on_state, on_settled}));
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::checkpoint(PathCheckpoint* cp) const {
  PetscFunctionBeginUser;
  PetscCall(strategy_->checkpoint(cp));
  PetscFunctionReturn(0);
}

PetscErrorCode PathFollower::resume(const PathCheckpoint& cp) {
  PetscFunctionBeginUser;
  PetscCall(strategy_->resume(cp));
  PetscFunctionReturn(0);
}

const std::vector<PathPoint>& PathFollower::path() const { return strategy_->path(); }
const std::vector<PathPoint>& PathFollower::minima() const { return strategy_->minima(); }
bool PathFollower::completed() const { return strategy_->completed(); }
const std::string& PathFollower::diagnosis() const { return strategy_->diagnosis(); }
double PathFollower::u_started() const { return strategy_->u_started(); }
std::vector<Jump> PathFollower::jumps() const { return strategy_->jumps(); }
Vec PathFollower::state() const { return bordered_->state(); }

}  // namespace cgc::path
