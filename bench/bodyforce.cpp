// Cost of the BF contact cell kernel (bodyforce.hpp) against a rigid half-space and a deformable
// neighbour surface, and the depth quadrature error of a flat layer against its closed form, to
// choose the Gauss rule. Times are medians over repetitions of a batch (plain <chrono>).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "cgc/element/bodyforce.hpp"
#include "kernel_bench.hpp"

using namespace cgc;
using namespace cgc::model;
using namespace cgc::element;
using namespace cgc::bench;

namespace {

// A slightly distorted cube of side a with its lowest corner at o + (0, 0, gap).
HexCell::Nodes cube(const Vec3& o, double a, double gap) {
  HexCell::Nodes x;
  const double c[8][3] = {{0, 0, 0}, {a, 0, 0.1}, {a, a, 0.05}, {0, a, 0}, {0, 0, a}, {a, 0, a}, {a, a, a + 0.1}, {0, a, a}};
  for (int i = 0; i < 8; ++i) x.col(i) = o + Vec3(c[i][0], c[i][1], gap + c[i][2]);
  return x;
}

void bench_kernel() {
  InteractionLaw law;
  law.cutoff = 5.0;
  law.taper = 1.0;
  const HalfSpace plane(Vec3::Zero(), Vec3(0, 0, 1));
  const NeighbourSurface s = wavy_surface(64, 64.0);  // 4096 elements of size r0
  NullSink<HexCell::ndof, QuadFace> sink;
  std::printf("# BF cell kernel: hexahedron of side 1 r0 at gap ~0.8 r0 (all points inside the 5 r0 cut-off)\n");
  std::printf("n_gauss  points  rigid_force[1/s]  rigid_force+tangent[1/s]  neighbour_force[1/s]  neighbour_force+tangent+coupling[1/s]\n");
  for (int n : {2, 4, 6, 8}) {
    const KernelRates r = kernel_rates(
        40000 / (n * n * n) + 20, 7,
        [&](int i, Linearise lin) { return body_contact<HexCell>(cube(Vec3(0.001 * i, 0, 0), 1.0, 0.8), law, plane, n, lin); },
        [&](int i, Linearise lin) {
          return body_contact<HexCell>(cube(Vec3(20 + 0.01 * i, 20, 0.5), 1.0, 0.8), law, s, n, lin,
                                       lin == Linearise::yes ? &sink : nullptr);
        });
    std::printf("%7d  %6d  %16.4g  %24.4g  %20.4g  %37.4g\n", n, n * n * n, r.rigid_force, r.rigid_tangent,
                r.neighbour_force, r.neighbour_coupling);
  }
  if (sink.sum == 12345.678) std::printf("%g\n", sink.sum);
  std::printf("\n# the same at n = 6 for cells beyond the cut-off (every point skipped), and the axisymmetric cell\n");
  double acc = 0;
  auto rate = [&](auto eval) { return calls_per_second(2000, 7, acc, eval); };
  const double far_rigid = rate([&](int i) {
    return body_contact<HexCell>(cube(Vec3(0.001 * i, 0, 0), 1.0, 5.5), law, plane, 6, Linearise::yes).force(2);
  });
  const double far_neighbour = rate([&](int i) {
    return body_contact<HexCell>(cube(Vec3(20 + 0.01 * i, 20, 0.5), 1.0, 5.5), law, s, 6, Linearise::yes).force(2);
  });
  const double within = rate([&](int i) {
    return static_cast<double>(cell_within<HexCell>(cube(Vec3(20 + 0.01 * i, 20, 0.5), 1.0, 5.5), s, law.cutoff));
  });
  AxisymCell::Nodes q;
  q << 1.0, 2.0, 2.0, 1.0, 0.8, 0.9, 1.8, 1.8;
  const double axi = rate([&](int i) {
    AxisymCell::Nodes y = q;
    y(0, 0) += 1e-4 * i;
    return body_contact<AxisymCell>(y, law, plane, 6, Linearise::yes).tangent(1, 1);
  });
  std::printf("hex beyond cut-off, rigid, force+tangent:      %10.4g /s\n", far_rigid);
  std::printf("hex beyond cut-off, neighbour, force+tangent:  %10.4g /s\n", far_neighbour);
  std::printf("cell_within, neighbour (beyond):              %10.4g /s\n", within);
  std::printf("axisymmetric cell, rigid, force+tangent:       %10.4g /s\n", axi);
  if (acc == 12345.678) std::printf("%g\n", acc);
}

// Depth quadrature error of a flat layer of thickness H at gap h over a half-space: the absolute
// error of the force per area, in units of pi w0 (the scale of E4), against T(h) - T(h + H).
void quadrature_error() {
  std::printf("\n# depth quadrature error of a flat layer (thickness H, gap h): |F - F_exact| / (pi w0 area)\n");
  std::printf("H[r0]  h[r0]  n=2  n=4  n=6  n=8  n=10  n=12\n");
  const InteractionLaw law;
  const HalfSpace plane(Vec3::Zero(), Vec3(0, 0, 1));
  auto T = [](double r) { return pi * (std::pow(r, -9) / 45 - std::pow(r, -3) / 3); };
  for (double H : {0.25, 0.5, 1.0, 2.0})
    for (double h : {equilibrium_gap(law), 0.8, 1.2}) {
      HexCell::Nodes x;
      const double c[8][3] = {{0, 0, h}, {1, 0, h}, {1, 1, h}, {0, 1, h}, {0, 0, h + H}, {1, 0, h + H}, {1, 1, h + H}, {0, 1, h + H}};
      for (int i = 0; i < 8; ++i) x.col(i) << c[i][0], c[i][1], c[i][2];
      const double P = T(h) - T(h + H);
      std::printf("%5.2f  %5.3f", H, h);
      for (int n : {2, 4, 6, 8, 10, 12})
        std::printf("  %8.1e", std::abs(body_contact<HexCell>(x, law, plane, n, Linearise::no).total_force(2) - P) / pi);
      std::printf("\n");
    }
}

}  // namespace

int main() {
  bench_kernel();
  quadrature_error();
  return 0;
}
