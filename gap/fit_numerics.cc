#include "gap/fit_numerics.h"

namespace cemdem::gap::numerics {

double gamma_p(double a, double x) {
  if (x <= 0)
    return 0;
  const double ln_front = -x + a * std::log(x) - std::lgamma(a);
  if (x < a + 1) {
    double term = 1 / a, sum = term;
    for (int i = 1; i < 10000 && std::abs(term) > 1e-17 * std::abs(sum); ++i) {
      term *= x / (a + i);
      sum += term;
    }
    return sum * std::exp(ln_front);
  }
  // Q(a, x) by its continued fraction, modified Lentz.
  const double tiny = 1e-300;
  double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
  for (int i = 1; i < 10000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    d = std::abs(d) < tiny ? tiny : d;
    c = b + an / c;
    c = std::abs(c) < tiny ? tiny : c;
    d = 1 / d;
    const double step = d * c;
    h *= step;
    if (std::abs(step - 1) < 1e-16)
      break;
  }
  return 1 - std::exp(ln_front) * h;
}

} // namespace cemdem::gap::numerics
