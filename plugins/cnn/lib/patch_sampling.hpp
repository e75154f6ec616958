// Training-set selection and candidate gating of the online CNN tracker (paper Sec. III):
// the class-1 pool sampled with a Poisson law over its age, class-0 patches drawn uniformly
// around the target, and the depth gate that drops windows off the target's depth.
#pragma once

#include <cstddef>
#include <deque>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

namespace tether::cnn {

/// Selection probability of each queue index of a class-1 pool of `size` patches, index 0 the
/// most recent: p(i) proportional to Poisson(k = floor(i / group); lambda), shared equally by
/// the patches of one group (paper eq. 1, group = 10), normalised over the indices present.
std::vector<double> poisson_pool_probabilities(std::size_t size, double lambda, int group = 10);

/// Draws queue indices with poisson_pool_probabilities (inverse CDF, as the paper's Fig. 3).
class PoissonPoolSampler {
 public:
  PoissonPoolSampler(double lambda = 1.0, int group = 10) : lambda_(lambda), group_(group) {}
  /// `count` indices into a pool of `size` patches (size > 0).
  std::vector<std::size_t> sample(std::size_t size, std::size_t count, std::mt19937& rng) const;

 private:
  double lambda_;
  int group_;
};

/// FIFO of the last `capacity` class-1 patches; index 0 is the newest.
class PatchPool {
 public:
  explicit PatchPool(std::size_t capacity = 50) : capacity_(capacity) {}
  void push(cv::Mat patch);
  std::size_t size() const { return patches_.size(); }
  std::size_t capacity() const { return capacity_; }
  const cv::Mat& at(std::size_t queue_index) const { return patches_.at(queue_index); }
  void clear() { patches_.clear(); }

 private:
  std::size_t capacity_;
  std::deque<cv::Mat> patches_;  // front: newest
};

/// `count` boxes of `target`'s size whose centres are uniform in `region` (clipped to
/// `image`), each overlapping `target` by at most `max_iou`: the class-0 patches "around" it.
/// Fewer come back only when the region leaves no room (after 50 tries per box).
std::vector<cv::Rect2d> sample_negative_boxes(const cv::Rect2d& target, const cv::Rect2d& region,
                                              const cv::Size& image, std::size_t count,
                                              double max_iou, std::mt19937& rng);

double iou(const cv::Rect2d& a, const cv::Rect2d& b);

/// Depth gate (paper Fig. 2c): for each candidate window of size `window` placed at
/// (col * stride, row * stride) in `depth` (32F metres, 0 or NaN unknown) for rows x cols
/// positions, the share of its pixels within `reference` +- `tolerance`. A window is kept when
/// that share is at least the gate's fraction (0.7 in the paper).
cv::Mat depth_window_fraction(const cv::Mat& depth, double reference, double tolerance,
                              cv::Size window, int stride, int rows, int cols);

/// Median of the known depths (finite, > 0) inside `box` (clipped); 0 when none.
double median_depth(const cv::Mat& depth, const cv::Rect2d& box);

}  // namespace tether::cnn
