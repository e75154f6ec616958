#include "colour_person_detector.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "binomial_smooth.hpp"
#include "dilate_until_touch.hpp"
#include "morphology.hpp"

namespace tether::colour {

ColourPersonDetector::ColourPersonDetector(const DetectorConfig& config, ColourModelSet models)
    : config_(config), models_(std::move(models)), lut_(config.achromatic) {
  if (models_.pairs.empty())
    throw std::invalid_argument("colour detector: no model pair (give a model file or a box)");
  for (const auto& p : models_.pairs) {
    p.face.validate("model pair '" + p.name + "' face");
    p.shirt.validate("model pair '" + p.name + "' shirt");
  }
  if (!(config_.face_threshold > 0 && config_.face_threshold < 1 && config_.shirt_threshold > 0 &&
        config_.shirt_threshold < 1))
    throw std::invalid_argument("colour detector: thresholds must lie in (0, 1)");
  if (config_.lighting != "auto") {
    pair_ = models_.find(config_.lighting);
    if (pair_ < 0) {
      std::string names;
      for (const auto& p : models_.pairs) names += (names.empty() ? "" : ", ") + p.name;
      throw std::invalid_argument("colour detector: lighting '" + config_.lighting +
                                  "' is not a model pair (have: " + names + "; or auto)");
    }
  }
  rebuild_tables();
}

void ColourPersonDetector::set_config(const DetectorConfig& config, bool face_threshold_wins,
                                      bool shirt_threshold_wins) {
  if (!(config.face_threshold > 0 && config.face_threshold < 1 && config.shirt_threshold > 0 &&
        config.shirt_threshold < 1))
    throw std::invalid_argument("colour detector: thresholds must lie in (0, 1)");
  const AchromaticCriterion& a = config.achromatic;
  const AchromaticCriterion& b = config_.achromatic;
  const bool lut_changed = a.intensity_low != b.intensity_low ||
                           a.intensity_high != b.intensity_high ||
                           a.saturation_min != b.saturation_min;
  for (ColourModelPair& p : models_.pairs) {
    if (face_threshold_wins) p.face_threshold = 0;  // 0: the configuration's
    if (shirt_threshold_wins) p.shirt_threshold = 0;
  }
  const std::string lighting = config_.lighting;
  const bool debug = config_.debug;
  config_ = config;
  config_.lighting = lighting;
  config_.debug = debug;
  if (lut_changed) lut_ = RgLut(config_.achromatic);
  rebuild_tables();
}

void ColourPersonDetector::use_pair(int index) {
  pair_ = std::clamp(index, 0, static_cast<int>(models_.pairs.size()) - 1);
  have_last_ = false;
  rebuild_tables();
}

void ColourPersonDetector::rebuild_tables() {
  const ColourModelPair& mp = models_.pairs[pair_];
  face_threshold_ = mp.face_threshold > 0 ? mp.face_threshold : config_.face_threshold;
  shirt_threshold_ = mp.shirt_threshold > 0 ? mp.shirt_threshold : config_.shirt_threshold;
  face_level_ = std::max<uint8_t>(1, ProbabilityTable::level(face_threshold_));
  shirt_level_ = std::max<uint8_t>(1, ProbabilityTable::level(shirt_threshold_));
  face_table_.build(models_.pairs[pair_].face, lut_);
  shirt_table_.build(models_.pairs[pair_].shirt, lut_);
  build_class_table(face_table_, face_level_, shirt_table_, shirt_level_, classes_);
  // The per-pixel loop indexes rbin * (kRgBins + 1) + gbin with unclamped bins in
  // 0..kRgBins (a channel equal to the sum gives kRgBins): one more row and column, no clamp.
  constexpr int stride = kRgBins + 1;
  wide_classes_.assign(stride * stride, 0);
  for (int rb = 0; rb <= kRgBins; ++rb)
    for (int gb = 0; gb <= kRgBins; ++gb)
      wide_classes_[rb * stride + gb] =
          classes_[std::min(rb, kRgBins - 1) * kRgBins + std::min(gb, kRgBins - 1)];
}

// Smoothing (two [1 2 1] passes), rg cell through the LUT and class table, one row at a time.
void ColourPersonDetector::segment(const cv::Mat& roi) {
  const int w = roi.cols, h = roi.rows;
  srow_.resize(3 * static_cast<size_t>(w));
  raw_face_.create(h, w, CV_8UC1);
  raw_shirt_.create(h, w, CV_8UC1);
  if (config_.debug) {
    face_prob_.create(h, w, CV_8UC1);
    shirt_prob_.create(h, w, CV_8UC1);
  }
  const uint8_t* cls = wide_classes_.data();
  band_first_ = band_last_ = -1;
  binomial_rows(roi, hrows_, [&](int) { return srow_.data(); }, [&](int y, const uint8_t* row) {
    const uint8_t* s = row;
    uint8_t* f = raw_face_.ptr<uint8_t>(y);
    uint8_t* sh = raw_shirt_.ptr<uint8_t>(y);
    uint8_t any = 0;
    for (int x = 0; x < w; ++x, s += 3) {
      const uint32_t k = lut_.scale(s[0] + s[1] + s[2]);
      const uint32_t c = ((s[2] * k) >> 16) * (kRgBins + 1) + ((s[1] * k) >> 16);
      const uint8_t v = cls[c];
      any |= v;
      f[x] = static_cast<uint8_t>(-(v & 1));
      sh[x] = static_cast<uint8_t>(-(v >> 1));
    }
    if (any) {
      if (band_first_ < 0) band_first_ = y;
      band_last_ = y;
    }
    if (config_.debug) {
      s = row;
      uint8_t* fp = face_prob_.ptr<uint8_t>(y);
      uint8_t* sp = shirt_prob_.ptr<uint8_t>(y);
      for (int x = 0; x < w; ++x, s += 3) {
        const int c = lut_.cell(s[0], s[1], s[2]);
        fp[x] = face_table_[c];
        sp[x] = shirt_table_[c];
      }
    }
  });
}

Detection ColourPersonDetector::detect(const cv::Mat& bgr, const cv::Rect& window) {
  if (bgr.empty()) throw std::invalid_argument("colour detector: empty frame");
  if (bgr.type() != CV_8UC3)
    throw std::invalid_argument("colour detector: expected a bgr8 image (8-bit, 3 channels), got " +
                                std::to_string(bgr.channels()) + " channel(s) of depth " +
                                std::to_string(bgr.depth()) + "; convert it upstream");
  const cv::Rect frame(0, 0, bgr.cols, bgr.rows);
  if (first_frame_ && config_.lighting == "auto" && models_.pairs.size() > 1) {
    // Lighting rule, first part: the pair recorded under the most similar scene brightness.
    double sum = 0;
    int n = 0;
    for (int y = 0; y < bgr.rows; y += 8)
      for (int x = 0; x < bgr.cols; x += 8, ++n) {
        const cv::Vec3b p = bgr.at<cv::Vec3b>(y, x);
        sum += intensity_1_100(p[0] + p[1] + p[2]);
      }
    const double I = sum / std::max(n, 1);
    int best = 0;
    double best_diff = 1e9;
    for (size_t i = 0; i < models_.pairs.size(); ++i)
      if (models_.pairs[i].scene_intensity >= 0 &&
          std::abs(models_.pairs[i].scene_intensity - I) < best_diff) {
        best_diff = std::abs(models_.pairs[i].scene_intensity - I);
        best = static_cast<int>(i);
      }
    if (best != pair_) use_pair(best);
  }
  first_frame_ = false;

  cv::Rect roi = frame;
  const bool windowed = window.area() > 0;
  if (windowed) {
    cv::Rect r = window;
    const int m = config_.min_window;
    if (r.width < m) r = cv::Rect(r.x - (m - r.width) / 2, r.y, m, r.height);
    if (r.height < m) r = cv::Rect(r.x, r.y - (m - r.height) / 2, r.width, m);
    roi = r & frame;
    if (roi.area() <= 0) roi = frame;  // the window left the image: search everything
  }
  last_roi_ = roi;
  const cv::Mat img = bgr(roi);
  segment(img);
  // Morphology and labelling only on the rows holding candidates, with room for the closing
  // and every dilation round: outside them the masks are empty and stay so.
  const int margin = config_.max_dilations + 2;
  band_ = band_first_ < 0 ? 0 : std::max(0, band_first_ - margin);
  const int band_end = band_first_ < 0 ? 0 : std::min(img.rows, band_last_ + 1 + margin);
  const cv::Mat raw_face = raw_face_.rowRange(band_, std::max(band_, band_end));
  const cv::Mat raw_shirt = raw_shirt_.rowRange(band_, std::max(band_, band_end));
  close3x3(raw_face, closed_face_, scratch_);
  close3x3(raw_shirt, closed_shirt_, scratch_);
  closed_face_.copyTo(dil_face_);
  closed_shirt_.copyTo(dil_shirt_);

  Detection d;
  d.searched = roi;
  d.pair = models_.pairs[pair_].name;
  const ColourModelPair& mp = models_.pairs[pair_];
  std::optional<cv::Point2d> prior;
  double prior_sigma = 0;
  // Continuity: prefer the face nearest the last one. A window (centred on the predicted
  // person, not on the face) only weakly prefers its centre.
  if (have_last_) {
    prior = last_center_;
    prior_sigma = windowed ? 0.5 * std::hypot(window.width, window.height)
                           : 0.25 * std::hypot(bgr.cols, bgr.rows);
  } else if (windowed) {
    prior = cv::Point2d(window.x + 0.5 * window.width, window.y + 0.5 * window.height);
    prior_sigma = std::hypot(window.width, window.height);
  }
  Person person;
  // Dilate until a face and a shirt candidate share a pixel; keep going (within the bound)
  // while the touching pairs fail the selection rule.
  for (int round = 0; band_first_ >= 0 && round <= config_.max_dilations; ++round) {
    const int used = dilate_until_touch(dil_face_, dil_shirt_, config_.max_dilations - round, scratch_);
    if (used < 0) break;
    round += used;
    face_cc_.label(dil_face_, roi.tl() + cv::Point(0, band_));
    shirt_cc_.label(dil_shirt_, roi.tl() + cv::Point(0, band_));
    const auto pairs = touching_pairs(face_cc_, shirt_cc_);
    face_cc_.measure(closed_face_);
    shirt_cc_.measure(closed_shirt_);
    person = select_person(face_cc_, shirt_cc_, pairs, mp.reference_face_area, config_.selection,
                           prior, prior_sigma, mp.reference_shirt_area);
    d.dilation_rounds = round;
    if (person.found || round == config_.max_dilations) break;
    dilate3x3(dil_face_, dil_face_, scratch_);
    dilate3x3(dil_shirt_, dil_shirt_, scratch_);
  }
  last_person_ = person;
  d.candidates = person.candidates;
  if (!person.found) {
    have_last_ = false;
    if (config_.lighting == "auto" && models_.pairs.size() > 1 &&
        ++lost_ >= config_.switch_after_lost) {
      use_pair((pair_ + 1) % static_cast<int>(models_.pairs.size()));
      lost_ = 0;
    }
    return d;
  }
  lost_ = 0;
  d.present = true;
  d.face_center = {person.face_region.cx, person.face_region.cy};
  d.face_area = person.face_region.area;
  d.shirt_area = person.shirt_region.area;
  const cv::Rect& fb = person.face_region.box;
  const cv::Rect& sb = person.shirt_region.box;
  d.face_box = cv::Rect2d(fb.x, fb.y, fb.width, fb.height);
  d.shirt_box = cv::Rect2d(sb.x, sb.y, sb.width, sb.height);
  d.person_box = person.box;
  d.confidence = person.confidence;
  if (config_.adapt) d.rate = adapt(img, person, d);
  last_areas_ = {d.face_area, d.shirt_area};
  last_center_ = d.face_center;
  have_last_ = true;
  return d;
}

double ColourPersonDetector::adapt(const cv::Mat& roi, const Person& person, const Detection& d) {
  ColourModelPair& mp = models_.pairs[pair_];
  const double rate = have_last_ ? accommodation_rate({d.face_area, d.shirt_area}, last_areas_,
                                                      mp.reference_face_area, config_.adaptation)
                                 : 0;
  if (rate <= 0) return 0;
  // New means and covariances of the pixels the models classified in the chosen regions.
  auto measure = [&](const ConnectedComponents& cc, int comp, const cv::Mat& raw, double threshold) {
    RgStatistics st;
    for (const Run& r : cc.runs()) {
      if (r.component != comp) continue;
      const uint8_t* m = raw.ptr<uint8_t>(r.y + band_);
      for (int x = r.x0; x <= r.x1; ++x) {
        if (!m[x]) continue;
        const cv::Vec3b p = binomial_pixel(roi, x, r.y + band_);
        const double s = p[0] + p[1] + p[2];
        st.add(p[2] / s, p[1] / s);
      }
    }
    GaussianColourModel g = st.model(0);
    // Thresholded samples under-estimate Sigma; undo it so the model does not shrink.
    g.Sigma /= truncated_variance_factor(-2.0 * std::log(threshold));
    return st.n >= 5 ? g : GaussianColourModel{};
  };
  const GaussianColourModel face = measure(face_cc_, person.face, raw_face_, face_threshold_);
  const GaussianColourModel shirt =
      measure(shirt_cc_, person.shirt, raw_shirt_, shirt_threshold_);
  if (face.valid()) mp.face = adapt_model(mp.face, face, rate);
  if (shirt.valid()) mp.shirt = adapt_model(mp.shirt, shirt, rate);
  rebuild_tables();
  return rate;
}

void ColourPersonDetector::debug_image(cv::Mat& out, cv::Size frame) const {
  out.create(frame, CV_8UC3);
  out.setTo(cv::Scalar::all(0));
  if (!config_.debug || last_roi_.area() <= 0 || face_prob_.size() != last_roi_.size()) return;
  cv::Mat roi = out(last_roi_);
  const cv::Mat zero = cv::Mat::zeros(last_roi_.size(), CV_8UC1);
  cv::Mat sel = zero.clone();
  if (last_person_.found) {
    for (const Run& r : face_cc_.runs())
      if (r.component == last_person_.face) sel.row(r.y + band_).colRange(r.x0, r.x1 + 1) |= closed_face_.row(r.y).colRange(r.x0, r.x1 + 1);
    for (const Run& r : shirt_cc_.runs())
      if (r.component == last_person_.shirt) sel.row(r.y + band_).colRange(r.x0, r.x1 + 1) |= closed_shirt_.row(r.y).colRange(r.x0, r.x1 + 1);
  }
  const cv::Mat planes[3] = {shirt_prob_, sel, face_prob_};
  cv::merge(planes, 3, roi);
}

}  // namespace tether::colour
