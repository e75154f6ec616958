#include "stereo_depth.hpp"

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace tether::stereo {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

std::string wxh(cv::Size s) { return std::to_string(s.width) + "x" + std::to_string(s.height); }

int round_up16(double v) { return std::max(16, static_cast<int>(std::ceil(v / 16.0)) * 16); }

}  // namespace

std::string DisparitySettings::check() const {
  auto bad = [](const std::string& name, const std::string& value, const std::string& why) {
    return "parameter '" + name + "' value " + value + " " + why;
  };
  if (algorithm != "sgbm" && algorithm != "bm")
    return bad("algorithm", "'" + algorithm + "'", "is not one of sgbm, bm");
  if (mode != "sgbm" && mode != "hh" && mode != "sgbm_3way" && mode != "hh4")
    return bad("mode", "'" + mode + "'", "is not one of sgbm, hh, sgbm_3way, hh4");
  if (num_disparities <= 0 || num_disparities % 16 != 0)
    return bad("num_disparities", std::to_string(num_disparities),
               "must be a positive multiple of 16");
  if (block_size % 2 == 0 || block_size < 1)
    return bad("block_size", std::to_string(block_size), "must be odd and positive");
  if (algorithm == "sgbm" && block_size > 11)
    return bad("block_size", std::to_string(block_size), "is too large for sgbm (1..11)");
  if (algorithm == "bm" && (block_size < 5 || block_size > 51))
    return bad("block_size", std::to_string(block_size), "must be 5..51 for bm");
  if (p1 < 0 || p2 < 0 || (p2 > 0 && p2 <= p1))
    return bad("p2", std::to_string(p2),
               "must be greater than p1 (" + std::to_string(p1) + "), or both 0 for the defaults");
  if (!(scale > 0.05 && scale <= 1.0))
    return bad("scale", std::to_string(scale), "must be in (0.05, 1]");
  if (roi_margin < 0) return bad("roi_margin", std::to_string(roi_margin), "must be >= 0");
  if (pre_filter_cap < 1 || pre_filter_cap > 63)
    return bad("pre_filter_cap", std::to_string(pre_filter_cap), "must be 1..63");
  return "";
}

DisparityEstimator::DisparityEstimator(const DisparitySettings& settings) : s_(settings) {
  const std::string err = s_.check();
  if (!err.empty()) throw std::invalid_argument(err);
  // At reduced resolution disparities shrink by the same factor.
  nd_ = s_.scale == 1.0 ? s_.num_disparities : round_up16(s_.num_disparities * s_.scale);
  min_d_ = static_cast<int>(std::floor(s_.min_disparity * s_.scale));
}

cv::Ptr<cv::StereoMatcher> DisparityEstimator::matcher_for(int channels) const {
  const int slot = channels == 1 ? 0 : 1;
  if (matchers_[slot]) return matchers_[slot];
  const int bs = s_.block_size;
  if (s_.algorithm == "bm") {
    auto bm = cv::StereoBM::create(nd_, bs);
    bm->setMinDisparity(min_d_);
    bm->setUniquenessRatio(s_.uniqueness_ratio);
    bm->setSpeckleWindowSize(s_.speckle_window_size);
    bm->setSpeckleRange(s_.speckle_range * 16);  // BM's range is in 1/16 px, SGBM's in px
    bm->setDisp12MaxDiff(s_.disp12_max_diff);
    bm->setPreFilterCap(s_.pre_filter_cap);
    bm->setTextureThreshold(s_.texture_threshold);
    matchers_[slot] = bm;
  } else {
    const int mode = s_.mode == "hh"          ? cv::StereoSGBM::MODE_HH
                     : s_.mode == "hh4"       ? cv::StereoSGBM::MODE_HH4
                     : s_.mode == "sgbm_3way" ? cv::StereoSGBM::MODE_SGBM_3WAY
                                              : cv::StereoSGBM::MODE_SGBM;
    const int p1 = s_.p1 > 0 ? s_.p1 : 8 * channels * bs * bs;
    const int p2 = s_.p2 > 0 ? s_.p2 : 32 * channels * bs * bs;
    matchers_[slot] =
        cv::StereoSGBM::create(min_d_, nd_, bs, p1, p2, s_.disp12_max_diff, s_.pre_filter_cap,
                               s_.uniqueness_ratio, s_.speckle_window_size, s_.speckle_range, mode);
  }
  return matchers_[slot];
}

cv::Rect DisparityEstimator::matched_region(cv::Rect roi, cv::Size size) const {
  const int pad = s_.pad_left ? std::max(0, min_d_ + nd_) : 0;
  const cv::Rect image(0, 0, size.width, size.height);
  const cv::Rect r = roi.area() > 0 ? (roi & image) : image;
  const int m = roi.area() > 0 ? s_.roi_margin : 0;
  // A pixel x matches x - d for d in [min_d, min_d + nd): that many columns more on the left
  // (and on the right for negative disparities).
  const int left_reach = std::max(0, min_d_ + nd_), right_reach = std::max(0, -min_d_);
  const int x0 = std::max(-pad, r.x - left_reach - m);
  const int y0 = std::max(0, r.y - m);
  const int x1 = std::min(size.width, r.x + r.width + right_reach + m);
  const int y1 = std::min(size.height, r.y + r.height + m);
  return {x0, y0, x1 - x0, y1 - y0};
}

