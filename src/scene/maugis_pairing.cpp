#include "cgc/scene/maugis_pairing.hpp"

#include <cstdio>

#include "cgc/scene/sphere_scene.hpp"

namespace cgc::scene {

namespace {
using Quantity = path::RecordTarget::Quantity;

double unit_of(Quantity q, const PairingUnits& U) { return q == Quantity::P ? U.F : U.R; }

const char* name_of(Quantity q) {
  switch (q) {
    case Quantity::P: return "P/(E R0^2)";
    case Quantity::u: return "u/R0";
    case Quantity::a: break;
  }
  return "a/R0";
}

// "the branch contact, before the least load" (the side only where the target names one).
std::string part_named(const path::RecordTarget& t) {
  std::string s = std::string("the branch ") + path::to_string(t.branch);
  if (t.side != path::RecordTarget::Side::any) s += std::string(", ") + path::to_string(t.side);
  return s;
}

std::string number(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

io::Json state_json(const PairedState& s, const PairingUnits& U) {
  return io::Json()
      .set("u_over_R0", s.at.u / U.R)
      .set("P_over_ER02", s.at.P / U.F)
      .set("a_over_R0", s.at.a / U.R)
      .set("part", path::to_string(s.part));
}
}  // namespace

path::RecordTarget at_maugis_u(const path::RecordTarget& t, const model::maugis::Model& model, double a_maugis,
                               double gap) {
  path::RecordTarget at = t;
  at.quantity = Quantity::u;
  at.value = model.at_contact_radius(a_maugis).delta - gap;
  at.side = path::RecordTarget::Side::any;
  return at;
}

std::string unpaired_reason(const std::vector<path::PathPoint>& path, const path::RecordTarget& t,
                            const PairingUnits& U) {
  const path::PartRange r = path::range_on_part(path, t);
  if (r.states == 0) return "the approach never reaches " + part_named(t);
  const double unit = unit_of(t.quantity, U);
  return std::string("no state on ") + part_named(t) + " has " + name_of(t.quantity) + " = " + number(t.value / unit) +
         ": its " + std::to_string(r.states) + " traced states there span " + number(r.lo / unit) + " to " +
         number(r.hi / unit);
}

io::Json pairing_json(const path::RecordTarget& t, const model::maugis::Model& model, double a_maugis,
                      const std::optional<PairedState>& paired, const std::optional<PairedState>& at_u,
                      const std::vector<path::PathPoint>& path, const PairingUnits& U) {
  const model::maugis::ContactState ms = model.at_contact_radius(a_maugis);
  io::Json j;
  j.set("paired_by", std::string(name_of(t.quantity)) + " = " + number(t.value / unit_of(t.quantity, U)) + " on " +
                         part_named(t));
  if (paired) {
    j.set("paired", std::string("yes"));
    j.set("u_over_R0", paired->at.u / U.R).set("P_over_ER02", paired->at.P / U.F).set("a_over_R0", paired->at.a / U.R);
    j.set("part", path::to_string(paired->part));
  } else {
    j.set("paired", "no: " + unpaired_reason(path, t, U));
  }
  j.set("maugis_P_over_ER02", ms.P / U.F)
      .set("maugis_u_over_R0", (ms.delta - U.gap) / U.R)
      .set("maugis_rs_over_R0", ms.r_s / U.R)
      .set("maugis_part", path::to_string(maugis_part(model, a_maugis)));
  const path::RecordTarget by_u = at_maugis_u(t, model, a_maugis, U.gap);
  if (at_u) j.set("at_maugis_u", state_json(*at_u, U));
  else j.set("at_maugis_u", "none: " + unpaired_reason(path, by_u, U));
  return j;
}

PetscErrorCode print_unpaired(MPI_Comm comm, const char* app, const std::vector<path::RecordTarget>& targets,
                              const std::vector<bool>& paired, const std::vector<path::PathPoint>& path,
                              const PairingUnits& units) {
  PetscFunctionBeginUser;
  for (size_t k = 0; k < targets.size() && k < paired.size(); ++k)
    if (!paired[k])
      PetscCall(PetscPrintf(comm, "%s: state %s not paired: %s\n", app, targets[k].label.c_str(),
                            unpaired_reason(path, targets[k], units).c_str()));
  PetscFunctionReturn(0);
}

}  // namespace cgc::scene
