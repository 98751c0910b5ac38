#pragma once
// What the kernel benchmarks (contact.cpp, bodyforce.cpp) share: a coupling sink that only keeps
// the blocks from being optimised away, the median timing of a batch, the four rates of a kernel's
// table, and the neighbour surface they search.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cgc/element/contact.hpp"
#include "cgc/element/coupling.hpp"
#include "cgc/element/surface.hpp"

namespace cgc::bench {

using namespace cgc::model;
using namespace cgc::element;

template <int Rows, class Face>
class NullSink : public CouplingSink<Rows, Face> {
public:
  void add(const CouplingBlock<Rows, Face>& b) override { sum += b.block(0, 0); }
  double sum = 0;
};

// Median wall time of `reps` runs of batch() (plain <chrono>: the machine is shared and noisy).
template <class F>
double median_seconds(int reps, F&& batch) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    batch();
    t.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

// Calls per second of eval(i), i = 0 .. m - 1, the median over `reps` batches; the results add
// up in acc, which the caller prints under a condition that never holds, so that no call is
// optimised away.
template <class Eval>
double calls_per_second(int m, int reps, double& acc, Eval eval) {
  return m / median_seconds(reps, [&] {
           for (int i = 0; i < m; ++i) acc += eval(i);
         });
}

// One row of a kernel's table: against the rigid obstacle and against the neighbour surface,
// force only and linearised (with the coupling blocks, for the neighbour).
struct KernelRates {
  double rigid_force, rigid_tangent, neighbour_force, neighbour_coupling;
};

// rigid(i, linearise) and neighbour(i, linearise) run the kernel on the i-th element of a batch
// of m (moved a little each time) and return its result.
template <class Rigid, class Neighbour>
KernelRates kernel_rates(int m, int reps, Rigid rigid, Neighbour neighbour) {
  double acc = 0;
  KernelRates r;
  r.rigid_force = calls_per_second(m, reps, acc, [&](int i) { return rigid(i, Linearise::no).force(2); });
  r.rigid_tangent = calls_per_second(m, reps, acc, [&](int i) { return rigid(i, Linearise::yes).tangent(2, 2); });
  r.neighbour_force = calls_per_second(m, reps, acc, [&](int i) { return neighbour(i, Linearise::no).force(2); });
  r.neighbour_coupling =
      calls_per_second(m, reps, acc, [&](int i) { return neighbour(i, Linearise::yes).tangent(2, 2); });
  if (acc == 12345.678) std::printf("%g\n", acc);
  return r;
}

// n x n quads over [0, L]^2, wavy height, normal +z.
inline NeighbourSurface wavy_surface(int n, double L) {
  std::vector<double> coords;
  std::vector<int> conn, ids;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) {
      const double x = L * i / n, y = L * j / n;
      coords.insert(coords.end(), {x, y, 0.5 * std::sin(0.3 * x) * std::cos(0.2 * y)});
      ids.push_back(static_cast<int>(ids.size()));
    }
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int n0 = j * (n + 1) + i;
      conn.insert(conn.end(), {n0, n0 + 1, n0 + n + 2, n0 + n + 1});
    }
  return NeighbourSurface(SurfaceKind::quad3d, coords, conn, ids);
}

}  // namespace cgc::bench
