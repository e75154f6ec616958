// Maximum-likelihood fit on simulated data with known q and R: the accuracy goal of the issue
// (within 5% on average over seeds, 10,000 samples), calibrated standard errors, full R, and
// the evaluation after the fit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "cv_simulator.hpp"
#include "kalman_evaluation.hpp"
#include "kalman_fit.hpp"

using namespace tether::fit;

namespace {

CvSimulation scenario(uint64_t seed) {
  CvSimulation s;  // q = [2000, 1000], R = diag(9, 4), 30 Hz, as `tether fit simulate`
  s.samples = 10000;
  s.tracks = 4;
  s.jitter = 0.2;
  s.miss = 0.05;
  s.seed = seed;
  return s;
}

}  // namespace

TEST(KalmanFit, RecoversKnownNoiseWithinFivePercentOverSeeds) {
  // Averaged over seeds the estimates are within 5% of the truth; each one is as close as its
  // standard error says (at 10,000 samples q's is about 5%, R's about 1.5%: the precision an
  // exact maximum-likelihood estimator has here).
  const int seeds = 6;
  double mean_estimate[4] = {0, 0, 0, 0}, mean_abs_error[4] = {0, 0, 0, 0};
  for (int seed = 1; seed <= seeds; ++seed) {
    const CvSimulation s = scenario(seed);
    const KalmanFitResult r = fit_kalman(simulate_cv(s));
    ASSERT_TRUE(r.converged) << r.solver_report;
    const double est[4] = {r.model.q(0), r.model.q(1), r.model.R(0, 0), r.model.R(1, 1)};
    const double truth[4] = {s.q(0), s.q(1), s.R(0, 0), s.R(1, 1)};
    const double se[4] = {r.q_stderr(0), r.q_stderr(1), r.r_stderr(0), r.r_stderr(1)};
    for (int i = 0; i < 4; ++i) {
      mean_estimate[i] += est[i] / truth[i] / seeds;
      mean_abs_error[i] += std::abs(est[i] / truth[i] - 1) / seeds;
      EXPECT_LT(std::abs(est[i] - truth[i]), 3.5 * se[i]) << "seed " << seed << " param " << i;
      EXPECT_GT(se[i], 0.002 * truth[i]);
      EXPECT_LT(se[i], 0.08 * truth[i]);
    }
    EXPECT_EQ(r.model.R(0, 1), 0.0);
  }
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(mean_estimate[i], 1.0, 0.05) << "parameter " << i;
    EXPECT_LT(mean_abs_error[i], 0.07) << "parameter " << i;
    std::printf("parameter %d: mean estimate / truth %.4f, mean |error| %.2f%%\n", i,
                mean_estimate[i], 100 * mean_abs_error[i]);
  }
}

TEST(KalmanFit, FullRRecoversCorrelation) {
  CvSimulation s = scenario(7);
  s.R << 9.0, 3.0, 3.0, 4.0;
  const KalmanFitResult r = fit_kalman(simulate_cv(s), KalmanFitOptions{true});
  ASSERT_TRUE(r.converged) << r.solver_report << " R=" << r.model.R << " q=" << r.model.q.transpose();
  EXPECT_NEAR(r.model.R(0, 1), 3.0, 4 * r.rxy_stderr);
  EXPECT_LT(r.rxy_stderr, 0.3);
  EXPECT_NEAR(r.model.R(0, 0), 9.0, 4 * r.r_stderr(0));
  EXPECT_NEAR(r.model.q(1), 1000.0, 4 * r.q_stderr(1));
}

TEST(KalmanFit, FittedModelIsConsistentAndBeatsAWrongOne) {
  const TrackSet data = simulate_cv(scenario(3));
  const KalmanFitResult r = fit_kalman(data);
  const KalmanEvaluation after = evaluate_kalman(data, r.model);
  EXPECT_TRUE(after.nis_consistent) << after.nis_mean;
  EXPECT_NEAR(after.nis_mean, 2.0, 0.05);
  tether::filters::KalmanCvModel wrong;
  wrong.q = {20000, 20000};
  wrong.R = Eigen::Matrix2d::Identity() * 40;
  const KalmanEvaluation before = evaluate_kalman(data, wrong);
  EXPECT_FALSE(before.nis_consistent);
  EXPECT_LT(after.rmse, before.rmse);
  EXPECT_LT(after.negative_log_likelihood, before.negative_log_likelihood);
  // The optimum is a maximum of the likelihood: nudging q or R lowers it.
  for (int i = 0; i < 4; ++i) {
    tether::filters::KalmanCvModel m = r.model;
    (i < 2 ? m.q(i) : m.R(i - 2, i - 2)) *= 1.05;
    EXPECT_GT(negative_log_likelihood(data, m), r.negative_log_likelihood);
  }
}

TEST(KalmanFit, TooFewDetectionsIsAnInputError) {
  CvSimulation s;
  s.samples = 2;
  try {
    fit_kalman(simulate_cv(s));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("at least 3 detections"), std::string::npos) << e.what();
  }
}
