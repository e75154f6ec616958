#include "model_fitting.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "binomial_smooth.hpp"

namespace tether::colour {
namespace {

void check_bgr(const cv::Mat& bgr, const char* what) {
  if (bgr.empty()) throw std::invalid_argument(std::string(what) + ": empty image");
  if (bgr.type() != CV_8UC3)
    throw std::invalid_argument(std::string(what) + ": expected a bgr8 image (8-bit, 3 channels), got " +
                                std::to_string(bgr.channels()) + " channel(s) of depth " +
                                std::to_string(bgr.depth()));
}

// Smoothed chromaticity samples of a region, achromatic pixels left out.
std::vector<Eigen::Vector2d> samples(const cv::Mat& bgr, const cv::Mat& mask, const cv::Rect& region,
                                     const RgLut& lut) {
  std::vector<Eigen::Vector2d> out;
  const cv::Rect r = region & cv::Rect(0, 0, bgr.cols, bgr.rows);
  for (int y = r.y; y < r.y + r.height; ++y)
    for (int x = r.x; x < r.x + r.width; ++x) {
      if (!mask.empty() && !mask.at<uint8_t>(y, x)) continue;
      const cv::Vec3b p = binomial_pixel(bgr, x, y);
      const int cell = lut.cell(p[0], p[1], p[2]);
      if (!lut.chromatic(cell)) continue;
      const double s = p[0] + p[1] + p[2];
      out.emplace_back(p[2] / s, p[1] / s);
    }
  return out;
}

GaussianColourModel fit(const std::vector<Eigen::Vector2d>& v) {
  RgStatistics st;
  for (const auto& z : v) st.add(z(0), z(1));
  return st.model();
}

// Median and MAD: a start that the part's majority colour decides, not its outliers.
GaussianColourModel robust_start(const std::vector<Eigen::Vector2d>& v) {
  GaussianColourModel m;
  for (int k = 0; k < 2; ++k) {
    std::vector<double> c(v.size());
    for (size_t i = 0; i < v.size(); ++i) c[i] = v[i](k);
    std::nth_element(c.begin(), c.begin() + c.size() / 2, c.end());
    const double med = c[c.size() / 2];
    for (double& x : c) x = std::abs(x - med);
    std::nth_element(c.begin(), c.begin() + c.size() / 2, c.end());
    const double sd = 1.4826 * c[c.size() / 2];
    m.mu(k) = med;
    m.Sigma(k, k) = sd * sd + 1e-5;
  }
  return m;
}

}  // namespace

int accumulate_rg(const cv::Mat& bgr, const cv::Mat& mask, const cv::Rect& region,
                  const RgLut& lut, RgStatistics& stats) {
  check_bgr(bgr, "accumulate_rg");
  const auto v = samples(bgr, mask, region, lut);
  for (const auto& z : v) stats.add(z(0), z(1));
  return static_cast<int>(v.size());
}

int count_model_pixels(const cv::Mat& bgr, const cv::Mat& mask, const cv::Rect& region,
                       const RgLut& lut, const GaussianColourModel& m, double d2) {
  int n = 0;
  for (const auto& z : samples(bgr, mask, region, lut))
    if (m.mahalanobis2(z) <= d2) ++n;
  return n;
}

namespace {

// A horizontally centred band of box `b`: `width` of its width, rows `top` to `bottom` of its
// height (shares), clipped to the image and at least one pixel.
cv::Rect box_band(const cv::Rect2d& b, double width, double top, double bottom, cv::Size image) {
  const double w = b.width * width;
  const cv::Rect2d r(b.x + 0.5 * (b.width - w), b.y + top * b.height, w, (bottom - top) * b.height);
  return cv::Rect(cvRound(r.x), cvRound(r.y), std::max(1, cvRound(r.width)),
                  std::max(1, cvRound(r.height))) &
         cv::Rect(0, 0, image.width, image.height);
}

}  // namespace

cv::Rect head_region(const cv::Rect2d& b, const BoxLayout& l, cv::Size image) {
  return box_band(b, l.head_width, l.head_top, l.head_bottom, image);
}

cv::Rect torso_region(const cv::Rect2d& b, const BoxLayout& l, cv::Size image) {
  return box_band(b, l.torso_width, l.torso_top, l.torso_bottom, image);
}

ColourModelPair fit_models_from_box(const cv::Mat& bgr, const cv::Rect2d& person_box,
                                    const AchromaticCriterion& achromatic,
                                    const BoxLayout& layout, double area_d2) {
  check_bgr(bgr, "fit_models_from_box");
  if (!(person_box.width > 0 && person_box.height > 0) ||
      (cv::Rect2d(0, 0, bgr.cols, bgr.rows) & person_box).area() <= 0)
    throw std::invalid_argument("fit_models_from_box: box (" + std::to_string(person_box.x) + ", " +
                                std::to_string(person_box.y) + ", " +
                                std::to_string(person_box.width) + ", " +
                                std::to_string(person_box.height) + ") does not cover the " +
                                std::to_string(bgr.cols) + "x" + std::to_string(bgr.rows) + " image");
  const RgLut lut(achromatic);
  ColourModelPair pair;
  pair.name = "initial";
  const cv::Rect parts[2] = {head_region(person_box, layout, bgr.size()),
                             torso_region(person_box, layout, bgr.size())};
  const char* names[2] = {"head (face)", "torso (shirt)"};
  // Background model from a ring around the box: part pixels it explains well are background
  // showing through (a head is narrower than its box), not face or shirt.
  const cv::Rect box(cvRound(person_box.x), cvRound(person_box.y), cvRound(person_box.width),
                     cvRound(person_box.height));
  const int mx = std::max(2, box.width / 2), my = std::max(2, box.height / 4);
  const cv::Rect outer = cv::Rect(box.x - mx, box.y - my, box.width + 2 * mx, box.height + 2 * my) &
                         cv::Rect(0, 0, bgr.cols, bgr.rows);
  cv::Mat ring(bgr.size(), CV_8UC1, cv::Scalar(0));
  ring(outer).setTo(255);
  ring(box & cv::Rect(0, 0, bgr.cols, bgr.rows)).setTo(0);
  const std::vector<Eigen::Vector2d> bg = samples(bgr, ring, outer, lut);
  const GaussianColourModel background = bg.size() >= 5 ? fit(bg) : GaussianColourModel{};
  for (int k = 0; k < 2; ++k) {
    std::vector<Eigen::Vector2d> v = samples(bgr, cv::Mat(), parts[k], lut);
    if (background.valid()) {
      std::vector<Eigen::Vector2d> fg;
      for (const auto& z : v)
        if (background.mahalanobis2(z) > layout.background_d2) fg.push_back(z);
      if (fg.size() >= 5) v.swap(fg);
    }
    if (v.size() < 5)
      throw std::invalid_argument(std::string("fit_models_from_box: only ") +
                                  std::to_string(v.size()) + " chromatic pixels in the " +
                                  names[k] + " part of the box; the achromatic criterion "
                                  "rejects the rest (too dark, too bright or grey)");
    GaussianColourModel m = robust_start(v);
    // Refit on the typical samples: the parts also hold hair, background and shadows.
    for (int it = 0; it < layout.refits; ++it) {
      std::vector<Eigen::Vector2d> kept;
      for (const auto& z : v)
        if (m.mahalanobis2(z) <= layout.relevance_d2) kept.push_back(z);
      if (kept.size() < 5) break;
      m = fit(kept);
    }
    (k == 0 ? pair.face : pair.shirt) = m;
    // Threshold calibrated on the surroundings: accept at most `background_accept` of them.
    if (bg.size() >= 20) {
      std::vector<double> d2;
      d2.reserve(bg.size());
      for (const auto& z : bg) d2.push_back(m.mahalanobis2(z));
      const size_t q = static_cast<size_t>(layout.background_accept * (d2.size() - 1));
      std::nth_element(d2.begin(), d2.begin() + q, d2.end());
      const double c = std::clamp(d2[q], layout.min_threshold_d2, area_d2);
      (k == 0 ? pair.face_threshold : pair.shirt_threshold) = std::exp(-0.5 * c);
    }
    const double area = count_model_pixels(bgr, cv::Mat(), parts[k], lut, m, area_d2);
    (k == 0 ? pair.reference_face_area : pair.reference_shirt_area) = area;
  }
  double sum = 0;
  for (int y = 0; y < bgr.rows; y += 4)
    for (int x = 0; x < bgr.cols; x += 4) {
      const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
      sum += intensity_1_100(p[0] + p[1] + p[2]);
    }
  pair.scene_intensity = sum / (((bgr.rows + 3) / 4) * ((bgr.cols + 3) / 4));
  return pair;
}

}  // namespace tether::colour
