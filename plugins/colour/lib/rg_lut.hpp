// rg chromaticity through lookup tables (paper eq. 1), with the achromatic criterion folded
// into the same tables: a pixel's cell on the quantised rg grid is found with one table read
// and two multiplies, and achromatic pixels land on cell 0, which every table keeps at 0.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace tether::colour {

/// r and g are each quantised into kRgBins bins: cell = rbin * kRgBins + gbin.
constexpr int kRgBins = 256;
constexpr int kRgCells = kRgBins * kRgBins;

/// Pixels the chromaticity cannot describe (paper Sec. II, after Tseng and Chang): intensity
/// on a 1..100 scale, saturation on a 1..180 scale. Achromatic when
/// intensity >= intensity_high, intensity <= intensity_low or saturation <= saturation_min.
struct AchromaticCriterion {
  double intensity_low = 10;
  double intensity_high = 95;
  double saturation_min = 10;
};

/// HSI intensity of R+G+B = sum on the 1..100 scale.
double intensity_1_100(int sum);
/// HSI saturation 1 - 3 min(r, g, b) of a chromaticity, on the 1..180 scale.
double saturation_1_180(double r, double g);

class RgLut {
 public:
  explicit RgLut(const AchromaticCriterion& criterion = {});

  /// kRgBins / (R+G+B) in Q16 fixed point, 0 when the sum is achromatic by intensity.
  uint32_t scale(int sum) const { return scale_[sum]; }
  /// The rg cell of a pixel: 0 when achromatic by intensity. Saturation is judged per cell by
  /// chromatic(): tables built on this grid must be 0 where it is false.
  int cell(int b, int g, int r) const {
    const uint32_t s = scale_[b + g + r];
    return static_cast<int>(bin(r, s) * kRgBins + bin(g, s));
  }
  static uint32_t bin(int channel, uint32_t scale) {
    const uint32_t q = (static_cast<uint32_t>(channel) * scale) >> 16;
    return q < kRgBins ? q : kRgBins - 1;
  }
  /// 1 where a cell describes a chromatic colour (saturation above the minimum and
  /// r + g <= 1); always 0 at cell 0, the sink of intensity-achromatic pixels.
  bool chromatic(int cell) const { return chromatic_[cell] != 0; }
  const std::vector<uint8_t>& chromatic_cells() const { return chromatic_; }

  /// Centre of a bin as a chromaticity value.
  static double bin_center(int bin) { return (bin + 0.5) / kRgBins; }
  const AchromaticCriterion& criterion() const { return criterion_; }

 private:
  AchromaticCriterion criterion_;
  std::array<uint32_t, 3 * 255 + 1> scale_{};
  std::vector<uint8_t> chromatic_;
};

}  // namespace tether::colour
