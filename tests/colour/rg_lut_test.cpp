// rg chromaticity tables (eq. 1) with the achromatic criterion folded in.
#include <gtest/gtest.h>

#include <cmath>

#include "rg_lut.hpp"

using namespace tether::colour;

TEST(RgLut, IntensityAndSaturationScales) {
  EXPECT_DOUBLE_EQ(intensity_1_100(765), 100);
  EXPECT_DOUBLE_EQ(intensity_1_100(0), 1);  // the scale starts at 1
  EXPECT_NEAR(intensity_1_100(300), 39.2157, 1e-3);
  EXPECT_DOUBLE_EQ(saturation_1_180(1.0 / 3, 1.0 / 3), 1);  // grey
  EXPECT_DOUBLE_EQ(saturation_1_180(0.5, 0.5), 180);        // no blue at all
  EXPECT_NEAR(saturation_1_180(0.6, 0.3), 180 * (1 - 3 * 0.1), 1e-9);
}

TEST(RgLut, ScaleIsZeroExactlyWhereIntensityIsAchromatic) {
  const RgLut lut;  // paper: intensity >= 95 or <= 10
  EXPECT_EQ(lut.scale(76), 0u);   // I = 9.93
  EXPECT_NE(lut.scale(77), 0u);   // I = 10.07
  EXPECT_NE(lut.scale(726), 0u);  // I = 94.90
  EXPECT_EQ(lut.scale(727), 0u);  // I = 95.03
  EXPECT_EQ(lut.scale(0), 0u);
  EXPECT_EQ(lut.scale(300), static_cast<uint32_t>(std::ceil(256 * 65536.0 / 300)));
}

TEST(RgLut, CellOfAPixel) {
  const RgLut lut;
  // B, G, R = 50, 100, 150: r = 0.5 -> bin 128, g = 1/3 -> bin 85.
  EXPECT_EQ(lut.cell(50, 100, 150), 128 * kRgBins + 85);
  // Pure red saturates into the last bin rather than overflowing.
  EXPECT_EQ(lut.cell(0, 0, 200), (kRgBins - 1) * kRgBins + 0);
  // Too dark and too bright pixels go to the sink cell 0.
  EXPECT_EQ(lut.cell(5, 10, 20), 0);
  EXPECT_EQ(lut.cell(250, 250, 240), 0);
  EXPECT_FALSE(lut.chromatic(0));
}

TEST(RgLut, SaturationCriterionMarksGreyCells) {
  const RgLut lut;
  // Grey pixel: chromaticity (1/3, 1/3), saturation ~0 -> achromatic cell.
  EXPECT_FALSE(lut.chromatic(lut.cell(100, 100, 100)));
  // r = 0.35, g = 0.33: saturation 180 (1 - 3 * 0.32) = 7.2 <= 10.
  EXPECT_FALSE(lut.chromatic(lut.cell(64, 66, 70)));
  // Skin-like r = 0.47, g = 0.32: saturation ~67.
  EXPECT_TRUE(lut.chromatic(lut.cell(63, 96, 141)));
  // Outside the r + g <= 1 triangle: never chromatic.
  EXPECT_FALSE(lut.chromatic(200 * kRgBins + 200));
}

TEST(RgLut, CriterionIsAParameter) {
  AchromaticCriterion c;
  c.intensity_low = 2;
  c.saturation_min = 1;
  const RgLut lut(c);
  EXPECT_NE(lut.cell(5, 10, 20), 0);
  EXPECT_TRUE(lut.chromatic(lut.cell(64, 66, 70)));
}
