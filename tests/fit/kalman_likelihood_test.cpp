// The prediction-error-decomposition likelihood used by `tether fit kalman` against a direct
// computation: the stacked measurements of a short track are jointly normal, and with a
// diffuse initial state the likelihood of detections 3..n given 1..2 is the limit
//   L(z_1..n) - L(z_1..2),  L(z) = -1/2 [log|S0| + log|X^T S0^-1 X| + z^T M z + m log 2pi],
// M = S0^-1 - S0^-1 X (X^T S0^-1 X)^-1 X^T S0^-1 (Woodbury as the prior variance grows), with
// S0 the covariance from process and measurement noise and X the map from the initial state.
#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <Eigen/Dense>
#include <cmath>

#include "cv_likelihood.hpp"
#include "cv_simulator.hpp"
#include "kalman_evaluation.hpp"
#include "kalman_fit.hpp"

namespace {

using tether::filters::KalmanCvModel;
using tether::fit::Detection;
using tether::fit::Track;

double dense_diffuse_log_likelihood(const std::vector<Detection>& z, const KalmanCvModel& m) {
  const int n = static_cast<int>(z.size());
  const Eigen::Matrix<double, 2, 4> C = m.C();
  Eigen::MatrixXd S0(2 * n, 2 * n), X(2 * n, 4);
  Eigen::VectorXd y(2 * n);
  for (int k = 0; k < n; ++k) {
    X.block<2, 4>(2 * k, 0) = C * m.A(z[k].t - z[0].t);
    y.segment<2>(2 * k) = z[k].z;
    for (int j = 0; j <= k; ++j) {
      // Cov(w_j, w_k) = Q(t_j - t_1) A(t_k - t_j)^T, w_k the noise accumulated since t_1.
      const Eigen::Matrix4d Qj = z[j].t > z[0].t ? m.Q(z[j].t - z[0].t) : Eigen::Matrix4d::Zero();
      Eigen::Matrix2d block = C * Qj * m.A(z[k].t - z[j].t).transpose() * C.transpose();
      if (j == k) block += m.R;
      S0.block<2, 2>(2 * j, 2 * k) = block;
      S0.block<2, 2>(2 * k, 2 * j) = block.transpose();
    }
  }
  const Eigen::LDLT<Eigen::MatrixXd> S0f(S0);
  const Eigen::MatrixXd SiX = S0f.solve(X);
  const Eigen::Matrix4d XtSiX = X.transpose() * SiX;
  const Eigen::VectorXd Siy = S0f.solve(y);
  const double quad = y.dot(Siy) - (SiX.transpose() * y).dot(XtSiX.ldlt().solve(SiX.transpose() * y));
  const double logdet_S0 = S0f.vectorD().array().log().sum();
  const double logdet_XtSiX = std::log(XtSiX.determinant());
  return -0.5 * (logdet_S0 + logdet_XtSiX + quad + 2 * n * std::log(2 * M_PI));
}

// A short track with uneven steps and two missed detections.
Track short_track() {
  Track t;
  t.name = t.file = "test";
  const double times[] = {0.0, 0.031, 0.070, 0.101, 0.135, 0.170, 0.199, 0.241, 0.270, 0.305};
  const double xs[] = {100, 101.9, 103.1, 0, 107.2, 108.8, 0, 113.0, 114.1, 116.5};
  const double ys[] = {50, 49.1, 48.8, 0, 47.0, 47.3, 0, 45.2, 44.0, 44.4};
  for (int i = 0; i < 10; ++i) {
    Detection d;
    d.t = times[i];
    d.z = {xs[i], ys[i]};
    d.present = xs[i] != 0;
    t.steps.push_back(d);
  }
  return t;
}

std::vector<Detection> present(const Track& t) {
  std::vector<Detection> out;
  for (const Detection& d : t.steps)
    if (d.present) out.push_back(d);
  return out;
}

double filter_nll(const Track& t, const KalmanCvModel& m, int* terms) {
  tether::fit::CvNoise<double> n{m.q, m.R};
  *terms = 0;
  return tether::fit::track_negative_log_likelihood(t, n, terms);
}

void expect_matches_dense(const KalmanCvModel& m) {
  const Track t = short_track();
  const std::vector<Detection> z = present(t);
  const double dense = -(dense_diffuse_log_likelihood(z, m) -
                         dense_diffuse_log_likelihood({z[0], z[1]}, m));
  int terms = 0;
  const double kalman = filter_nll(t, m, &terms);
  EXPECT_EQ(terms, static_cast<int>(z.size()) - 2);
  EXPECT_NEAR(kalman, dense, 1e-8 * std::abs(dense) + 1e-9);
}

}  // namespace

TEST(KalmanLikelihood, MatchesDenseNormalDiagonalR) {
  KalmanCvModel m;
  m.q = {800, 300};
  m.R = Eigen::Vector2d(2.5, 1.2).asDiagonal();
  expect_matches_dense(m);
}

TEST(KalmanLikelihood, MatchesDenseNormalFullR) {
  KalmanCvModel m;
  m.q = {5000, 40};
  m.R << 3.0, -1.1, -1.1, 2.0;
  expect_matches_dense(m);
}

TEST(KalmanLikelihood, MatchesDenseNormalWhenProcessNoiseDominates) {
  KalmanCvModel m;
  m.q = {1e6, 2e5};
  m.R = Eigen::Vector2d(0.01, 0.02).asDiagonal();
  expect_matches_dense(m);
}

