#pragma once
// The contact traction along the surface of a body: sampled at the contact faces' quadrature
// points, gathered from all ranks and sorted by the distance from the symmetry axis. Where it
// changes sign is the contact radius a that a converged state reports (system.hpp).
#include <petscsys.h>

#include <vector>

#include "cgc/element/contact.hpp"

namespace cgc::assembly {

// The contact traction at one quadrature point, for output.
struct PressureSample {
  double radius;    // distance from the symmetry axis
  double traction;  // T(r) > 0 repulsive
};

// Collects the samples of the contact faces' quadrature points.
class SampleSink : public element::PointSink {
public:
  SampleSink(int dim, std::vector<PressureSample>* out) : dim_(dim), out_(out) {}
  void add(const element::ContactPoint& p) override;

private:
  int dim_;
  std::vector<PressureSample>* out_;
};

// Collective: every rank's samples on every rank, sorted by radius.
PetscErrorCode gather_samples(MPI_Comm comm, const std::vector<PressureSample>& mine, std::vector<PressureSample>* all);

// The radius where the traction of sorted samples first turns from repulsive to attractive,
// going outward (linear between samples); 0 if it never is repulsive.
double contact_radius(const std::vector<PressureSample>& sorted);

}  // namespace cgc::assembly
