// Adaptation of the colour models over time (paper Sec. III, eq. 4):
//   mu_t = a mu + (1 - a) mu_{t-1},  Sigma_t = a Sigma + (1 - a) Sigma_{t-1},
// with the accommodation rate a = 0.05, 0.025 or 0 chosen from how similar the extracted face
// and shirt areas of the last two frames are, and 0 when the face is small against the
// reference area (the extraction is then too uncertain to learn from).
#pragma once

#include "gaussian_colour_model.hpp"

namespace tether::colour {

struct AdaptationRule {
  double fast_rate = 0.05;        ///< areas similar: lighting changes slowly, follow it
  double slow_rate = 0.025;       ///< areas moderately similar
  double similar = 0.8;           ///< min(A_t, A_t-1) / max(...) for face and shirt >= this: fast
  double moderately_similar = 0.6;  ///< >= this: slow; below: 0 (extraction changed abruptly)
  double small_area_ratio = 0.3;  ///< face area / reference below this: 0
};

/// Area of the face and shirt extracted in one frame (px).
struct ExtractedAreas {
  double face = 0, shirt = 0;
};

/// The accommodation rate a for the current frame `now` after frame `before`.
double accommodation_rate(const ExtractedAreas& now, const ExtractedAreas& before,
                          double reference_face_area, const AdaptationRule& rule);

/// Eq. 4: blends the measured model into the previous one with rate a.
GaussianColourModel adapt_model(const GaussianColourModel& previous,
                                const GaussianColourModel& measured, double a);

/// Covariance of a 2-D Gaussian's samples kept by d^2 <= c, as a fraction of Sigma. Samples
/// taken from thresholded pixels under-estimate Sigma by this factor; dividing by it keeps the
/// adapted model from shrinking frame after frame.
double truncated_variance_factor(double c);

}  // namespace tether::colour
