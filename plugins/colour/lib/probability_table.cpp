#include "probability_table.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>

namespace tether::colour {
namespace {

// exp(-d2/2) in 0..255 sampled every 1/64 of d2; beyond 2 ln(510) it rounds to 0.
constexpr int kD2Steps = 64;
constexpr double kD2Max = 12.5;
constexpr int kExpSize = static_cast<int>(kD2Max * kD2Steps) + 1;

const std::array<uint8_t, kExpSize>& exp_table() {
  static const std::array<uint8_t, kExpSize> t = [] {
    std::array<uint8_t, kExpSize> a{};
    for (int i = 0; i < kExpSize; ++i)
      a[i] = static_cast<uint8_t>(std::lround(255.0 * std::exp(-0.5 * i / kD2Steps)));
    return a;
  }();
  return t;
}

}  // namespace

uint8_t ProbabilityTable::level(double p) {
  return static_cast<uint8_t>(std::lround(255.0 * std::clamp(p, 0.0, 1.0)));
}

uint8_t ProbabilityTable::level_of_d2(double d2) {
  if (!(d2 < kD2Max)) return 0;
  return exp_table()[static_cast<int>(d2 * kD2Steps + 0.5)];
}

void ProbabilityTable::build(const GaussianColourModel& m, const RgLut& lut) {
  for (int rb = r0_; rb <= r1_; ++rb)
    std::fill(p_.begin() + rb * kRgBins + g0_, p_.begin() + rb * kRgBins + g1_ + 1, 0);
  r1_ = g1_ = -1;
  if (!m.valid()) return;
  const Eigen::Matrix2d W = m.Sigma.inverse();  // Sigma^-1 of eq. 3
  // The ellipse d^2 = kD2Max spans +-sqrt(kD2Max * v) around mu on each axis.
  const double hr = std::sqrt(kD2Max * m.Sigma(0, 0)), hg = std::sqrt(kD2Max * m.Sigma(1, 1));
  r0_ = std::clamp(static_cast<int>(std::floor((m.mu(0) - hr) * kRgBins)), 0, kRgBins - 1);
  r1_ = std::clamp(static_cast<int>(std::ceil((m.mu(0) + hr) * kRgBins)), 0, kRgBins - 1);
  g0_ = std::clamp(static_cast<int>(std::floor((m.mu(1) - hg) * kRgBins)), 0, kRgBins - 1);
  g1_ = std::clamp(static_cast<int>(std::ceil((m.mu(1) + hg) * kRgBins)), 0, kRgBins - 1);
  const auto& e = exp_table();
  const std::vector<uint8_t>& chromatic = lut.chromatic_cells();
  for (int rb = r0_; rb <= r1_; ++rb) {
    const double dr = RgLut::bin_center(rb) - m.mu(0);
    for (int gb = g0_; gb <= g1_; ++gb) {
      const int cell = rb * kRgBins + gb;
      if (!chromatic[cell]) continue;
      const double dg = RgLut::bin_center(gb) - m.mu(1);
      const double d2 = W(0, 0) * dr * dr + 2 * W(0, 1) * dr * dg + W(1, 1) * dg * dg;
      if (d2 < kD2Max) p_[cell] = e[static_cast<int>(d2 * kD2Steps + 0.5)];
    }
  }
}

void build_class_table(const ProbabilityTable& face, uint8_t face_level,
                       const ProbabilityTable& shirt, uint8_t shirt_level,
                       std::vector<uint8_t>& classes) {
  classes.resize(kRgCells);
  const uint8_t* f = face.data();
  const uint8_t* s = shirt.data();
  // A threshold of 0 would take every cell; keep achromatic (0) cells out regardless.
  const uint8_t fl = std::max<uint8_t>(face_level, 1), sl = std::max<uint8_t>(shirt_level, 1);
  // A pixel is face or shirt, not both: where both pass, the more probable class takes it.
  for (int c = 0; c < kRgCells; ++c) {
    const bool face_ok = f[c] >= fl, shirt_ok = s[c] >= sl;
    classes[c] = static_cast<uint8_t>(face_ok && (!shirt_ok || f[c] >= s[c]) ? 1 : shirt_ok ? 2 : 0);
  }
}

}  // namespace tether::colour
