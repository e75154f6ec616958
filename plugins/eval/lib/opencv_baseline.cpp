#include "opencv_baseline.hpp"

#include <opencv2/tracking.hpp>
#include <opencv2/tracking/tracking_legacy.hpp>
#include <opencv2/video/tracking.hpp>
#include <stdexcept>

namespace tether::eval {
namespace {

class Modern : public BaselineTracker {
 public:
  explicit Modern(cv::Ptr<cv::Tracker> t) : t_(std::move(t)) {}
  void init(const cv::Mat& frame, const cv::Rect2d& box) override {
    t_->init(frame, cv::Rect(cvRound(box.x), cvRound(box.y), cvRound(box.width),
                             cvRound(box.height)));
  }
  bool update(const cv::Mat& frame, cv::Rect2d& box) override {
    cv::Rect r;
    if (!t_->update(frame, r)) return false;
    box = r;
    return true;
  }

 private:
  cv::Ptr<cv::Tracker> t_;
};

class Legacy : public BaselineTracker {
 public:
  explicit Legacy(cv::Ptr<cv::legacy::Tracker> t) : t_(std::move(t)) {}
  void init(const cv::Mat& frame, const cv::Rect2d& box) override {
    if (!t_->init(frame, box)) throw std::runtime_error("tracker refused the initial box");
  }
  bool update(const cv::Mat& frame, cv::Rect2d& box) override {
    cv::Rect2d r = box;
    if (!t_->update(frame, r)) return false;
    box = r;
    return true;
  }

 private:
  cv::Ptr<cv::legacy::Tracker> t_;
};

}  // namespace

const std::vector<std::string>& baseline_names() {
  static const std::vector<std::string> names{"kcf",        "csrt",  "mil", "boosting",
                                              "medianflow", "mosse", "tld"};
  return names;
}

bool draws_from_process_rand(const std::string& name) {
  return name == "mil" || name == "boosting" || name == "tld";
}

std::unique_ptr<BaselineTracker> make_baseline(const std::string& name) {
  if (name == "kcf") return std::make_unique<Modern>(cv::TrackerKCF::create());
  if (name == "csrt") return std::make_unique<Modern>(cv::TrackerCSRT::create());
  if (name == "mil") return std::make_unique<Modern>(cv::TrackerMIL::create());
  if (name == "boosting") return std::make_unique<Legacy>(cv::legacy::TrackerBoosting::create());
  if (name == "medianflow")
    return std::make_unique<Legacy>(cv::legacy::TrackerMedianFlow::create());
  if (name == "mosse") return std::make_unique<Legacy>(cv::legacy::TrackerMOSSE::create());
  if (name == "tld") return std::make_unique<Legacy>(cv::legacy::TrackerTLD::create());
  std::string list;
  for (const auto& n : baseline_names()) list += (list.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown baseline tracker '" + name + "'; choose from " + list);
}

}  // namespace tether::eval
