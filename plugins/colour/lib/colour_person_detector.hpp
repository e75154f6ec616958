// The colour face+shirt person detector of the paper, end to end: smoothing, rg tables with
// the achromatic criterion, thresholded probability tables, closing, dilation until face and
// shirt touch, 8-connected components, the selection rule and model adaptation.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "gaussian_colour_model.hpp"
#include "model_adaptation.hpp"
#include "person_selector.hpp"
#include "probability_table.hpp"
#include "rg_lut.hpp"

namespace tether::colour {

struct DetectorConfig {
  AchromaticCriterion achromatic;
  double face_threshold = 0.1;   ///< min relative probability exp(-d^2/2) of a face pixel
  double shirt_threshold = 0.1;  ///< same for the shirt
  int max_dilations = 5;         ///< rounds of dilation to make face and shirt touch
  int min_window = 24;           ///< px: a search window is enlarged to at least this size
  SelectionRule selection;
  AdaptationRule adaptation;
  bool adapt = true;
  std::string lighting = "auto";  ///< a pair name, or auto (see ColourPersonDetector)
  int switch_after_lost = 10;     ///< auto: frames without a person before trying the next pair
  bool debug = false;             ///< keep probability images for debug_image()
};

struct Detection {
  bool present = false;
  cv::Point2d face_center;  ///< face centre of gravity, image pixels
  double face_area = 0, shirt_area = 0;
  cv::Rect2d face_box, shirt_box, person_box;
  double confidence = 0;
  double rate = 0;           ///< accommodation rate a used for this frame
  int dilation_rounds = -1;  ///< rounds until face and shirt touched; -1: they never did
  int candidates = 0;        ///< pairs that passed the rule
  cv::Rect searched;         ///< region examined
  std::string pair;          ///< model pair in use
};

/// Lighting rule (lighting = auto): starts with the pair whose scene_intensity is closest to
/// the first frame's mean intensity (the first pair when none is recorded), and moves to the
/// next pair after `switch_after_lost` frames without a person.
class ColourPersonDetector {
 public:
  /// Throws std::invalid_argument for an empty set, an invalid model or an unknown pair name.
  ColourPersonDetector(const DetectorConfig& config, ColourModelSet models);

  /// Searches `window` (clipped to the image, enlarged to min_window) or, when it is empty,
  /// the whole frame. Throws std::invalid_argument for an empty or non-bgr8 image.
  Detection detect(const cv::Mat& bgr, const cv::Rect& window = {});

  /// Last frame's search region as bgr8: red = face probability, blue = shirt probability,
  /// green = the selected person's face and shirt pixels. Needs config.debug.
  void debug_image(cv::Mat& out, cv::Size frame) const;

  const ColourModelPair& models() const { return models_.pairs[pair_]; }
  int pair_index() const { return pair_; }
  const DetectorConfig& config() const { return config_; }
  /// Switches to pair `index` (tables rebuilt).
  void use_pair(int index);
  /// New tuning while running (thresholds, achromatic criterion, selection rule, dilations,
  /// window size; `lighting` and `debug` are kept): the tables are rebuilt. A model pair's own
  /// calibrated threshold stays in use unless `face_threshold_wins` (`shirt_threshold_wins`):
  /// then the configuration's replaces it in every pair, as the newest setting. Throws
  /// std::invalid_argument, leaving the detector as it was, for thresholds outside (0, 1).
  void set_config(const DetectorConfig& config, bool face_threshold_wins = false,
                  bool shirt_threshold_wins = false);

 private:
  void rebuild_tables();
  void segment(const cv::Mat& roi);
  /// Eq. 4 on the chosen regions; returns the accommodation rate used.
  double adapt(const cv::Mat& roi, const Person& person, const Detection& d);

  DetectorConfig config_;
  ColourModelSet models_;
  RgLut lut_;
  ProbabilityTable face_table_, shirt_table_;
  std::vector<uint8_t> classes_, wide_classes_;
  double face_threshold_ = 0, shirt_threshold_ = 0;  // in use: the pair's, else the config's
  uint8_t face_level_ = 0, shirt_level_ = 0;
  int pair_ = 0;
  bool first_frame_ = true;
  int lost_ = 0;
  ExtractedAreas last_areas_;
  bool have_last_ = false;
  cv::Point2d last_center_;
  // Buffers reused frame after frame: no allocation once sizes settle.
  std::vector<uint16_t> hrows_;
  std::vector<uint8_t> srow_;
  cv::Mat raw_face_, raw_shirt_, closed_face_, closed_shirt_, dil_face_, dil_shirt_, scratch_;
  cv::Mat face_prob_, shirt_prob_;
  ConnectedComponents face_cc_, shirt_cc_;
  cv::Rect last_roi_;
  int band_first_ = -1, band_last_ = -1;  // rows of the search region holding candidates
  int band_ = 0;                          // first row the morphology works on
  Person last_person_;
};

}  // namespace tether::colour
