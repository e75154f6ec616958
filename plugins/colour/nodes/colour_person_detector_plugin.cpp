// colour_person_detector: the paper's face+shirt colour detector as a tether node.
#include <stdexcept>
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include "colour_person_detector.hpp"
#include "model_fitting.hpp"

namespace tether::colour {

class ColourPersonDetectorNode : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("Face+shirt colour person detector (rg Gaussians, achromatic LUT, face above shirt).");
    image_ = s.input<Image>("image", "frame (bgr8)");
    window_ = s.input<Window>("window", "search window; full frame when absent or full_frame")
                  .latest()
                  .optional();
    target_ = s.output<Target>("target", "face centre and area, person box (face and shirt), "
                                         "confidence, present");
    debug_ = s.output<Image>("debug", "search region: red face / blue shirt probability, green "
                                      "selected pixels (only computed when `debug` is true)");
    s.param("model_file", "", "colour model YAML (`tether colour-model`); empty: fit from "
                              "`init_box` on the first frame");
    s.param("init_box", std::vector<double>{}, "[x, y, w, h] person box in the first frame: "
                                                "face model from its head, shirt from its torso");
    s.param("lighting", "auto", "model pair to use, or auto (closest scene intensity, next pair "
                                "after `switch_after_lost` misses)");
    s.param("face_threshold", 0.1, "min relative probability exp(-d^2/2) of face pixels").range(0.001, 0.999);
    s.param("shirt_threshold", 0.1, "min relative probability of shirt pixels").range(0.001, 0.999);
    s.param("max_dilations", 5, "dilation rounds allowed to make face and shirt touch").range(0, 32);
    s.param("adapt", true, "adapt the models over time (eq. 4)");
    s.param("switch_after_lost", 10, "auto lighting: misses before trying the next pair").min(1);
    s.param("intensity_low", 10.0, "achromatic at or below this intensity (1..100)").range(0, 100);
    s.param("intensity_high", 95.0, "achromatic at or above this intensity (1..100)").range(0, 101);
    s.param("saturation_min", 10.0, "achromatic at or below this saturation (1..180)").range(0, 180);
    s.param("min_face_area", 4.0, "px; smaller face candidates are ignored").min(0);
    s.param("face_area_min_ratio", 0.1, "face area / reference: lower bound").min(0);
    s.param("face_area_max_ratio", 10.0, "face area / reference: upper bound").min(0);
    s.param("shirt_area_min_ratio", 0.2, "shirt area / reference: lower bound").min(0);
    s.param("shirt_area_max_ratio", 10.0, "shirt area / reference: upper bound").min(0);
    s.param("min_window", 24, "px: smallest search window").min(1);
    s.param("debug", false, "compute the debug image");
  }

  void start(const Params& p) override {
    config_ = DetectorConfig{};
    config_.achromatic.intensity_low = p.get<double>("intensity_low");
    config_.achromatic.intensity_high = p.get<double>("intensity_high");
    config_.achromatic.saturation_min = p.get<double>("saturation_min");
    config_.face_threshold = p.get<double>("face_threshold");
    config_.shirt_threshold = p.get<double>("shirt_threshold");
    config_.max_dilations = p.get<int>("max_dilations");
    config_.adapt = p.get<bool>("adapt");
    config_.lighting = p.get<std::string>("lighting");
    config_.switch_after_lost = p.get<int>("switch_after_lost");
    config_.selection.min_face_area = p.get<double>("min_face_area");
    config_.selection.face_area_min_ratio = p.get<double>("face_area_min_ratio");
    config_.selection.face_area_max_ratio = p.get<double>("face_area_max_ratio");
    config_.selection.shirt_area_min_ratio = p.get<double>("shirt_area_min_ratio");
    config_.selection.shirt_area_max_ratio = p.get<double>("shirt_area_max_ratio");
    config_.min_window = p.get<int>("min_window");
    config_.debug = p.get<bool>("debug");
    init_box_ = p.get<std::vector<double>>("init_box");
    const std::string file = p.get<std::string>("model_file");
    detector_.reset();
    first_ = true;
    if (!init_box_.empty() && init_box_.size() != 4)
      throw std::invalid_argument("init_box must be [x, y, w, h], got " +
                                  std::to_string(init_box_.size()) + " numbers");
    if (!file.empty()) {
      detector_ = std::make_unique<ColourPersonDetector>(config_, ColourModelSet::load_yaml(file));
    } else if (init_box_.empty()) {
      throw std::invalid_argument("set model_file (a YAML from `tether colour-model`) or "
                                  "init_box [x, y, w, h] to fit the models on the first frame");
    }
  }

  void process(Context& ctx) override {
    auto img = ctx.get(image_);
    if (!img) return;
    const cv::Mat& bgr = img->pixels;
    if (!detector_) {
      if (bgr.empty()) throw std::invalid_argument("empty first frame: cannot fit from init_box");
      ColourModelSet set;
      set.pairs.push_back(fit_models_from_box(
          bgr, cv::Rect2d(init_box_[0], init_box_[1], init_box_[2], init_box_[3]),
          config_.achromatic));
      config_.lighting = "auto";
      detector_ = std::make_unique<ColourPersonDetector>(config_, std::move(set));
    }
    cv::Rect search;
    if (first_ && init_box_.size() == 4) {
      // The box says where the person is: the first search is around it, not the whole frame.
      search = cv::Rect(cvRound(init_box_[0] - init_box_[2] / 2), cvRound(init_box_[1] - init_box_[3] / 2),
                        cvRound(2 * init_box_[2]), cvRound(2 * init_box_[3]));
    } else if (auto w = ctx.get(window_); w && !w->full_frame && w->box.area() > 0)
      search = cv::Rect(cvRound(w->box.x), cvRound(w->box.y), cvRound(w->box.width),
                        cvRound(w->box.height));
    const Detection d = detector_->detect(bgr, search);
    first_ = false;
    Target t;
    t.present = d.present;
    t.center = d.face_center;
    t.area = d.face_area;
    t.box = d.person_box;
    t.confidence = d.confidence;
    ctx.send(target_, std::move(t));
    if (config_.debug) {
      Image dbg;
      detector_->debug_image(dbg.pixels, bgr.size());
      dbg.camera = img->camera;
      ctx.send(debug_, std::move(dbg));
    }
  }

  /// The detector, for tests and tools that inspect a run.
  const ColourPersonDetector* detector() const { return detector_.get(); }

 private:
  Input<Image> image_;
  Input<Window> window_;
  Output<Target> target_;
  Output<Image> debug_;
  DetectorConfig config_;
  std::vector<double> init_box_;
  bool first_ = true;
  std::unique_ptr<ColourPersonDetector> detector_;
};

}  // namespace tether::colour

TETHER_PLUGIN(tether::colour::ColourPersonDetectorNode, "colour_person_detector")
