// The chi-square quantiles behind the NIS consistency test, against published tables.
#include <gtest/gtest.h>

#include <cmath>

#include "chi_square.hpp"

using tether::fit::chi_square_cdf;
using tether::fit::chi_square_quantile;

TEST(ChiSquare, QuantilesMatchTables) {
  EXPECT_NEAR(chi_square_quantile(0.95, 2), 5.99146, 1e-5);
  EXPECT_NEAR(chi_square_quantile(0.975, 2), 7.37776, 1e-5);
  EXPECT_NEAR(chi_square_quantile(0.025, 10), 3.24697, 1e-5);
  EXPECT_NEAR(chi_square_quantile(0.975, 100), 129.561, 1e-3);
  EXPECT_NEAR(chi_square_quantile(0.025, 20000), 19609.905, 1e-2);  // 2 x 10,000 innovations
}

TEST(ChiSquare, CdfInvertsQuantile) {
  for (double dof : {1.0, 2.0, 7.0, 300.0, 5e4})
    for (double p : {0.001, 0.025, 0.5, 0.975, 0.999})
      EXPECT_NEAR(chi_square_cdf(chi_square_quantile(p, dof), dof), p, 1e-9);
  EXPECT_NEAR(chi_square_cdf(2.0, 2), 1 - std::exp(-1.0), 1e-12);  // exponential for 2 dof
}

TEST(ChiSquare, RejectsBadArguments) {
  EXPECT_THROW(chi_square_quantile(0, 2), std::invalid_argument);
  EXPECT_THROW(chi_square_quantile(0.5, -1), std::invalid_argument);
}
