// Convergence of the body-force formulation against a flat neighbour (issue 20): a column of BF
// cells over a rigid half-space must carry the surface traction T(h) of E4 per area in the limit
// (E3 integrated through the depth). Measures the column's error against the closed form as a
// function of the volume quadrature (Gauss points per direction), the cells' depth and the law's
// cut-off, with its cost in kernel evaluations (quadrature points inside the cut-off), and the
// cut-off's effect on a rigid sphere over the flat (what the sphere scene's DMT-like case sees). Errors are in units of the maximum tension T_max = 0.497 pi w0, the scale of
// the contact tractions; the results are in bench/results/bodyforce_convergence.md.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "cgc/element/bodyforce.hpp"

using namespace cgc;
using namespace cgc::model;
using namespace cgc::element;

namespace {

// (E4) without cut-off, the closed form the column must reach.
double traction(double r) { return pi * (std::pow(r, -9) / 45 - std::pow(r, -3) / 3); }

struct Column {
  double force = 0;  // per unit area, along +z (positive: repulsive)
  long points = 0;   // kernel evaluations: quadrature points inside the cut-off
};

// Unit-area hexahedra stacked from the gap h up to `depth` in cells of depth H.
Column column(const InteractionLaw& law, double h, double H, double depth, int n) {
  const HalfSpace plane(Vec3::Zero(), Vec3(0, 0, 1));
  Column c;
  for (double z = h; z < h + depth - 1e-12; z += H) {
    if (z >= law.cutoff) break;  // the cells beyond contribute exactly zero (the assembly's filter)
    HexCell::Nodes x;
    const double top = std::min(z + H, h + depth);
    const double p[8][3] = {{0, 0, z}, {1, 0, z}, {1, 1, z}, {0, 1, z}, {0, 0, top}, {1, 0, top}, {1, 1, top}, {0, 1, top}};
    for (int i = 0; i < 8; ++i) x.col(i) << p[i][0], p[i][1], p[i][2];
    const BodyContact<HexCell> b = body_contact<HexCell>(x, law, plane, n, Linearise::no);
    c.force += b.total_force(2);
    c.points += b.active_points;
  }
  return c;
}

// The gaps swept: 0.8..3 r0 (the attractive zone the brief names) in steps of 0.05 r0.
std::vector<double> gaps() {
  std::vector<double> g;
  for (int i = 0; i <= 44; ++i) g.push_back(0.8 + 0.05 * i);
  return g;
}

// Quadrature error alone: no cut-off, a column 60 r0 deep against T(h) - T(h + 60).
void quadrature_table() {
  const InteractionLaw law;
  const double Tmax = max_tension(law), D = 60;
  std::printf("## Column quadrature error, no cut-off (column 60 r0 deep), max over h in [0.8, 3] r0, / T_max\n\n");
  std::printf("| cell depth H [r0] | n=2 | n=3 | n=4 | n=5 | n=6 | n=7 | n=8 | n=9 | n=10 | n=12 | at h = 0.637 r0, n = 6 / 8 / 10 |\n|---|");
  for (int i = 0; i < 11; ++i) std::printf("---|");
  std::printf("\n");
  for (double H : {0.25, 0.5, 1.0, 2.0}) {
    std::printf("| %.2f |", H);
    for (int n : {2, 3, 4, 5, 6, 7, 8, 9, 10, 12}) {
      double worst = 0;
      for (double h : gaps()) worst = std::max(worst, std::abs(column(law, h, H, D, n).force - (traction(h) - traction(h + D))));
      std::printf(" %.1e |", worst / Tmax);
    }
    const double he = equilibrium_gap(law), ref = -traction(he + D);
    std::printf(" %.1e / %.1e / %.1e |\n", std::abs(column(law, he, H, D, 6).force - ref) / Tmax,
                std::abs(column(law, he, H, D, 8).force - ref) / Tmax, std::abs(column(law, he, H, D, 10).force - ref) / Tmax);
  }
}

// Cost: kernel evaluations per unit area of surface for a column down to the cut-off c.
void cost_table() {
  std::printf("\n## Cost: quadrature points (kernel evaluations) per r0^2 of surface, column from h = 0.8 r0 to the cut-off\n\n");
  std::printf("| H [r0] | n | c = 10 | c = 20 | c = 40 | 2D axisymmetric (n^2 per cell), c = 20, per r0 of radius |\n|---|---|---|---|---|---|\n");
  for (double H : {0.25, 0.5, 1.0})
    for (int n : {4, 6, 8, 10}) {
      std::printf("| %.2f | %d |", H, n);
      for (double c : {10.0, 20.0, 40.0}) std::printf(" %ld |", column(scene_law(1.0, c), 0.8, H, 100, n).points);
      std::printf(" %ld |\n", column(scene_law(1.0, 20.0), 0.8, H, 100, n).points / n);
    }
}

// Cut-off: the scenes' law (taper over the last tenth), a converged column (H = 0.25, n = 10)
// against T(h) without cut-off. The column misses m = int_{0.9c}^{c} B (1 - s) dz + T(c), between
// T(c) and T(0.9c): ~ pi w0 / (3 c^3), the same at every gap inside the cut.
void cutoff_table() {
  std::printf("\n## Cut-off error of a converged column (H = 0.25 r0, n = 10), max over h in [0.8, 3] r0, / T_max\n\n");
  std::printf("| cut-off c [r0] | BF column | bound |T(0.9 c)| / T_max | SF face at the same c |\n|---|---|---|---|\n");
  for (double c : {5.0, 8.0, 10.0, 15.0, 20.0, 30.0, 40.0, 60.0}) {
    const InteractionLaw law = scene_law(1.0, c);
    double worst = 0, sf = 0;
    for (double h : gaps()) {
      worst = std::max(worst, std::abs(column(law, h, 0.25, c, 10).force - traction(h)));
      sf = std::max(sf, std::abs(surface_traction(law, h).value - traction(h)));
    }
    std::printf("| %.0f | %.2e | %.2e | %.1e |\n", c, worst / max_tension(law), std::abs(traction(0.9 * c)) / max_tension(law),
                sf / max_tension(law));
  }
}

// int_a^b f by composite Gauss-Legendre (8 points) on panels of width <= 0.01 r0 (the law varies
// on ~0.1 r0 near contact): converged far below the differences printed.
template <class F>
double integrate(F f, double a, double b) {
  static const double x[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363};
  static const double w[4] = {0.3626837833783620, 0.3137066053399000, 0.2223810344533745, 0.1012285362903763};
  const int panels = static_cast<int>(std::ceil((b - a) / 0.01));
  double sum = 0;
  for (int p = 0; p < panels; ++p) {
    const double lo = a + (b - a) * p / panels, hi = a + (b - a) * (p + 1) / panels, m = 0.5 * (lo + hi), r = 0.5 * (hi - lo);
    for (int i = 0; i < 4; ++i) sum += r * w[i] * (f(m - r * x[i]) + f(m + r * x[i]));
  }
  return sum;
}

// A rigid sphere of radius R over the flat at the smallest gap h0: its columns at radius rho see
// the gap h with 2 pi rho d rho = 2 pi (R - (h - h0)) dh (exact for the lower hemisphere; the
// Derjaguin sum for R >> r0). SF: P = 2 pi int T s (R - h + h0) dh; BF, a column at gap h carrying
// int_h B s dz, summed with the order swapped: P = 2 pi int B s [R (z - h0) - (z - h0)^2 / 2] dz.
// The pull-off is the least P over h0; R = 52.5 r0 is the sphere scene's gamma_L.
void sphere_table() {
  const double R = 52.5;
  std::printf("\n## Rigid sphere (R = 52.5 r0) over the flat: least P / (2 pi R dgamma), BF and SF with the cut-off c\n\n");
  std::printf("| cut-off c [r0] | SF | BF | BF / SF(c) - 1 | BF / SF(none) - 1 |\n|---|---|---|---|---|\n");
  auto least = [&](const InteractionLaw& law, bool body) {
    const double end = std::min(law.cutoff, R);  // the hemisphere's columns reach h - h0 = R at most
    double p = std::numeric_limits<double>::infinity();
    for (double h0 = 0.55; h0 <= 1.0; h0 += 0.0025)
      p = std::min(p, body ? integrate([&](double z) { return body_force(law, z).value * (R * (z - h0) - 0.5 * (z - h0) * (z - h0)); }, h0, h0 + end)
                           : integrate([&](double h) { return surface_traction(law, h).value * (R - h + h0); }, h0, h0 + end));
    return p / (R * work_of_adhesion(law));
  };
  const double sf_none = least(InteractionLaw{}, false);
  for (double c : {10.0, 15.0, 20.0, 30.0, 40.0, 1e300}) {
    const InteractionLaw law = scene_law(1.0, c);
    const double sf = least(law, false), bf = least(law, true);
    if (c > 1e299) std::printf("| none |");
    else std::printf("| %.0f |", c);
    std::printf(" %.5f | %.5f | %+.2e | %+.2e |\n", sf, bf, bf / sf - 1, bf / sf_none - 1);
  }
}

}  // namespace

int main() {
  quadrature_table();
  cost_table();
  cutoff_table();
  sphere_table();
  return 0;
}