TEST(KalmanLikelihood, DenseCheckCanFail) {
  // The comparison is sharp: a 1% change of q moves the likelihood beyond its tolerance.
  KalmanCvModel m, other;
  m.q = {800, 300};
  m.R = Eigen::Vector2d(2.5, 1.2).asDiagonal();
  other = m;
  other.q(0) *= 1.01;
  const Track t = short_track();
  const std::vector<Detection> z = present(t);
  const double dense = -(dense_diffuse_log_likelihood(z, m) -
                         dense_diffuse_log_likelihood({z[0], z[1]}, m));
  int terms = 0;
  EXPECT_GT(std::abs(filter_nll(t, other, &terms) - dense), 1e-6);
}

TEST(KalmanLikelihood, KalmanCvFilterGivesTheSameInnovations) {
  // evaluate_kalman runs tether_kalman_model's KalmanCv (the plugin's filter) from a nearly
  // diffuse start; its likelihood must agree with the exact diffuse one.
  KalmanCvModel m;
  m.q = {800, 300};
  m.R << 2.5, 0.4, 0.4, 1.2;
  tether::fit::TrackSet set;
  set.tracks = {short_track()};
  int terms = 0;
  const double exact = tether::fit::negative_log_likelihood(set, m, &terms);
  const tether::fit::KalmanEvaluation e = tether::fit::evaluate_kalman(set, m);
  ASSERT_EQ(static_cast<int>(e.innovations.size()), terms);
  EXPECT_NEAR(e.negative_log_likelihood, exact, 1e-5 * std::abs(exact));
}

TEST(KalmanLikelihood, JetDerivativesMatchFiniteDifferences) {
  // Ceres differentiates the likelihood with ceres::Jet: its derivatives must be those of the
  // function, for q and for every entry of a full R.
  using J = ceres::Jet<double, 5>;
  const Track t = short_track();
  const double base[5] = {800, 300, 2.5, 1.2, 0.4};
  auto noise = [](const auto* v) {
    using S = std::decay_t<decltype(v[0])>;
    tether::fit::CvNoise<S> n;
    n.q << v[0], v[1];
    n.R << v[2], v[4], v[4], v[3];
    return n;
  };
  J v[5];
  for (int i = 0; i < 5; ++i) v[i] = J(base[i], i);
  int terms = 0;
  const J nll = tether::fit::track_negative_log_likelihood(t, noise(v), &terms);
  {
    tether::fit::CvSimulation sim;
    sim.samples = 10000;
    sim.tracks = 4;
    sim.jitter = 0.2;
    sim.miss = 0.05;
    sim.seed = 7;
    sim.R << 9.0, 3.0, 3.0, 4.0;
    // Long tracks: the recursion must stay smooth (it did not before P was kept symmetric).
    const tether::fit::TrackSet data = tether::fit::simulate_cv(sim);
    const double b2[5] = {1989.5, 964.5, 9.04, 4.007, 3.0196};
    J w[5];
    for (int i = 0; i < 5; ++i) w[i] = J(b2[i], i);
    const J big = tether::fit::negative_log_likelihood(data, noise(w));
    for (int i = 0; i < 5; ++i) {
      double p[5], m[5];
      std::copy(b2, b2 + 5, p);
      std::copy(b2, b2 + 5, m);
      const double h = 1e-5 * b2[i];
      p[i] += h;
      m[i] -= h;
      const double fd = (tether::fit::negative_log_likelihood(data, noise(p)) -
                         tether::fit::negative_log_likelihood(data, noise(m))) / (2 * h);
      EXPECT_NEAR(big.v[i], fd, 1e-4 * std::max(1.0, std::abs(fd))) << "sim parameter " << i;
    }
  }
  for (int i = 0; i < 5; ++i) {
    double p[5], m[5];
    std::copy(base, base + 5, p);
    std::copy(base, base + 5, m);
    const double h = 1e-6 * std::max(1.0, std::abs(base[i]));
    p[i] += h;
    m[i] -= h;
    int k = 0;
    const double fd = (tether::fit::track_negative_log_likelihood(t, noise(p), &k) -
                       tether::fit::track_negative_log_likelihood(t, noise(m), &k)) / (2 * h);
    EXPECT_NEAR(nll.v[i], fd, 1e-5 * std::max(1.0, std::abs(fd))) << "parameter " << i;
  }
}

TEST(KalmanLikelihood, AxisFiltersSumToTheBlockFilterForDiagonalR) {
  tether::fit::CvSimulation sim;
  sim.samples = 3000;
  sim.tracks = 3;
  sim.miss = 0.1;
  sim.jitter = 0.3;
  const tether::fit::TrackSet data = tether::fit::simulate_cv(sim);
  const tether::fit::CvNoise<double> n{Eigen::Vector2d(1500, 700),
                                       Eigen::Vector2d(7, 5).asDiagonal()};
  const double block = tether::fit::negative_log_likelihood(data, n);
  const double axes = tether::fit::axis_negative_log_likelihood(data, 0, 1500.0, 7.0) +
                      tether::fit::axis_negative_log_likelihood(data, 1, 700.0, 5.0);
  EXPECT_NEAR(axes, block, 1e-9 * std::abs(block));
}
