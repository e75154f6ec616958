// Class probability over the quantised rg grid: p(zeta|omega) of eq. 3 relative to its peak,
// exp(-d^2 / 2), stored as 0..255 per cell, so that a pixel's probability is one table read
// (no per-pixel exp). Achromatic cells are 0.
#pragma once

#include <cstdint>
#include <vector>

#include "gaussian_colour_model.hpp"
#include "rg_lut.hpp"

namespace tether::colour {

class ProbabilityTable {
 public:
  ProbabilityTable() : p_(kRgCells, 0) {}

  /// Fills the table for model `m`. Only cells whose value can be non-zero (the ellipse's
  /// bounding box) are computed; the previous support is cleared first.
  void build(const GaussianColourModel& m, const RgLut& lut);

  uint8_t operator[](int cell) const { return p_[cell]; }
  const uint8_t* data() const { return p_.data(); }

  /// 0..255 level of a relative probability p in [0, 1].
  static uint8_t level(double p);
  /// exp(-d2 / 2) as 0..255, through a table over d2 (what build() stores).
  static uint8_t level_of_d2(double d2);

 private:
  std::vector<uint8_t> p_;
  int r0_ = 0, r1_ = -1, g0_ = 0, g1_ = -1;  // support box in bins, inclusive
};

/// The two thresholded tables folded into one: 1 face, 2 shirt, 0 neither. Threshold levels as
/// from ProbabilityTable::level; a cell is in a class when its level is >= the threshold, and
/// in the more probable one (face on ties) when in both.
void build_class_table(const ProbabilityTable& face, uint8_t face_level,
                       const ProbabilityTable& shirt, uint8_t shirt_level,
                       std::vector<uint8_t>& classes);

}  // namespace tether::colour
