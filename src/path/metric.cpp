#include "cgc/path/metric.hpp"

#include <cmath>

namespace cgc::path {

PetscErrorCode Metric::setup(const BorderedLayout& layout, assembly::EquilibriumSystem& system) {
  PetscFunctionBeginUser;
  layout_ = layout;
  PetscCall(layout_.create(&W_));
  for (OwnedVec* v : {&G_, &da_, &db_}) PetscCall(VecDuplicate(W_, v->address()));
  PetscCall(set_weights(system));
  PetscCall(set_rigid_motion(system));
  PetscFunctionReturn(0);
}

// The system's weights on x, 1 on u.
PetscErrorCode Metric::set_weights(assembly::EquilibriumSystem& system) {
  OwnedVec view;
  PetscScalar* w;
  PetscFunctionBeginUser;
  PetscCall(layout_.create_x_view(&view));
  PetscCall(VecGetArray(W_, &w));
  PetscCall(VecPlaceArray(view, w));
  PetscCall(system.metric_weights(view));
  PetscCall(VecResetArray(view));
  if (layout_.holds_u()) w[layout_.n_local] = 1.0;
  PetscCall(VecRestoreArray(W_, &w));
  PetscFunctionReturn(0);
}

// The guess at u = 1 less the guess at 0.
PetscErrorCode Metric::set_rigid_motion(assembly::EquilibriumSystem& system) {
  OwnedVec g0, g1;
  PetscScalar* g;
  const PetscScalar* dg;
  PetscFunctionBeginUser;
  PetscCall(VecDuplicate(system.template_vector(), g0.address()));
  PetscCall(VecDuplicate(system.template_vector(), g1.address()));
  PetscCall(system.initial_guess(0.0, g0));
  PetscCall(system.initial_guess(1.0, g1));
  PetscCall(VecAXPY(g1, -1.0, g0));
  PetscCall(VecGetArray(G_, &g));
  PetscCall(VecGetArrayRead(g1, &dg));
  for (PetscInt i = 0; i < layout_.n_local; ++i) g[i] = dg[i];
  if (layout_.holds_u()) g[layout_.n_local] = 0.0;
  PetscCall(VecRestoreArrayRead(g1, &dg));
  PetscCall(VecRestoreArray(G_, &g));
  PetscFunctionReturn(0);
}

PetscErrorCode Metric::deformation(Vec d, Vec out) const {
  double d_u;
  PetscFunctionBeginUser;
  PetscCall(layout_.component(d, layout_.N, &d_u));
  PetscCall(VecWAXPY(out, -d_u, G_, d));
  PetscFunctionReturn(0);
}

PetscErrorCode Metric::dot(Vec a, Vec b, double* out) {
  PetscScalar s;
  PetscFunctionBeginUser;
  PetscCall(deformation(a, da_));
  PetscCall(deformation(b, db_));
  PetscCall(VecPointwiseMult(da_, da_, W_));
  PetscCall(VecDot(da_, db_, &s));
  *out = PetscRealPart(s);
  PetscFunctionReturn(0);
}

PetscErrorCode Metric::norm(Vec d, double* out) {
  double s;
  PetscFunctionBeginUser;
  PetscCall(dot(d, d, &s));
  *out = std::sqrt(s);
  PetscFunctionReturn(0);
}

PetscErrorCode Metric::deformation_entry(Vec d, PetscInt i, double* value) {
  PetscFunctionBeginUser;
  PetscCall(deformation(d, db_));
  PetscCall(layout_.component(db_, i, value));
  PetscFunctionReturn(0);
}

PetscErrorCode Metric::fastest_entry(Vec t, PetscInt* index, double* g) {
  PetscInt lo, hi;
  const PetscScalar *d, *w;
  struct {
    double value;
    int index;
  } mine = {-1.0, -1}, best;
  PetscFunctionBeginUser;
  PetscCall(deformation(t, da_));
  PetscCall(VecGetOwnershipRange(da_, &lo, &hi));
  PetscCall(VecGetArrayRead(da_, &d));
  PetscCall(VecGetArrayRead(W_, &w));
  for (PetscInt i = lo; i < hi; ++i)
    if (PetscRealPart(w[i - lo]) > 0 && std::abs(PetscRealPart(d[i - lo])) > mine.value)
      mine = {std::abs(PetscRealPart(d[i - lo])), static_cast<int>(i)};
  PetscCall(VecRestoreArrayRead(W_, &w));
  PetscCall(VecRestoreArrayRead(da_, &d));
  PetscCallMPI(MPI_Allreduce(&mine, &best, 1, MPI_DOUBLE_INT, MPI_MAXLOC, layout_.comm));
  *index = best.index;
  PetscCall(layout_.component(G_, *index, g));
  PetscFunctionReturn(0);
}

PetscErrorCode Metric::keep_on_surface(Vec d) const {
  PetscScalar* v;
  const PetscScalar* w;
  PetscFunctionBeginUser;
  PetscCall(VecGetArray(d, &v));
  PetscCall(VecGetArrayRead(W_, &w));
  for (PetscInt i = 0; i < layout_.n_local; ++i)
    if (PetscRealPart(w[i]) == 0) v[i] = 0;
  PetscCall(VecRestoreArrayRead(W_, &w));
  PetscCall(VecRestoreArray(d, &v));
  PetscFunctionReturn(0);
}

}  // namespace cgc::path
