// 3x3 binomial smoothing [1 2 1]^T [1 2 1] / 16 (paper Sec. II), applied before the colour
// normalisation, as two separable [1 2 1] passes whose weights and normalisation are shifts.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace tether::colour {

/// Horizontal pass over one row of `channels`-interleaved 8-bit pixels:
/// out = src[x-1] + (src[x] << 1) + src[x+1] per channel, borders replicated.
void binomial_row_horizontal(const uint8_t* src, uint16_t* out, int width, int channels);

/// Vertical pass over three horizontally filtered rows: (a + (b << 1) + c + 8) >> 4, rounded.
void binomial_row_vertical(const uint16_t* a, const uint16_t* b, const uint16_t* c,
                           uint8_t* out, int n);

/// Smooths `src` (8-bit, `src.channels()` interleaved, at least one row) row by row: keeps the
/// horizontal passes of three rows in `ring` (resized to 3 x cols x channels) and calls
/// `row(y, smoothed)` with each smoothed row, written into `out_row(y)`. Callers fuse their
/// per-pixel work with the smoothing instead of making a second pass over a smoothed image.
template <typename OutRow, typename Row>
void binomial_rows(const cv::Mat& src, std::vector<uint16_t>& ring, OutRow out_row, Row row) {
  const int w = src.cols, h = src.rows, ch = src.channels(), n = w * ch;
  ring.resize(3 * static_cast<size_t>(n));
  uint16_t* rows[3] = {ring.data(), ring.data() + n, ring.data() + 2 * n};
  // rows[(y+1) % 3] holds row y's horizontal pass; rows -1 and h replicate rows 0 and h-1.
  binomial_row_horizontal(src.ptr<uint8_t>(0), rows[1], w, ch);
  for (int y = 0; y < h; ++y) {
    const uint16_t* above = y == 0 ? rows[1] : rows[y % 3];
    const uint16_t* here = rows[(y + 1) % 3];
    const uint16_t* below = here;
    if (y + 1 < h) {
      uint16_t* next = rows[(y + 2) % 3];
      binomial_row_horizontal(src.ptr<uint8_t>(y + 1), next, w, ch);
      below = next;
    }
    uint8_t* out = out_row(y);
    binomial_row_vertical(above, here, below, out, n);
    row(y, static_cast<const uint8_t*>(out));
  }
}

/// Whole-image smoothing of an 8-bit image with 1..4 channels (borders replicated). `dst` is
/// reallocated only when its size or type differs.
void binomial_smooth(const cv::Mat& src, cv::Mat& dst);

/// The smoothed value of one BGR pixel, as the passes above compute it (for sparse use).
cv::Vec3b binomial_pixel(const cv::Mat& bgr, int x, int y);

}  // namespace tether::colour
