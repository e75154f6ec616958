// 3x3 binomial smoothing [1 2 1]^T [1 2 1] / 16 (paper Sec. II), applied before the colour
// normalisation, as two separable [1 2 1] passes whose weights and normalisation are shifts.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>

namespace tether::colour {

/// Horizontal pass over one row of `channels`-interleaved 8-bit pixels:
/// out = src[x-1] + (src[x] << 1) + src[x+1] per channel, borders replicated.
void binomial_row_horizontal(const uint8_t* src, uint16_t* out, int width, int channels);

/// Vertical pass over three horizontally filtered rows: (a + (b << 1) + c + 8) >> 4, rounded.
void binomial_row_vertical(const uint16_t* a, const uint16_t* b, const uint16_t* c,
                           uint8_t* out, int n);

/// Whole-image smoothing of an 8-bit image with 1..4 channels (borders replicated). `dst` is
/// reallocated only when its size or type differs.
void binomial_smooth(const cv::Mat& src, cv::Mat& dst);

/// The smoothed value of one BGR pixel, as the passes above compute it (for sparse use).
cv::Vec3b binomial_pixel(const cv::Mat& bgr, int x, int y);

}  // namespace tether::colour
