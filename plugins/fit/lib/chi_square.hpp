// Chi-square distribution for the NIS consistency test (Bar-Shalom, Li, Kirubarajan 5.4.2).
#pragma once

namespace tether::fit {

/// P(X <= x) for X ~ chi-square(dof): the regularised lower incomplete gamma P(dof/2, x/2).
double chi_square_cdf(double x, double dof);
/// The x with chi_square_cdf(x, dof) = p, 0 < p < 1.
double chi_square_quantile(double p, double dof);

}  // namespace tether::fit
