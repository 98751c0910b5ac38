#include "cgc/scene/halfspace_scene.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "cgc/core/options.hpp"
#include "cgc/scene/maugis_pairing.hpp"

namespace cgc::scene {

namespace hs = model::halfspace;

void HalfSpaceSceneOptions::validate() const {
  sphere.validate();
  // Below ~50 rings the fine zone's rings are wider than r0 and cannot resolve the law.
  need(rings >= 50 && rings <= 4000, "-rings must be in [50, 4000]", rings);
}

PetscErrorCode read_halfspace_options(MPI_Comm comm, HalfSpaceSceneOptions* o) {
  PetscInt rings = o->rings;
  PetscFunctionBeginUser;
  PetscCall(read_sphere_options(comm, &o->sphere));
  PetscOptionsBegin(comm, nullptr, "Half-space oracle of the sphere scene (linear theory, the law E4)", "");
  PetscCall(PetscOptionsInt("-rings", "rings of the surface discretisation, [50, 4000] (80 % within -fine_extent)", "",
                            rings, &rings, nullptr));
  PetscCall(read_choice<hs::Profile::Shape>(PetscOptionsObject, "-profile", "undeformed gap: the exact sphere or the paraboloid",
                                            {{"sphere", hs::Profile::Shape::sphere}, {"paraboloid", hs::Profile::Shape::paraboloid}},
                                            &o->profile));
  PetscOptionsEnd();
  o->rings = static_cast<int>(rings);
  PetscCall(guard(comm, [&] { o->validate(); }));
  PetscFunctionReturn(0);
}

namespace {
model::maugis::Model implied_maugis(const SphereSceneOptions& o) {
  model::maugis::Parameters p;
  p.R = o.R();
  p.E1 = o.sphere.E, p.nu1 = o.sphere.nu, p.E2 = o.block.E, p.nu2 = o.block.nu;
  const model::maugis::LawMapping m = model::maugis::map_law(model::scene_law(o.w0(), 1e300));
  p.dgamma = m.dgamma;
  p.sigma0 = m.sigma0;
  return model::maugis::Model(p);
}

// The sphere ends at its equator (the scene's hemisphere); the paraboloid goes on, and the rings
// end where the scene's block does (-block_width), where its attraction is negligible
// (truncated_load, reported).
hs::HalfSpace make_system(const HalfSpaceSceneOptions& o) {
  const SphereSceneOptions& s = o.sphere;
  hs::Profile profile;
  profile.shape = o.profile;
  profile.R1 = s.R();
  const double outer = std::min(profile.extent(), s.mesh.block_width * s.R());
  const double E_star = model::maugis::effective_modulus(s.sphere.E, s.sphere.nu, s.block.E, s.block.nu);
  return hs::HalfSpace(profile, model::scene_law(s.w0(), s.cutoff), E_star,
                       hs::graded_rings(o.rings, s.mesh.fine_extent * s.R(), outer));
}
}  // namespace

HalfSpaceScene halfspace_scene(const HalfSpaceSceneOptions& o) {
  const SphereSceneOptions& s = o.sphere;
  model::maugis::Model maugis = sphere_maugis(s);
  const path::PathOptions p = sphere_path_options(s, maugis);
  hs::TraceOptions t;
  t.u_start = s.u_start;
  t.ds_first = p.du_first;
  t.ds_max = p.ds_max;
  t.ds_min = std::min(p.ds_min, p.du_first);
  t.growth = p.growth;
  t.turn_cos = p.turn_cos;
  t.max_steps = p.max_steps;
  const double a_report = 0.42 * s.R();
  // On past the sphere scene's turn and the reported radius, so that both are bracketed.
  t.a_end = 1.02 * std::max(p.a_turn, a_report);
  return {o, make_system(o), maugis, implied_maugis(s), t, p.record, a_report};
}

namespace {
hs::StateFunction quantity(path::RecordTarget::Quantity q, double value) {
  switch (q) {
    case path::RecordTarget::Quantity::u: return [value](const hs::PathState& st) { return st.u - value; };
    case path::RecordTarget::Quantity::P: return [value](const hs::PathState& st) { return st.P - value; };
    case path::RecordTarget::Quantity::a: break;
  }
  return [value](const hs::PathState& st) { return st.a - value; };
}

// The part of the path a state lies on (cgc/path/parts.hpp), from the trace's exact events: the
// branch by the limit points of u before the state, the side by the first minimum of P along
// the path (in the step from state `least` to the next one).
class OracleParts {
public:
  explicit OracleParts(const hs::Trace& trace) : least_(trace.states.size()) {
    for (size_t k = 0; k + 1 < trace.states.size() && least_ == trace.states.size(); ++k)
      if (trace.states[k].dP < 0 && trace.states[k + 1].dP >= 0) least_ = k;
  }
  // Of st, in the step from state k to the next.
  path::Part of(const hs::PathState& st, size_t k) const {
    using Branch = path::RecordTarget::Branch;
    path::Part part;
    part.branch = st.folds == 0 ? Branch::apart : st.folds == 1 ? Branch::unstable : Branch::contact;
    const bool beyond = k > least_ || (k == least_ && st.dP >= 0);
    part.side = beyond ? path::RecordTarget::Side::beyond_least_load : path::RecordTarget::Side::before_least_load;
    return part;
  }

private:
  size_t least_;  // the step with the first minimum of P (the number of states: none)
};

// The first state on the target's part where its quantity reaches its value.
std::optional<HalfSpaceResults::OnPart> met_on_part(const HalfSpaceScene& s, const hs::Trace& trace, const path::RecordTarget& t) {
  const hs::StateFunction f = quantity(t.quantity, t.value);
  const OracleParts parts(trace);
  for (size_t k = 0; k + 1 < trace.states.size(); ++k) {
    if ((f(trace.states[k]) > 0) == (f(trace.states[k + 1]) > 0)) continue;
    hs::PathState st = hs::locate(s.system, trace, int(k), f, s.trace.tolerance);
    const path::Part part = parts.of(st, k);
    if (path::on_part(t, part)) return HalfSpaceResults::OnPart{std::move(st), part};
  }
  return std::nullopt;
}

// The limit points and where the experiment lands from each: after the jump-in on the contact
// branch beyond the second limit point, after the pull-off on the branch before the first.
void locate_jumps(const HalfSpaceScene& s, HalfSpaceResults* r) {
  const double tol = s.trace.tolerance;
  const std::vector<hs::PathState> limits = hs::limit_points(s.system, r->trace, tol);
  r->limit_points = static_cast<int>(limits.size());
  if (limits.size() < 2) return;  // (a monotonic curve: no jump either way)
  r->jump_in = limits[0];
  r->pulloff = limits[1];
  const auto at_u = [](double u) { return [u](const hs::PathState& st) { return st.u - u; }; };
  r->jump_in_lands = hs::first_crossing(s.system, r->trace, at_u(limits[0].u), [](const hs::PathState& st) { return st.folds >= 2; }, tol);
  r->pulloff_lands = hs::first_crossing(s.system, r->trace, at_u(limits[1].u), [](const hs::PathState& st) { return st.folds == 0; }, tol);
}
}  // namespace

HalfSpaceResults run_halfspace(const HalfSpaceScene& s) {
  const auto t0 = std::chrono::steady_clock::now();
  const double tol = s.trace.tolerance;
  HalfSpaceResults r;
  r.trace = hs::trace_path(s.system, s.trace);
  r.load_pulloff = hs::least_load(s.system, r.trace, tol);
  locate_jumps(s, &r);
  const auto stable = [](const hs::PathState& st) { return st.stable(); };
  r.at_a_report = hs::first_crossing(s.system, r.trace, quantity(path::RecordTarget::Quantity::a, s.a_report), stable, tol);
  for (const path::RecordTarget& t : s.record) {
    r.recorded.push_back(met_on_part(s, r.trace, t));
    const double a = s.opt.sphere.record_a[t.id] * s.opt.sphere.R();
    r.at_maugis_u.push_back(met_on_part(s, r.trace, at_maugis_u(t, s.maugis, a, model::equilibrium_gap(s.system.law()))));
  }
  r.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

}  // namespace cgc::scene