cv::Mat DisparityEstimator::compute_working(const cv::Mat& left, const cv::Mat& right,
                                            cv::Rect roi) const {
  const cv::Rect image(0, 0, left.cols, left.rows);
  const cv::Rect c = matched_region(roi, left.size());
  const cv::Rect inside = c & image;
  const int pad = inside.x - c.x;
  cv::Mat l, r;
  // The same replicated columns as padding the whole frame would give (ISOLATED: never
  // read the parent image beyond `inside`).
  cv::copyMakeBorder(left(inside), l, 0, 0, pad, 0, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  cv::copyMakeBorder(right(inside), r, 0, 0, pad, 0, cv::BORDER_REPLICATE | cv::BORDER_ISOLATED);
  if ((s_.algorithm == "bm" || s_.grey) && l.channels() != 1) {
    cv::cvtColor(l, l, cv::COLOR_BGR2GRAY);
    cv::cvtColor(r, r, cv::COLOR_BGR2GRAY);
  }
  const cv::Rect out = roi.area() > 0 ? (roi & image) : image;
  cv::Mat canvas(left.size(), CV_32F, cv::Scalar(kNaN));
  // No column of the region can reach a match: nothing to compute (and OpenCV 4.6's SGBM
  // aborts the process on such an image instead of throwing).
  const int matchable = l.cols + std::min(min_d_, 0) - std::max(min_d_ + nd_, 0);
  if (matchable <= s_.block_size || l.rows <= s_.block_size) return canvas;
  cv::Mat d16;
  try {
    matcher_for(l.channels())->compute(l, r, d16);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(s_.algorithm + " failed on a " + wxh(l.size()) + " region: " + e.err);
  }
  cv::Mat d;
  d16.convertTo(d, CV_32F, 1.0 / 16);
  // Unmatched pixels come back as (min_disparity - 1) * 16.
  d.setTo(kNaN, d16 < min_d_ * 16);
  d(cv::Rect(out.x - c.x, out.y - c.y, out.width, out.height)).copyTo(canvas(out));
  return canvas;
}

cv::Mat DisparityEstimator::compute(const cv::Mat& left, const cv::Mat& right, cv::Rect roi) const {
  if (left.empty() || right.empty())
    throw std::runtime_error(std::string("empty ") + (left.empty() ? "left" : "right") + " image");
  if (left.size() != right.size())
    throw std::runtime_error("left image is " + wxh(left.size()) + " but right image is " +
                             wxh(right.size()));
  if (left.type() != right.type() || left.depth() != CV_8U ||
      (left.channels() != 1 && left.channels() != 3))
    throw std::runtime_error("left and right images must both be 8-bit grey or bgr8");
  const cv::Rect image(0, 0, left.cols, left.rows);
  if (roi.area() > 0 && (roi & image).area() == 0) roi = {};  // outside the frame: search it all
  if (s_.scale == 1.0) return compute_working(left, right, roi);
  cv::Mat ls, rs;
  const cv::Size small(std::max(1, cvRound(left.cols * s_.scale)),
                       std::max(1, cvRound(left.rows * s_.scale)));
  cv::resize(left, ls, small, 0, 0, cv::INTER_AREA);
  cv::resize(right, rs, small, 0, 0, cv::INTER_AREA);
  const double fx = static_cast<double>(ls.cols) / left.cols;
  const double fy = static_cast<double>(ls.rows) / left.rows;
  cv::Rect roi_s;
  if (roi.area() > 0) {
    const cv::Rect r = roi & image;
    const int x0 = static_cast<int>(std::floor(r.x * fx)),
              y0 = static_cast<int>(std::floor(r.y * fy));
    const int x1 = static_cast<int>(std::ceil((r.x + r.width) * fx));
    const int y1 = static_cast<int>(std::ceil((r.y + r.height) * fy));
    roi_s = cv::Rect(x0, y0, x1 - x0, y1 - y0);
  }
  cv::Mat d = compute_working(ls, rs, roi_s);
  d *= 1.0 / fx;  // disparity in full-resolution pixels
  cv::Mat full;
  // Nearest neighbour: interpolating would smear NaN and mix depths across edges.
  cv::resize(d, full, left.size(), 0, 0, cv::INTER_NEAREST);
  if (roi.area() > 0) {
    cv::Mat outside(left.size(), CV_8U, cv::Scalar(255));
    outside(roi & image).setTo(0);
    full.setTo(kNaN, outside);
  }
  return full;
}

cv::Mat disparity_to_depth(const cv::Mat& disparity, double f, double baseline_m, double min_depth,
                           double max_depth) {
  CV_Assert(disparity.type() == CV_32F);
  cv::Mat depth(disparity.size(), CV_32F);
  const double fB = f * baseline_m;
  const double hi = max_depth > 0 ? max_depth : std::numeric_limits<double>::infinity();
  for (int y = 0; y < disparity.rows; ++y) {
    const float* d = disparity.ptr<float>(y);
    float* z = depth.ptr<float>(y);
    for (int x = 0; x < disparity.cols; ++x) {
      const double Z = d[x] > 0 ? fB / d[x] : -1;  // NaN > 0 is false too
      z[x] = (Z > 0 && Z >= min_depth && Z <= hi) ? static_cast<float>(Z) : kNaN;
    }
  }
  return depth;
}

}  // namespace tether::stereo
