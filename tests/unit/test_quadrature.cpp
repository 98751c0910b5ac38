// The Gauss-Legendre rules against their defining property.
#include <catch2/catch.hpp>

#include <cmath>
#include <stdexcept>

#include "cgc/element/quadrature.hpp"

TEST_CASE("quadrature: the n-point Gauss-Legendre rule integrates x^k on [-1, 1] exactly for k < 2n", "[quadrature]") {
  // Exactly up to rounding: n terms of weights below 2 times |x|^k <= 1, against integrals of
  // 2 / (k + 1) >= 2 / 64, so 1e-13 relative leaves room for the tables' last digits.
  for (int n = 1; n <= cgc::element::max_gauss_legendre; ++n) {
    const cgc::element::GaussRule& g = cgc::element::gauss_legendre(n, cgc::element::max_gauss_legendre, "test");
    for (int k = 0; k < 2 * n; ++k) {
      double sum = 0;
      for (int i = 0; i < n; ++i) sum += g.w[i] * std::pow(g.x[i], k);
      CAPTURE(n, k);
      CHECK(sum == Approx(k % 2 ? 0.0 : 2.0 / (k + 1)).epsilon(1e-13).margin(1e-14));
    }
    // and x^2n with the rule's closed-form error 2^(2n+1) (n!)^4 / ((2n + 1) ((2n)!)^2), where
    // that is well above rounding (above 1e-10, for n up to 9, the sum's rounding of 1e-16 is
    // below 1e-6 of it).
    double sum = 0, error = std::pow(2.0, 2 * n + 1) / (2 * n + 1);
    for (int i = 0; i < n; ++i) sum += g.w[i] * std::pow(g.x[i], 2 * n);
    for (int m = 1; m <= n; ++m) error *= (static_cast<double>(m) / (n + m)) * (static_cast<double>(m) / (n + m));
    if (error > 1e-10) CHECK(2.0 / (2 * n + 1) - sum == Approx(error).epsilon(1e-4));
  }
}

TEST_CASE("quadrature: an order outside the caller's range is refused, naming the caller", "[quadrature]") {
  CHECK_THROWS_AS(cgc::element::gauss_legendre(0, 16, "body_contact"), std::invalid_argument);
  CHECK_THROWS_AS(cgc::element::gauss_legendre(17, 16, "body_contact"), std::invalid_argument);
  CHECK_THROWS_AS(cgc::element::gauss_legendre(cgc::element::max_gauss_legendre + 1, 1000, "x"), std::invalid_argument);
  CHECK_THROWS_WITH(cgc::element::gauss_legendre(17, 16, "body_contact"), Catch::Contains("body_contact") && Catch::Contains("[1, 16]"));
}
