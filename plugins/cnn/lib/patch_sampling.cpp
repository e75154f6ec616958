#include "patch_sampling.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace tether::cnn {

std::vector<double> poisson_pool_probabilities(std::size_t size, double lambda, int group) {
  if (group < 1) throw std::invalid_argument("poisson pool: group must be >= 1");
  if (!(lambda > 0)) throw std::invalid_argument("poisson pool: lambda must be > 0");
  std::vector<double> p(size);
  double total = 0;
  for (std::size_t i = 0; i < size; ++i) {
    const double k = std::floor(static_cast<double>(i) / group);
    p[i] = std::exp(k * std::log(lambda) - lambda - std::lgamma(k + 1));  // lambda^k e^-l / k!
    total += p[i];
  }
  for (double& v : p) v /= total;
  return p;
}

std::vector<std::size_t> PoissonPoolSampler::sample(std::size_t size, std::size_t count,
                                                    std::mt19937& rng) const {
  if (size == 0) throw std::invalid_argument("poisson pool: sampling from an empty pool");
  const auto p = poisson_pool_probabilities(size, lambda_, group_);
  std::vector<double> cdf(p.size());
  std::partial_sum(p.begin(), p.end(), cdf.begin());
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<std::size_t> out(count);
  for (auto& idx : out) {
    const auto it = std::upper_bound(cdf.begin(), cdf.end(), u(rng));
    idx = std::min<std::size_t>(it - cdf.begin(), size - 1);
  }
  return out;
}

void PatchPool::push(cv::Mat patch) {
  patches_.push_front(std::move(patch));
  while (patches_.size() > capacity_) patches_.pop_back();
}

double iou(const cv::Rect2d& a, const cv::Rect2d& b) {
  const double inter = (a & b).area();
  const double uni = a.area() + b.area() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

std::vector<cv::Rect2d> sample_negative_boxes(const cv::Rect2d& target, const cv::Rect2d& region,
                                              const cv::Size& image, std::size_t count,
                                              double max_iou, std::mt19937& rng) {
  // Centres range over the region, kept so that the box stays inside the image.
  const double hw = target.width / 2, hh = target.height / 2;
  const double x0 = std::max(region.x, hw), x1 = std::min(region.x + region.width, image.width - hw);
  const double y0 = std::max(region.y, hh), y1 = std::min(region.y + region.height, image.height - hh);
  std::vector<cv::Rect2d> out;
  if (x1 < x0 || y1 < y0) return out;
  std::uniform_real_distribution<double> ux(x0, std::nextafter(x1, x1 + 1)), uy(y0, std::nextafter(y1, y1 + 1));
  for (std::size_t n = 0; n < count; ++n) {
    for (int attempt = 0; attempt < 50; ++attempt) {
      const cv::Rect2d b(ux(rng) - hw, uy(rng) - hh, target.width, target.height);
      if (iou(b, target) <= max_iou) {
        out.push_back(b);
        break;
      }
    }
  }
  return out;
}

cv::Mat depth_window_fraction(const cv::Mat& depth, double reference, double tolerance,
                              cv::Size window, int stride, int rows, int cols) {
  CV_Assert(depth.type() == CV_32F);
  // NaN compares false, so unknown pixels never count as within the band.
  cv::Mat inside = (cv::abs(depth - reference) <= tolerance) & (depth > 0);
  cv::Mat sum;
  cv::integral(inside / 255, sum, CV_32S);
  cv::Mat frac(rows, cols, CV_32F, cv::Scalar(0));
  const double area = static_cast<double>(window.area());
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c) {
      const int y0 = std::min(r * stride, depth.rows), x0 = std::min(c * stride, depth.cols);
      const int y1 = std::min(y0 + window.height, depth.rows), x1 = std::min(x0 + window.width, depth.cols);
      const int n = sum.at<int>(y1, x1) - sum.at<int>(y0, x1) - sum.at<int>(y1, x0) + sum.at<int>(y0, x0);
      frac.at<float>(r, c) = static_cast<float>(n / area);
    }
  return frac;
}

double median_depth(const cv::Mat& depth, const cv::Rect2d& box) {
  if (depth.empty()) return 0;
  const cv::Rect r = cv::Rect(cvFloor(box.x), cvFloor(box.y), cvCeil(box.width), cvCeil(box.height)) &
                     cv::Rect(0, 0, depth.cols, depth.rows);
  std::vector<float> v;
  v.reserve(r.area());
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) {
      const float d = depth.at<float>(y, x);
      if (std::isfinite(d) && d > 0) v.push_back(d);
    }
  if (v.empty()) return 0;
  std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
  return v[v.size() / 2];
}

}  // namespace tether::cnn
