// Probability over the quantised rg grid: exp(-d^2/2) per cell, no exp per pixel.
#include <gtest/gtest.h>

#include <cmath>

#include "probability_table.hpp"

using namespace tether::colour;

namespace {
GaussianColourModel model(double r, double g, double v) {
  GaussianColourModel m;
  m.mu = {r, g};
  m.Sigma = Eigen::Matrix2d::Identity() * v;
  return m;
}
int cell(int rb, int gb) { return rb * kRgBins + gb; }
}  // namespace

TEST(ProbabilityTable, LevelsFollowTheMahalanobisDistance) {
  EXPECT_EQ(ProbabilityTable::level(1.0), 255);
  EXPECT_EQ(ProbabilityTable::level(0.1), 26);
  EXPECT_EQ(ProbabilityTable::level_of_d2(0), 255);
  EXPECT_NEAR(ProbabilityTable::level_of_d2(2.0), 255 * std::exp(-1.0), 1.0);
  EXPECT_EQ(ProbabilityTable::level_of_d2(20), 0);
}

TEST(ProbabilityTable, CellValuesByHand) {
  const RgLut lut;
  ProbabilityTable t;
  const auto m = model(0.5, 0.3, 1e-3);
  t.build(m, lut);
  // Bin 128 has centre 0.501953; bin 76 has centre 0.298828.
  const double dr = RgLut::bin_center(128) - 0.5, dg = RgLut::bin_center(76) - 0.3;
  EXPECT_NEAR(t[cell(128, 76)], 255 * std::exp(-0.5 * (dr * dr + dg * dg) / 1e-3), 1.0);
  // 0.05 away in r: d^2 = 0.0025 / 0.001 = 2.5 (from the bin centre).
  const int rb = 140;  // centre 0.548828
  const double d2 = (std::pow(RgLut::bin_center(rb) - 0.5, 2) + dg * dg) / 1e-3;
  EXPECT_NEAR(t[cell(rb, 76)], 255 * std::exp(-0.5 * d2), 1.0);
  EXPECT_EQ(t[cell(200, 10)], 0);  // far away
}

TEST(ProbabilityTable, AchromaticCellsStayZero) {
  const RgLut lut;
  ProbabilityTable t;
  t.build(model(1.0 / 3, 1.0 / 3, 1e-3), lut);  // a model of grey
  EXPECT_EQ(t[lut.cell(100, 100, 100)], 0);
  EXPECT_EQ(t[0], 0);
  // Away from grey (saturation > 10/180) the same model is non-zero.
  EXPECT_GT(t[cell(static_cast<int>(0.40 * kRgBins), static_cast<int>(0.33 * kRgBins))], 0);
}

TEST(ProbabilityTable, RebuildClearsThePreviousModel) {
  const RgLut lut;
  ProbabilityTable t;
  t.build(model(0.5, 0.3, 1e-3), lut);
  ASSERT_GT(t[cell(128, 76)], 200);
  t.build(model(0.2, 0.5, 1e-3), lut);
  EXPECT_EQ(t[cell(128, 76)], 0);
  EXPECT_GT(t[cell(51, 128)], 200);
}

TEST(ProbabilityTable, ClassTableIsThresholdedAndExclusive) {
  const RgLut lut;
  ProbabilityTable face, shirt;
  face.build(model(0.5, 0.3, 1e-3), lut);
  shirt.build(model(0.54, 0.3, 1e-3), lut);
  std::vector<uint8_t> cls;
  build_class_table(face, ProbabilityTable::level(0.1), shirt, ProbabilityTable::level(0.1), cls);
  ASSERT_EQ(cls.size(), static_cast<size_t>(kRgCells));
  EXPECT_EQ(cls[cell(128, 76)], 1);   // nearer the face mean
  EXPECT_EQ(cls[cell(139, 76)], 2);   // nearer the shirt mean
  EXPECT_EQ(cls[cell(40, 200)], 0);
  EXPECT_EQ(cls[0], 0);
  // A stricter face threshold gives the cells between the two means to the shirt.
  build_class_table(face, ProbabilityTable::level(0.99), shirt, ProbabilityTable::level(0.1), cls);
  EXPECT_EQ(cls[cell(131, 76)], 2);
}
