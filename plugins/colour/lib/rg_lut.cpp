#include "rg_lut.hpp"

#include <algorithm>
#include <cmath>

namespace tether::colour {

double intensity_1_100(int sum) { return std::max(1.0, 100.0 * sum / (3.0 * 255.0)); }

double saturation_1_180(double r, double g) {
  const double b = 1.0 - r - g;
  return std::max(1.0, 180.0 * (1.0 - 3.0 * std::min({r, g, b})));
}

RgLut::RgLut(const AchromaticCriterion& c) : criterion_(c), chromatic_(kRgCells, 0) {
  for (int sum = 0; sum <= 3 * 255; ++sum) {
    const double I = intensity_1_100(sum);
    const bool achromatic = sum == 0 || I >= c.intensity_high || I <= c.intensity_low;
    // Rounded up so that exact fractions (r = 1/2) land in their own bin, not the one below.
    scale_[sum] = achromatic ? 0u : static_cast<uint32_t>(std::ceil(kRgBins * 65536.0 / sum));
  }
  for (int rb = 0; rb < kRgBins; ++rb)
    for (int gb = 0; gb < kRgBins; ++gb) {
      const double r = bin_center(rb), g = bin_center(gb);
      const bool inside = r + g <= 1.0 + 1.0 / kRgBins;  // the cell touches the r+g<=1 triangle
      const double S = saturation_1_180(r, g > 1.0 - r ? 1.0 - r : g);
      chromatic_[rb * kRgBins + gb] = inside && S > c.saturation_min ? 1 : 0;
    }
  chromatic_[0] = 0;
}

}  // namespace tether::colour
