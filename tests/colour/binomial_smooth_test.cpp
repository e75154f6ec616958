// 3x3 binomial smoothing as two [1 2 1] passes with shifts.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "binomial_smooth.hpp"

using namespace tether::colour;

TEST(BinomialSmooth, RowPassesByHand) {
  const uint8_t row[3] = {10, 20, 30};
  uint16_t h[3];
  binomial_row_horizontal(row, h, 3, 1);
  // Borders replicate: [10 10 20] -> 50, [10 20 30] -> 80, [20 30 30] -> 110.
  EXPECT_EQ(h[0], 50);
  EXPECT_EQ(h[1], 80);
  EXPECT_EQ(h[2], 110);
  const uint16_t a[1] = {16}, b[1] = {32}, c[1] = {64};
  uint8_t out[1];
  binomial_row_vertical(a, b, c, out, 1);
  EXPECT_EQ(out[0], (16 + 64 + 64 + 8) >> 4);
}

TEST(BinomialSmooth, ImpulseGivesTheBinomialMask) {
  cv::Mat img(5, 5, CV_8UC1, cv::Scalar(0));
  img.at<uint8_t>(2, 2) = 160;
  cv::Mat out;
  binomial_smooth(img, out);
  EXPECT_EQ(out.at<uint8_t>(2, 2), 40);  // 4/16
  EXPECT_EQ(out.at<uint8_t>(1, 2), 20);  // 2/16
  EXPECT_EQ(out.at<uint8_t>(2, 3), 20);
  EXPECT_EQ(out.at<uint8_t>(1, 1), 10);  // 1/16
  EXPECT_EQ(out.at<uint8_t>(0, 0), 0);
  EXPECT_EQ(cv::sum(out)[0], 160);
}

TEST(BinomialSmooth, CornerReplicatesTheBorder) {
  cv::Mat img(3, 3, CV_8UC1, cv::Scalar(0));
  img.at<uint8_t>(0, 0) = 160;
  cv::Mat out;
  binomial_smooth(img, out);
  // The corner pixel stands for its replicated outside neighbours too: (1+2)^2/16 of it.
  EXPECT_EQ(out.at<uint8_t>(0, 0), 90);
}

TEST(BinomialSmooth, ConstantColourImageIsUnchanged) {
  cv::Mat img(7, 9, CV_8UC3, cv::Scalar(12, 200, 77));
  cv::Mat out;
  binomial_smooth(img, out);
  EXPECT_EQ(cv::norm(img, out, cv::NORM_INF), 0);
}

TEST(BinomialSmooth, SinglePixelMatchesTheImagePasses) {
  cv::Mat img(11, 13, CV_8UC3);
  cv::randu(img, 0, 256);
  cv::Mat out;
  binomial_smooth(img, out);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) ASSERT_EQ(binomial_pixel(img, x, y), out.at<cv::Vec3b>(y, x));
}

TEST(BinomialSmooth, RejectsNon8BitImages) {
  cv::Mat f(4, 4, CV_32FC1, cv::Scalar(1)), out;
  EXPECT_THROW(binomial_smooth(f, out), std::invalid_argument);
}
