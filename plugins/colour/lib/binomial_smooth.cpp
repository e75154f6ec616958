#include "binomial_smooth.hpp"

#include <algorithm>
#include <stdexcept>
#include <vector>

namespace tether::colour {

void binomial_row_horizontal(const uint8_t* src, uint16_t* out, int width, int channels) {
  const int n = width * channels;
  if (width == 1) {
    for (int k = 0; k < channels; ++k) out[k] = static_cast<uint16_t>(src[k] << 2);
    return;
  }
  for (int k = 0; k < channels; ++k) {
    out[k] = static_cast<uint16_t>((src[k] << 1) + src[k] + src[k + channels]);
    out[n - channels + k] = static_cast<uint16_t>(src[n - 2 * channels + k] +
                                                  (src[n - channels + k] << 1) + src[n - channels + k]);
  }
  // Interior: same channel one pixel left and right; vectorises.
  for (int i = channels; i < n - channels; ++i)
    out[i] = static_cast<uint16_t>(src[i - channels] + (src[i] << 1) + src[i + channels]);
}

void binomial_row_vertical(const uint16_t* a, const uint16_t* b, const uint16_t* c,
                           uint8_t* out, int n) {
  for (int i = 0; i < n; ++i)
    out[i] = static_cast<uint8_t>((a[i] + (b[i] << 1) + c[i] + 8) >> 4);
}

void binomial_smooth(const cv::Mat& src, cv::Mat& dst) {
  if (src.depth() != CV_8U || src.channels() < 1 || src.channels() > 4)
    throw std::invalid_argument("binomial_smooth: expected an 8-bit image with 1-4 channels");
  cv::Mat out(src.size(), src.type());
  if (src.empty()) {
    dst = out;
    return;
  }
  std::vector<uint16_t> ring;
  binomial_rows(
      src, ring, [&](int y) { return out.ptr<uint8_t>(y); }, [](int, const uint8_t*) {});
  dst = out;
}

cv::Vec3b binomial_pixel(const cv::Mat& bgr, int x, int y) {
  static const int w1[3] = {1, 2, 1};
  int acc[3] = {0, 0, 0};
  for (int dy = -1; dy <= 1; ++dy) {
    const int yy = std::min(std::max(y + dy, 0), bgr.rows - 1);
    const cv::Vec3b* row = bgr.ptr<cv::Vec3b>(yy);
    for (int dx = -1; dx <= 1; ++dx) {
      const int xx = std::min(std::max(x + dx, 0), bgr.cols - 1);
      const int wgt = w1[dy + 1] * w1[dx + 1];
      for (int k = 0; k < 3; ++k) acc[k] += wgt * row[xx][k];
    }
  }
  return {static_cast<uint8_t>((acc[0] + 8) >> 4), static_cast<uint8_t>((acc[1] + 8) >> 4),
          static_cast<uint8_t>((acc[2] + 8) >> 4)};
}

}  // namespace tether::colour
