// Fitting face and shirt models from outlined pixels (paper Sec. II: "each image with user
// outlined regions of interest"), or from a person box whose top part is the head and whose
// middle part is the torso (initialisation from a tracker's first box).
#pragma once

#include <opencv2/core.hpp>

#include "gaussian_colour_model.hpp"
#include "rg_lut.hpp"

namespace tether::colour {

/// Adds the chromaticities (eq. 1) of the smoothed chromatic pixels of `bgr` where `mask` is
/// non-zero (an empty mask: every pixel of `region`). Achromatic pixels are skipped, as the
/// detector never sees them. Returns the number of pixels added.
int accumulate_rg(const cv::Mat& bgr, const cv::Mat& mask, const cv::Rect& region,
                  const RgLut& lut, RgStatistics& stats);

/// Where the head and torso lie in a standing person's box, as fractions of its size.
struct BoxLayout {
  double head_top = 0.0, head_bottom = 0.16, head_width = 0.6;
  double torso_top = 0.22, torso_bottom = 0.55, torso_width = 0.7;
  double relevance_d2 = 4.6;  ///< refit on samples within this d^2 of the first fit
  double background_d2 = 4.6;  ///< part pixels within this d^2 of the surrounding colours are dropped
  double background_accept = 0.05;  ///< thresholds accept at most this share of surrounding pixels
  double min_threshold_d2 = 0.5;    ///< ... but never tighter than this d^2
  int refits = 3;
};

/// Head and torso regions of `person_box` (clipped to the image) for `layout`.
cv::Rect head_region(const cv::Rect2d& person_box, const BoxLayout& layout, cv::Size image);
cv::Rect torso_region(const cv::Rect2d& person_box, const BoxLayout& layout, cv::Size image);

/// Face model from the box's head part, shirt model from its torso part, each refitted on its
/// own most typical samples; reference areas count the pixels of each part that the fitted
/// model keeps at d^2 <= `area_d2`. Throws std::invalid_argument for a non-bgr8 image, a box
/// outside it, or too few chromatic pixels in a part.
ColourModelPair fit_models_from_box(const cv::Mat& bgr, const cv::Rect2d& person_box,
                                    const AchromaticCriterion& achromatic = {},
                                    const BoxLayout& layout = {}, double area_d2 = 4.6);

/// Pixels of `region` (and of `mask`, when not empty) whose smoothed chromaticity lies within
/// d^2 <= `d2` of model `m`.
int count_model_pixels(const cv::Mat& bgr, const cv::Mat& mask, const cv::Rect& region,
                       const RgLut& lut, const GaussianColourModel& m, double d2);

}  // namespace tether::colour
