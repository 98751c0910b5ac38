// A downstream user's program: links the installed cgc and calls the Maugis-Dugdale oracle.
// Check: the load-control pull-off tends to JKR's -1.5 pi w R; at lambda = 1000 the correction
// -0.164/lambda^2 is 1.6e-7, so 1e-6 relative must hold.
#include <cgc/model/maugis.hpp>
#include <cgc/core/version.hpp>
#include <cmath>
#include <cstdio>

int main() {
  cgc::model::maugis::Parameters p;
  p.R = 52.5;
  p.E1 = p.E2 = 1.0;
  p.dgamma = 0.0838510144471;
  p.lambda = 1000.0;
  const cgc::model::maugis::Model model(p);
  const double pbar = model.load_control_pulloff().P / model.force_scale();
  std::printf("cgc %s: Maugis pull-off at lambda = 1000: P/(pi w R) = %.9f (JKR -1.5)\n", cgc::version(), pbar);
  return std::abs(pbar + 1.5) < 1.5e-6 ? 0 : 1;
}
