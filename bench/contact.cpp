// Cost of the SF contact face kernel (contact.hpp) and of the neighbour search (surface.hpp), and
// the quadrature error of the face integral against its closed form, to choose the default rule.
// Times are medians over repetitions of a batch (plain <chrono>).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "cgc/element/contact.hpp"
#include "kernel_bench.hpp"

using namespace cgc;
using namespace cgc::model;
using namespace cgc::element;
using namespace cgc::bench;

namespace {

class HalfSpace : public RigidObstacle {
public:
  Closest closest(const Vec3& x) const override {
    Closest c;
    c.r = x(2) - position(2);
    c.n_p = c.dr_dx = Vec3(0, 0, 1);
    c.dn_dx.setZero();
    return c;
  }
};

QuadFace::Nodes face_down(const Vec3& o, double a, double gap) {
  QuadFace::Nodes x;
  x.col(0) = o + Vec3(0, 0, gap);
  x.col(1) = o + Vec3(0, a, gap + 0.1);
  x.col(2) = o + Vec3(a, a, gap + 0.05);
  x.col(3) = o + Vec3(a, 0, gap);
  return x;
}

void bench_kernel() {
  InteractionLaw law;
  law.cutoff = 5.0;
  law.taper = 1.0;
  const HalfSpace plane;
  const NeighbourSurface s = wavy_surface(64, 64.0);  // 4096 elements of size r0
  NullSink<QuadFace::ndof, QuadFace> sink;
  std::printf("# face kernel: 3D quad face of side 1 r0 at gap ~0.8 r0, cut-off 5 r0\n");
  std::printf("n_gauss  rigid_force[1/s]  rigid_force+tangent[1/s]  neighbour_force[1/s]  neighbour_force+tangent+coupling[1/s]\n");
  for (int n : {2, 4, 6, 8, 12}) {
    const KernelRates r = kernel_rates(
        20000 / (n * n) + 50, 9,
        [&](int i, Linearise lin) { return face_contact<QuadFace>(face_down(Vec3(0.001 * i, 0, 0), 1.0, 0.8), law, plane, n, lin); },
        [&](int i, Linearise lin) {
          return face_contact<QuadFace>(face_down(Vec3(20 + 0.01 * i, 20, 0.5), 1.0, 0.8), law, s, n, lin,
                                        lin == Linearise::yes ? &sink : nullptr);
        });
    std::printf("%7d  %16.4g  %24.4g  %20.4g  %37.4g\n", n, r.rigid_force, r.rigid_tangent, r.neighbour_force,
                r.neighbour_coupling);
  }
  if (sink.sum == 12345.678) std::printf("%g\n", sink.sum);
}

void bench_search() {
  std::printf("\n# neighbour search per query: wavy quad surface, n x n elements of size 1 r0\n");
  std::printf("elements  bucket_near[us]  bucket_cutoff_miss[us]  bucket_far_unbounded[us]  brute[us]\n");
  std::mt19937 rng(1);
  for (int n : {16, 32, 64, 128}) {
    const NeighbourSurface s = wavy_surface(n, n);
    std::uniform_real_distribution<double> ux(0, n), uz(-1.0, 3.0), uf(20, 40);
    const int q = 20000;
    std::vector<Vec3> near(q), miss(q), far(q);
    for (int i = 0; i < q; ++i) {
      near[i] = Vec3(ux(rng), ux(rng), uz(rng));
      miss[i] = Vec3(ux(rng), ux(rng), 6.5 + uz(rng));  // beyond a 5 r0 cut-off
      far[i] = Vec3(ux(rng), ux(rng), uf(rng));
    }
    double acc = 0;
    const double tn = median_seconds(5, [&] { for (const Vec3& x : near) acc += s.project_within(x, 5.0)->closest.r; });
    const double tm = median_seconds(5, [&] { for (const Vec3& x : miss) acc += s.project_within(x, 5.0).has_value(); });
    const double tf = median_seconds(5, [&] { for (const Vec3& x : far) acc += s.project(x).closest.r; });
    const int qb = std::max(200, q * 16 * 16 / (n * n));
    const double tb = median_seconds(3, [&] { for (int i = 0; i < qb; ++i) acc += s.project_brute_force(near[i % q]).closest.r; });
    std::printf("%8d  %15.3f  %22.3f  %24.3f  %9.3f\n", n * n, 1e6 * tn / q, 1e6 * tm / q, 1e6 * tf / q, 1e6 * tb / qb);
    if (acc == 12345.678) std::printf("%g\n", acc);
  }
}

// Relative error of the normal force of a square face of side L tilted by theta over a half-space,
// lowest edge at the equilibrium gap, against the closed form (law without cut-off).
void quadrature_error() {
  std::printf("\n# quadrature error of a tilted square face (side L r0, tilt theta, lowest gap 15^(-1/6) r0)\n");
  std::printf("L[r0]  theta[deg]  n=2  n=3  n=4  n=6  n=8  n=12\n");
  const InteractionLaw law;
  const double h0 = equilibrium_gap(law);
  auto F = [](double r) { return pi * (-std::pow(r, -8) / 360 + std::pow(r, -2) / 6); };
  const HalfSpace plane;
  for (double L : {0.5, 1.0, 2.0, 4.0})
    for (double deg : {5.0, 22.0, 45.0}) {
      const double th = deg * pi / 180, c = std::cos(th), s = std::sin(th);
      QuadFace::Nodes x;
      x.col(0) << 0, 0, h0;
      x.col(1) << 0, L, h0;
      x.col(2) << L * c, L, h0 + L * s;
      x.col(3) << L * c, 0, h0 + L * s;
      const double P = L / std::tan(th) * (F(h0 + L * s) - F(h0));
      std::printf("%5.1f  %10.0f", L, deg);
      for (int n : {2, 3, 4, 6, 8, 12})
        std::printf("  %8.1e", std::abs(face_contact<QuadFace>(x, law, plane, n, Linearise::no).normal_force / P - 1));
      std::printf("\n");
    }
}

}  // namespace

int main() {
  bench_kernel();
  bench_search();
  quadrature_error();
  return 0;
}
