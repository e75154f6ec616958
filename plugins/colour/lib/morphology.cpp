#include "morphology.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>

namespace tether::colour {
namespace {

void check_mask(const cv::Mat& m, const char* what) {
  if (m.type() != CV_8UC1) throw std::invalid_argument(std::string(what) + ": expected CV_8UC1 mask");
}

// Row pass: out[x] = op(in[x-1], in[x], in[x+1]); `edge` stands for pixels outside.
template <bool Dilate>
void row_pass(const uint8_t* in, uint8_t* out, int w, uint8_t edge) {
  if (w == 1) {
    out[0] = Dilate ? in[0] : static_cast<uint8_t>(in[0] & edge);
    return;
  }
  if (Dilate) {
    out[0] = in[0] | in[1] | edge;
    for (int x = 1; x < w - 1; ++x) out[x] = in[x - 1] | in[x] | in[x + 1];
    out[w - 1] = in[w - 2] | in[w - 1] | edge;
  } else {
    out[0] = in[0] & in[1] & edge;
    for (int x = 1; x < w - 1; ++x) out[x] = in[x - 1] & in[x] & in[x + 1];
    out[w - 1] = in[w - 2] & in[w - 1] & edge;
  }
}

template <bool Dilate>
void morph3x3(const cv::Mat& src, cv::Mat& dst, cv::Mat& scratch) {
  check_mask(src, Dilate ? "dilate3x3" : "erode3x3");
  const int w = src.cols, h = src.rows;
  const uint8_t edge = Dilate ? 0 : 255;
  scratch.create(src.size(), CV_8UC1);
  for (int y = 0; y < h; ++y) row_pass<Dilate>(src.ptr<uint8_t>(y), scratch.ptr<uint8_t>(y), w, edge);
  dst.create(src.size(), CV_8UC1);
  for (int y = 0; y < h; ++y) {
    const uint8_t* a = scratch.ptr<uint8_t>(y > 0 ? y - 1 : y);
    const uint8_t* b = scratch.ptr<uint8_t>(y);
    const uint8_t* c = scratch.ptr<uint8_t>(y + 1 < h ? y + 1 : y);
    uint8_t* o = dst.ptr<uint8_t>(y);
    // Outside rows: background for dilation (a copy of b changes nothing), foreground for
    // erosion (likewise), so replicating the edge row is exact.
    if (Dilate)
      for (int x = 0; x < w; ++x) o[x] = a[x] | b[x] | c[x];
    else
      for (int x = 0; x < w; ++x) o[x] = a[x] & b[x] & c[x];
  }
}

}  // namespace

void dilate3x3(const cv::Mat& src, cv::Mat& dst, cv::Mat& scratch) { morph3x3<true>(src, dst, scratch); }
void erode3x3(const cv::Mat& src, cv::Mat& dst, cv::Mat& scratch) { morph3x3<false>(src, dst, scratch); }

void close3x3(const cv::Mat& src, cv::Mat& dst, cv::Mat& scratch) {
  dilate3x3(src, dst, scratch);
  erode3x3(dst, dst, scratch);
}

bool masks_overlap(const cv::Mat& a, const cv::Mat& b) {
  check_mask(a, "masks_overlap");
  check_mask(b, "masks_overlap");
  if (a.size() != b.size()) throw std::invalid_argument("masks_overlap: masks differ in size");
  const int w = a.cols;
  for (int y = 0; y < a.rows; ++y) {
    const uint8_t* pa = a.ptr<uint8_t>(y);
    const uint8_t* pb = b.ptr<uint8_t>(y);
    int x = 0;
    for (; x + 8 <= w; x += 8) {
      uint64_t wa, wb;
      std::memcpy(&wa, pa + x, 8);
      std::memcpy(&wb, pb + x, 8);
      if (wa & wb) return true;
    }
    for (; x < w; ++x)
      if (pa[x] & pb[x]) return true;
  }
  return false;
}

}  // namespace tether::colour
