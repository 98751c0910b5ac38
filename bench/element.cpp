// Micro-benchmark of the Q1P0 element kernels: evaluations per second of force + tangent (finite
// kinematics) for a fixed distorted, deformed hex and axisymmetric quad. Prints the median over
// repetitions. Usage: bench_element [evaluations per repetition] [repetitions]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <vector>

#include "cgc/element/q1p0.hpp"

namespace {

template <class Eval>
double median_rate(Eval eval, long n, int reps, double& sink) {
  std::vector<double> rates;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = 0; i < n; ++i) sink += eval();
    const auto t1 = std::chrono::steady_clock::now();
    rates.push_back(n / std::chrono::duration<double>(t1 - t0).count());
  }
  std::sort(rates.begin(), rates.end());
  return rates[rates.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const long n = argc > 1 ? std::atol(argv[1]) : 200000;
  const int reps = argc > 2 ? std::atoi(argv[2]) : 7;
  std::mt19937 gen(1);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  const cgc::model::NeoHookean mat{1.0, 0.499};

  cgc::element::HexCoords X, x;
  const int s[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                       {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
  for (int a = 0; a < 8; ++a)
    for (int i = 0; i < 3; ++i) {
      X(i, a) = 0.5 * s[a][i] + u(gen);
      x(i, a) = (1.0 + 0.2 * i) * X(i, a) + u(gen);
    }
  cgc::element::AxisymCoords Xa, xa;
  const int q[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  for (int a = 0; a < 4; ++a) {
    Xa(0, a) = 1.5 + 0.5 * q[a][0] + u(gen);
    Xa(1, a) = 0.5 * q[a][1] + u(gen);
    xa(0, a) = 1.1 * Xa(0, a) + u(gen);
    xa(1, a) = 0.9 * Xa(1, a) + u(gen);
  }

  double sink = 0;
  cgc::element::HexVector f;
  cgc::element::HexMatrix K;
  const double hex = median_rate(
      [&] {
        double e;
        if (cgc::element::hex_q1p0(mat, cgc::element::Kinematics::finite, X, x, e, f, &K) != cgc::element::ElementStatus::ok)
          std::abort();
        return e + K(5, 7);
      },
      n, reps, sink);
  cgc::element::AxisymVector fa;
  cgc::element::AxisymMatrix Ka;
  const double axi = median_rate(
      [&] {
        double e;
        if (cgc::element::axisym_q1p0(mat, cgc::element::Kinematics::finite, Xa, xa, e, fa, &Ka) !=
            cgc::element::ElementStatus::ok)
          std::abort();
        return e + Ka(3, 5);
      },
      4 * n, reps, sink);
  std::printf("kernel,evaluations_per_second,microseconds_per_evaluation\n");
  std::printf("hex_q1p0_force_tangent_finite,%.4g,%.4g\n", hex, 1e6 / hex);
  std::printf("axisym_q1p0_force_tangent_finite,%.4g,%.4g\n", axi, 1e6 / axi);
  std::fprintf(stderr, "(checksum %g over %d repetitions of %ld / %ld evaluations)\n", sink, reps,
               n, 4 * n);
  return 0;
}
