// LatencyHistogram: durations in bounded memory (HdrHistogram-like log-linear buckets), so an
// 8-hour run keeps a few kilobytes per node instead of one entry per process() call. Below
// 64 ns buckets are exact; above, each power of two has 64 buckets, so a quantile read at its
// bucket's middle is within 1/128 (0.8%) of the true value.
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

namespace tether::detail {

class LatencyHistogram {
 public:
  void add(int64_t ns) {
    if (ns < 0) ns = 0;
    if (counts_.empty()) counts_.assign(kBuckets, 0);
    ++counts_[index(static_cast<uint64_t>(ns))];
    ++n_;
    sum_ += static_cast<double>(ns);
    if (n_ == 1 || ns < min_) min_ = ns;
    if (ns > max_) max_ = ns;
  }
  uint64_t count() const { return n_; }
  double mean() const { return n_ ? sum_ / static_cast<double>(n_) : 0; }
  int64_t max() const { return max_; }
  int64_t min() const { return min_; }

  /// The nearest-rank quantile (k = round(q (n - 1)) of the sorted values), in ns.
  double quantile(double q) const {
    if (n_ == 0) return 0;
    const uint64_t k = std::min<uint64_t>(n_ - 1, static_cast<uint64_t>(q * (n_ - 1) + 0.5));
    uint64_t seen = 0;
    for (size_t i = 0; i < counts_.size(); ++i) {
      seen += counts_[i];
      if (seen > k) {
        const double mid = middle(i);
        return std::clamp(mid, static_cast<double>(min_), static_cast<double>(max_));
      }
    }
    return static_cast<double>(max_);
  }

  static size_t index(uint64_t v) {
    if (v < kSub) return static_cast<size_t>(v);
    const int e = 63 - __builtin_clzll(v);  // >= 6
    const uint64_t sub = (v >> (e - 6)) & (kSub - 1);
    return kSub + static_cast<size_t>(e - 6) * kSub + static_cast<size_t>(sub);
  }
  /// Middle of bucket i's value range.
  static double middle(size_t i) {
    if (i < kSub) return static_cast<double>(i);
    const size_t e = (i - kSub) / kSub + 6, sub = (i - kSub) % kSub;
    const double width = static_cast<double>(uint64_t{1} << (e - 6));
    const double lo = static_cast<double>((uint64_t{1} << e) + sub * (uint64_t{1} << (e - 6)));
    return lo + (width - 1) / 2;
  }

 private:
  static constexpr uint64_t kSub = 64;
  static constexpr size_t kBuckets = kSub + (64 - 6) * kSub;
  std::vector<uint64_t> counts_;  // allocated on the first value
  uint64_t n_ = 0;
  double sum_ = 0;
  int64_t min_ = 0, max_ = 0;
};

}  // namespace tether::detail
