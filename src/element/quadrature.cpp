#include "cgc/element/quadrature.hpp"

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <string>

#include <gsl/gsl_integration.h>

namespace cgc::element {

const GaussRule& gauss_legendre(int n, int n_max, const char* who) {
  static const std::array<GaussRule, max_gauss_legendre> rules = [] {
    std::array<GaussRule, max_gauss_legendre> r;
    for (int k = 1; k <= max_gauss_legendre; ++k) {
      const std::unique_ptr<gsl_integration_glfixed_table, void (*)(gsl_integration_glfixed_table*)>
          table(gsl_integration_glfixed_table_alloc(k), gsl_integration_glfixed_table_free);
      for (int i = 0; i < k; ++i) gsl_integration_glfixed_point(-1, 1, i, &r[k - 1].x[i], &r[k - 1].w[i], table.get());
    }
    return r;
  }();
  if (n < 1 || n > std::min(n_max, max_gauss_legendre))
    throw std::invalid_argument(std::string(who) + ": n_gauss must be in [1, " + std::to_string(n_max) +
                                "], got " + std::to_string(n));
  return rules[n - 1];
}

}  // namespace cgc::element
