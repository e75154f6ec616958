// OpenCV 4.6 tracking-module trackers behind one interface, for `tether eval --baseline`.
// KCF and CSRT (opencv2/tracking.hpp) and MIL (opencv2/video) use the cv::Tracker API;
// Boosting, MedianFlow, MOSSE and TLD exist only as cv::legacy::Tracker.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace tether::eval {

class BaselineTracker {
 public:
  virtual ~BaselineTracker() = default;
  virtual void init(const cv::Mat& frame, const cv::Rect2d& box) = 0;
  /// False when the tracker reports the target lost; `box` is then unchanged.
  virtual bool update(const cv::Mat& frame, cv::Rect2d& box) = 0;
};

/// The accepted names: kcf, csrt, mil, boosting, medianflow, mosse, tld.
const std::vector<std::string>& baseline_names();
/// Throws std::invalid_argument listing the accepted names for an unknown one.
std::unique_ptr<BaselineTracker> make_baseline(const std::string& name);

/// True for the trackers that draw from C's process-wide rand() (MIL's and Boosting's random
/// Haar features, TLD's): a run of one gives the same result only when it starts from the same
/// seed and no other such run draws meanwhile.
bool draws_from_process_rand(const std::string& name);

}  // namespace tether::eval
