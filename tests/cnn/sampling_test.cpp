// Training-set selection and the depth gate of the CNN tracker, as the paper states them.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "cnn_tracker.hpp"
#include "patch_sampling.hpp"
#include "synthetic_frames.hpp"

using namespace tether::cnn;

// Pearson's statistic of observed counts against expected probabilities.
static double chi_square(const std::vector<int>& counts, const std::vector<double>& p, int n) {
  double chi = 0;
  for (size_t i = 0; i < counts.size(); ++i) {
    const double e = n * p[i];
    chi += (counts[i] - e) * (counts[i] - e) / e;
  }
  return chi;
}

TEST(PoissonPool, ProbabilitiesFollowEquationOne) {
  // p(i) = lambda^k e^-lambda / k! with k = floor(i / 10), normalised over 50 indices.
  const auto p = poisson_pool_probabilities(50, 1.0);
  double z = 0;
  for (int k = 0; k < 5; ++k) z += 10 * std::exp(-1.0) / std::tgamma(k + 1);
  EXPECT_NEAR(p[0], std::exp(-1.0) / z, 1e-12);
  EXPECT_NEAR(p[9], p[0], 1e-12);        // one group shares one probability
  EXPECT_NEAR(p[10], p[0], 1e-12);       // k = 1: 1^1/1! = 1^0/0!
  EXPECT_NEAR(p[20], p[0] / 2, 1e-12);   // k = 2: 1/2
  EXPECT_NEAR(p[49], p[0] / 24, 1e-12);  // k = 4: 1/24
  const auto q = poisson_pool_probabilities(30, 2.0);
  EXPECT_NEAR(q[15] / q[0], 2.0, 1e-12);  // lambda^1 / 1!
  EXPECT_NEAR(q[25] / q[0], 2.0, 1e-12);  // lambda^2 / 2!
}

TEST(PoissonPool, SampledFrequenciesPassChiSquare) {
  std::mt19937 rng(42);
  PoissonPoolSampler sampler(1.0);
  const int n = 20000;
  const auto idx = sampler.sample(50, n, rng);
  std::vector<int> counts(50, 0);
  for (auto i : idx) ++counts.at(i);
  const auto p = poisson_pool_probabilities(50, 1.0);
  // 49 degrees of freedom: 85.4 is the 0.999 quantile.
  EXPECT_LT(chi_square(counts, p, n), 85.4);
  // The test can tell a wrong law: against uniform selection the statistic is huge.
  EXPECT_GT(chi_square(counts, std::vector<double>(50, 1.0 / 50), n), 1000);
  // A pool not yet full (23 patches): the same law over what it holds.
  const auto idx23 = sampler.sample(23, n, rng);
  std::vector<int> c23(23, 0);
  for (auto i : idx23) ++c23.at(i);
  EXPECT_LT(chi_square(c23, poisson_pool_probabilities(23, 1.0), n), 49.7);  // 22 dof, 0.999
}

TEST(PatchPool, IsAFifoOfTheNewest) {
  PatchPool pool(3);
  for (int i = 0; i < 5; ++i) pool.push(cv::Mat(1, 1, CV_32F, cv::Scalar(i)));
  ASSERT_EQ(pool.size(), 3u);
  EXPECT_EQ(pool.at(0).at<float>(0, 0), 4);  // newest first
  EXPECT_EQ(pool.at(2).at<float>(0, 0), 2);
}

TEST(NegativeBoxes, UniformAroundTheTargetAndApart) {
  std::mt19937 rng(3);
  const cv::Rect2d target(100, 80, 20, 50);
  const cv::Rect2d region(60, 25, 100, 160);
  const auto boxes = sample_negative_boxes(target, region, {320, 240}, 400, 0.3, rng);
  ASSERT_EQ(boxes.size(), 400u);
  double mx = 0, my = 0;
  for (const auto& b : boxes) {
    EXPECT_LE(iou(b, target), 0.3);
    EXPECT_EQ(b.size(), target.size());
    const double cx = b.x + b.width / 2, cy = b.y + b.height / 2;
    EXPECT_GE(cx, region.x);
    EXPECT_LE(cx, region.x + region.width);
    EXPECT_GE(b.x, 0);
    EXPECT_LE(b.y + b.height, 240);
    mx += cx;
    my += cy;
  }
  // Uniform over the region minus the target's neighbourhood: centred on the target.
  EXPECT_NEAR(mx / 400, 110, 6);
  EXPECT_NEAR(my / 400, 105, 8);
}

TEST(TrainingSet, ClassesAreBalanced) {
  TrackerConfig c;
  c.init_max_steps = 3;  // the set, not the training, is under test
  CnnTracker t(c);
  SyntheticScene scene;
  t.init(scene.frame(0), cv::Mat(), scene.box(0), 0);
  EXPECT_EQ(t.pool().size(), 50u);  // starts full of the first patch
  const TrainingSet set = t.make_training_set(scene.frame(0), cv::Mat());
  int pos = 0, neg = 0;
  for (int l : set.labels) (l == 1 ? pos : neg)++;
  EXPECT_EQ(pos, 40);  // n = 40 of each
  EXPECT_EQ(neg, 40);
  ASSERT_EQ(set.patches.size(), 80u);
  for (const auto& p : set.patches) {
    EXPECT_EQ(p.rows, 32);
    EXPECT_EQ(p.cols, 16);
    EXPECT_EQ(p.channels(), 3);
  }
}

TEST(DepthGate, SeventyPercentRuleOnAHandMadeDepthImage) {
  // Three windows of 10x10 px side by side (stride 10); reference depth 2 m +- 0.25 m.
  cv::Mat d(10, 30, CV_32F, cv::Scalar(2.1f));
  // Window 0: 70 of 100 pixels in the band (30 at 3 m): kept.
  d(cv::Rect(0, 0, 3, 10)).setTo(3.0f);
  // Window 1: 69 in the band: 30 at 1.5 m and one unknown (NaN never counts as in the band).
  d(cv::Rect(10, 0, 3, 10)).setTo(1.5f);
  d.at<float>(5, 15) = std::nanf("");
  // Window 2: all at 2.25 m exactly (edge of the band) but one 0 (unknown): 99%.
  d(cv::Rect(20, 0, 10, 10)).setTo(2.25f);
  d.at<float>(0, 29) = 0;
  const cv::Mat f = depth_window_fraction(d, 2.0, 0.25, {10, 10}, 10, 1, 3);
  EXPECT_FLOAT_EQ(f.at<float>(0, 0), 0.70f);
  EXPECT_FLOAT_EQ(f.at<float>(0, 1), 0.69f);
  EXPECT_FLOAT_EQ(f.at<float>(0, 2), 0.99f);
  EXPECT_TRUE(f.at<float>(0, 0) >= 0.7f);
  EXPECT_FALSE(f.at<float>(0, 1) >= 0.7f);
  EXPECT_DOUBLE_EQ(median_depth(d, {20, 0, 10, 10}), 2.25);
}
