#include "chi_square.hpp"

#include <cmath>
#include <stdexcept>

namespace tether::fit {
namespace {

// Regularised lower incomplete gamma P(a, x): series below a+1, Lentz continued fraction
// for Q = 1 - P above (Numerical Recipes 6.2).
double gamma_p(double a, double x) {
  if (x <= 0) return 0;
  const double log_prefix = a * std::log(x) - x - std::lgamma(a);
  if (x < a + 1) {
    double term = 1 / a, sum = term;
    for (int n = 1; n < 100000; ++n) {
      term *= x / (a + n);
      sum += term;
      if (std::abs(term) < std::abs(sum) * 1e-15) break;
    }
    return sum * std::exp(log_prefix);
  }
  const double tiny = 1e-300;
  double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
  for (int i = 1; i < 100000; ++i) {
    const double an = -i * (i - a);
    b += 2;
    d = an * d + b;
    if (std::abs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::abs(c) < tiny) c = tiny;
    d = 1 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1) < 1e-15) break;
  }
  return 1 - std::exp(log_prefix) * h;
}

}  // namespace

double chi_square_cdf(double x, double dof) { return gamma_p(dof / 2, x / 2); }

double chi_square_quantile(double p, double dof) {
  if (!(p > 0 && p < 1) || !(dof > 0))
    throw std::invalid_argument("chi_square_quantile: need 0 < p < 1 and dof > 0");
  // Bracket around the mean, then bisect: the cdf is monotone, 200 halvings reach double
  // precision for any bracket.
  double lo = 0, hi = dof + 10 * std::sqrt(2 * dof) + 10;
  while (chi_square_cdf(hi, dof) < p) hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-13 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (chi_square_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace tether::fit
