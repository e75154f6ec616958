#include "connected_components.hpp"

#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace tether::colour {

int ConnectedComponents::find(int a) {
  while (glue_[a] != a) {
    glue_[a] = glue_[glue_[a]];  // path halving keeps the glue table shallow
    a = glue_[a];
  }
  return a;
}

void ConnectedComponents::label(const cv::Mat& mask, cv::Point offset) {
  if (mask.type() != CV_8UC1)
    throw std::invalid_argument("ConnectedComponents::label: expected a CV_8UC1 mask");
  offset_ = offset;
  runs_.clear();
  glue_.clear();
  components_.clear();
  row_start_.assign(mask.rows + 1, 0);
  const int w = mask.cols;
  int prev_begin = 0, prev_end = 0;
  for (int y = 0; y < mask.rows; ++y) {
    const uint8_t* p = mask.ptr<uint8_t>(y);
    row_start_[y] = static_cast<int>(runs_.size());
    int x = 0;
    int k = prev_begin;  // first run of the previous row that may still touch
    while (x < w) {
      // Skip background eight pixels at a time.
      while (x + 8 <= w) {
        uint64_t word;
        std::memcpy(&word, p + x, 8);
        if (word) break;
        x += 8;
      }
      while (x < w && !p[x]) ++x;
      if (x >= w) break;
      const int x0 = x;
      while (x < w && p[x]) ++x;
      const int x1 = x - 1;
      int lab = -1;
      // 8-connectivity: a run above touches when it overlaps [x0 - 1, x1 + 1].
      while (k < prev_end && runs_[k].x1 < x0 - 1) ++k;
      for (int j = k; j < prev_end && runs_[j].x0 <= x1 + 1; ++j) {
        const int other = find(runs_[j].component);
        if (lab < 0) {
          lab = other;
        } else if (other != lab) {
          // Equivalence: the smaller label wins (glue table).
          const int lo = std::min(lab, other), hi = std::max(lab, other);
          glue_[hi] = lo;
          lab = lo;
        }
      }
      if (lab < 0) {
        lab = static_cast<int>(glue_.size());
        glue_.push_back(lab);
      }
      runs_.push_back({y, x0, x1, lab});
    }
    prev_begin = row_start_[y];
    prev_end = static_cast<int>(runs_.size());
  }
  row_start_[mask.rows] = static_cast<int>(runs_.size());

  // Second pass: one dense index per region, then the region statistics.
  std::vector<int> dense(glue_.size(), -1);
  std::vector<double> sx, sy;
  for (Run& r : runs_) {
    const int root = find(r.component);
    if (dense[root] < 0) {
      dense[root] = static_cast<int>(components_.size());
      components_.push_back({});
      sx.push_back(0);
      sy.push_back(0);
    }
    const int c = dense[root];
    r.component = c;
    const int n = r.x1 - r.x0 + 1;
    Component& comp = components_[c];
    const cv::Rect rb(r.x0 + offset_.x, r.y + offset_.y, n, 1);
    comp.box = comp.area == 0 ? rb : (comp.box | rb);
    comp.area += n;
    sx[c] += 0.5 * n * (r.x0 + r.x1) + static_cast<double>(n) * offset_.x;
    sy[c] += static_cast<double>(n) * (r.y + offset_.y);
  }
  for (size_t c = 0; c < components_.size(); ++c) {
    components_[c].cx = sx[c] / components_[c].area;
    components_[c].cy = sy[c] / components_[c].area;
  }
}

void ConnectedComponents::measure(const cv::Mat& mask) {
  if (mask.type() != CV_8UC1 || mask.rows + 1 != static_cast<int>(row_start_.size()))
    throw std::invalid_argument("ConnectedComponents::measure: mask differs from the labelled one");
  std::vector<double> sx(components_.size(), 0), sy(components_.size(), 0);
  std::vector<int> x0(components_.size(), std::numeric_limits<int>::max()), y0 = x0;
  std::vector<int> x1(components_.size(), std::numeric_limits<int>::min()), y1 = x1;
  for (Component& c : components_) c.area = 0;
  for (const Run& r : runs_) {
    const uint8_t* p = mask.ptr<uint8_t>(r.y);
    int n = 0;
    double s = 0;
    int lo = -1, hi = -1;
    for (int x = r.x0; x <= r.x1; ++x)
      if (p[x]) {
        ++n;
        s += x;
        if (lo < 0) lo = x;
        hi = x;
      }
    if (!n) continue;
    const int c = r.component;
    components_[c].area += n;
    sx[c] += s + static_cast<double>(n) * offset_.x;
    sy[c] += static_cast<double>(n) * (r.y + offset_.y);
    x0[c] = std::min(x0[c], lo + offset_.x);
    x1[c] = std::max(x1[c], hi + offset_.x);
    y0[c] = std::min(y0[c], r.y + offset_.y);
    y1[c] = std::max(y1[c], r.y + offset_.y);
  }
  for (size_t c = 0; c < components_.size(); ++c) {
    Component& comp = components_[c];
    if (comp.area == 0) {
      comp.box = {};
      continue;
    }
    comp.cx = sx[c] / comp.area;
    comp.cy = sy[c] / comp.area;
    comp.box = cv::Rect(x0[c], y0[c], x1[c] - x0[c] + 1, y1[c] - y0[c] + 1);
  }
}

std::pair<int, int> ConnectedComponents::row_runs(int y) const {
  const int r = y;
  if (r < 0 || r + 1 >= static_cast<int>(row_start_.size())) return {0, 0};
  return {row_start_[r], row_start_[r + 1]};
}

cv::Mat ConnectedComponents::label_image(cv::Size size) const {
  cv::Mat out(size, CV_32SC1, cv::Scalar(0));
  for (const Run& r : runs_) {
    const int y = r.y + offset_.y;
    if (y < 0 || y >= size.height) continue;
    for (int x = r.x0 + offset_.x; x <= r.x1 + offset_.x; ++x)
      if (x >= 0 && x < size.width) out.at<int>(y, x) = r.component + 1;
  }
  return out;
}

}  // namespace tether::colour
