// Gauss-Legendre rules on [-1, 1], shared by the surface (contact) and body (bodyforce)
// integrations of the interaction law, whose orders are options.
#pragma once

#include <array>

namespace cgc::element {

constexpr int max_gauss_legendre = 32;

struct GaussRule {
  std::array<double, max_gauss_legendre> x{}, w{};  // the first n points and weights
};

// The n-point rule (built once, from GSL's tables) for n in [1, n_max], the caller's range
// (n_max <= max_gauss_legendre); throws std::invalid_argument naming `who` otherwise.
const GaussRule& gauss_legendre(int n, int n_max, const char* who);

}  // namespace cgc::element
