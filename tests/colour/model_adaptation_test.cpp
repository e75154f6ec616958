// Adaptive models (eq. 4) and the accommodation rate rule.
#include <gtest/gtest.h>

#include <random>

#include "model_adaptation.hpp"

using namespace tether::colour;

TEST(ModelAdaptation, RateFollowsAreaSimilarity) {
  const AdaptationRule rule;  // 0.05 / 0.025 / 0
  EXPECT_DOUBLE_EQ(accommodation_rate({100, 400}, {95, 390}, 100, rule), 0.05);
  EXPECT_DOUBLE_EQ(accommodation_rate({100, 400}, {75, 400}, 100, rule), 0.025);  // face 0.75
  EXPECT_DOUBLE_EQ(accommodation_rate({100, 400}, {100, 220}, 100, rule), 0);     // shirt 0.55
  EXPECT_DOUBLE_EQ(accommodation_rate({100, 400}, {0, 0}, 100, rule), 0);         // no previous
}

TEST(ModelAdaptation, SmallFaceAgainstTheReferenceFreezesTheModel) {
  const AdaptationRule rule;
  EXPECT_DOUBLE_EQ(accommodation_rate({20, 80}, {20, 80}, 100, rule), 0);    // 0.2 < 0.3
  EXPECT_DOUBLE_EQ(accommodation_rate({40, 80}, {40, 80}, 100, rule), 0.05);
  EXPECT_DOUBLE_EQ(accommodation_rate({20, 80}, {20, 80}, 0, rule), 0.05);  // no reference
}

TEST(ModelAdaptation, EquationFour) {
  GaussianColourModel prev, meas;
  prev.mu = {0.4, 0.3};
  prev.Sigma << 1e-3, 0, 0, 2e-3;
  meas.mu = {0.5, 0.4};
  meas.Sigma << 3e-3, 1e-3, 1e-3, 4e-3;
  const auto m = adapt_model(prev, meas, 0.05);
  EXPECT_NEAR(m.mu(0), 0.05 * 0.5 + 0.95 * 0.4, 1e-15);
  EXPECT_NEAR(m.mu(1), 0.05 * 0.4 + 0.95 * 0.3, 1e-15);
  EXPECT_NEAR(m.Sigma(0, 0), 0.05 * 3e-3 + 0.95 * 1e-3, 1e-15);
  EXPECT_NEAR(m.Sigma(0, 1), 0.05 * 1e-3, 1e-15);
  EXPECT_NEAR(m.Sigma(1, 1), 0.05 * 4e-3 + 0.95 * 2e-3, 1e-15);
  EXPECT_EQ(adapt_model(prev, meas, 0).mu, prev.mu);
  EXPECT_EQ(adapt_model(prev, GaussianColourModel{}, 0.05).mu, prev.mu);  // invalid measurement
}

TEST(ModelAdaptation, TruncatedVarianceFactorMatchesSampling) {
  EXPECT_NEAR(truncated_variance_factor(1e6), 1.0, 1e-9);
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0, 1);
  const double c = -2 * std::log(0.1);  // threshold 0.1
  double sum = 0;
  int kept = 0;
  for (int i = 0; i < 200000; ++i) {
    const double x = n(rng), y = n(rng);
    if (x * x + y * y <= c) {
      sum += x * x;
      ++kept;
    }
  }
  EXPECT_NEAR(truncated_variance_factor(c), sum / kept, 0.01);
}
