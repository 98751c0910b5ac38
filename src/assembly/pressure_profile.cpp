#include "cgc/assembly/pressure_profile.hpp"

#include <algorithm>
#include <cmath>

#include "cgc/core/gather.hpp"

namespace cgc::assembly {

void SampleSink::add(const element::ContactPoint& p) {
  const double radius = dim_ == 2 ? p.x(0) : std::hypot(p.x(0), p.x(1));
  out_->push_back({radius, p.traction});
}

PetscErrorCode gather_samples(MPI_Comm comm, const std::vector<PressureSample>& mine, std::vector<PressureSample>* all) {
  std::vector<double> send(2 * mine.size()), recv;
  PetscFunctionBeginUser;
  for (size_t i = 0; i < mine.size(); ++i) send[2 * i] = mine[i].radius, send[2 * i + 1] = mine[i].traction;
  PetscCall(allgather(comm, send, &recv));
  all->resize(recv.size() / 2);
  for (size_t i = 0; i < all->size(); ++i) (*all)[i] = {recv[2 * i], recv[2 * i + 1]};
  std::sort(all->begin(), all->end(), [](const auto& a, const auto& b) { return a.radius < b.radius; });
  PetscFunctionReturn(0);
}

double contact_radius(const std::vector<PressureSample>& s) {
  for (size_t i = 0; i + 1 < s.size(); ++i)
    if (s[i].traction > 0 && s[i + 1].traction <= 0)
      return s[i].radius + s[i].traction * (s[i + 1].radius - s[i].radius) / (s[i].traction - s[i + 1].traction);
  return 0.0;
}

}  // namespace cgc::assembly
