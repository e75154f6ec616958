#include "model_adaptation.hpp"

#include <algorithm>
#include <cmath>

namespace tether::colour {
namespace {

double similarity(double a, double b) {
  const double hi = std::max(a, b);
  return hi > 0 ? std::min(a, b) / hi : 0;
}

}  // namespace

double accommodation_rate(const ExtractedAreas& now, const ExtractedAreas& before,
                          double reference_face_area, const AdaptationRule& rule) {
  if (now.face <= 0 || before.face <= 0) return 0;
  if (reference_face_area > 0 && now.face < rule.small_area_ratio * reference_face_area) return 0;
  const double s = std::min(similarity(now.face, before.face), similarity(now.shirt, before.shirt));
  if (s >= rule.similar) return rule.fast_rate;
  if (s >= rule.moderately_similar) return rule.slow_rate;
  return 0;
}

GaussianColourModel adapt_model(const GaussianColourModel& previous,
                                const GaussianColourModel& measured, double a) {
  if (a <= 0 || !measured.valid()) return previous;
  GaussianColourModel m;
  m.mu = a * measured.mu + (1 - a) * previous.mu;              // eq. 4, means
  m.Sigma = a * measured.Sigma + (1 - a) * previous.Sigma;     // eq. 4, covariances
  return m;
}

double truncated_variance_factor(double c) {
  // d^2 of a 2-D standard normal is exponential with mean 2: E[d^2 | d^2 <= c] =
  // 2 - c e^{-c/2} / (1 - e^{-c/2}); each axis carries half of it.
  if (!(c > 0)) return 1;
  const double e = std::exp(-0.5 * c);
  return 1.0 - 0.5 * c * e / (1.0 - e);
}

}  // namespace tether::colour
