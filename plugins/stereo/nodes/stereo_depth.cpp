// stereo_depth: disparity of a rectified pair (SGBM or BM) as depth in metres, Z = f * B / d,
// over the whole frame or only inside a search window, at full or reduced resolution.
#include "stereo_depth.hpp"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <tether/plugin.hpp>
#include <tether/types.hpp>

namespace tether::stereo {

class StereoDepthNode : public Node {
 public:
  void declare(Spec& s) override {
    s.doc(
        "Depth (m, NaN unknown) of the left image of a rectified pair, with cv::StereoSGBM "
        "or cv::StereoBM; optionally only inside a search window, or at reduced resolution.");
    pair_ = s.input<StereoPair>("pair", "rectified stereo pair with intrinsics and baseline");
    window_ = s.input<Window>("window",
                              "where to compute (with `roi`), e.g. a tracker's "
                              "search window on a delayed edge; full_frame or none "
                              "yet: the whole frame")
                  .latest()
                  .optional();
    depth_ = s.output<DepthImage>("depth",
                                  "CV_32F metres, NaN unknown; size and camera of the "
                                  "left image");
    disparity_ = s.output<Image>("disparity",
                                 "32FC1 disparity in left-image pixels, NaN "
                                 "unknown");
    auto rebuild = [this] { estimator_.reset(); };
    DisparitySettings& d = settings_;
    s.param("algorithm", &d.algorithm, "sgbm",
            "matcher: sgbm (cv::StereoSGBM) or bm "
            "(cv::StereoBM, grey, faster, sparser)")
        .choices({"sgbm", "bm"});
    s.param("mode", &d.mode, "sgbm_3way",
            "SGBM paths: sgbm (5), hh (8, slow), sgbm_3way "
            "(3, fastest), hh4 (4)")
        .choices({"sgbm", "hh", "sgbm_3way", "hh4"});
    s.param("num_disparities", &d.num_disparities, 64,
            "disparity search range at full resolution, px; a multiple of 16. The nearest "
            "depth seen is f * B / (min_disparity + num_disparities - 1)")
        .range(16, 1024);
    s.param("min_disparity", &d.min_disparity, 0, "smallest disparity searched, px")
        .range(-1024, 1024);
    s.param("block_size", &d.block_size, 5, "matched block side, px, odd (sgbm 1..11, bm 5..51)")
        .range(1, 51);
    s.param("p1", &d.p1, 0,
            "SGBM penalty for a disparity step of 1 (0: 8 * channels * "
            "block_size^2)")
        .min(0)
        .on_change(rebuild);
    s.param("p2", &d.p2, 0, "SGBM penalty for larger steps (0: 32 * channels * block_size^2)")
        .min(0)
        .on_change(rebuild);
    s.param("uniqueness_ratio", &d.uniqueness_ratio, 5,
            "best cost must beat the second best by this percentage, else unknown")
        .range(0, 100)
        .on_change(rebuild);
    s.param("speckle_window_size", &d.speckle_window_size, 100,
            "blobs of at most this many pixels are removed as speckles (0: off)")
        .range(0, 10000)
        .on_change(rebuild);
    s.param("speckle_range", &d.speckle_range, 2, "disparity step, px, that separates blobs")
        .range(0, 64)
        .on_change(rebuild);
    s.param("disp12_max_diff", &d.disp12_max_diff, -1,
            "left-right consistency tolerance, px (< 0: no check)")
        .range(-1, 1024)
        .on_change(rebuild);
    s.param("pre_filter_cap", &d.pre_filter_cap, 63, "clip of the x-derivative prefilter")
        .range(1, 63)
        .on_change(rebuild);
    s.param("texture_threshold", &d.texture_threshold, 10, "bm: least texture for a match")
        .range(0, 10000)
        .on_change(rebuild);
    s.param("grey", &d.grey, true,
            "match grey images (false: SGBM on all three colour channels, about 25 % slower "
            "for a slightly lower bad-pixel rate); bm is always grey")
        .on_change(rebuild);
    s.param("pad_left", &d.pad_left, true,
            "pad the images on the left so that the left num_disparities columns get a "
            "disparity too (false: NaN there, as plain OpenCV)");
    s.param("scale", &d.scale, 1.0,
            "compute at this fraction of the resolution (0.5: half); "
            "disparity rescaled, depth upsampled to full size")
        .range(0.1, 1.0)
        .on_change(rebuild);
    s.param("roi", &roi_, true, "compute only inside the `window` input when one arrives")
        .dynamic();
    s.param("roi_margin", &d.roi_margin, 32,
            "px computed around the window on every side (and num_disparities more on the "
            "left), so that depth inside it matches the full frame's")
        .range(0, 4096)
        .on_change(rebuild);
    s.param("min_depth", &min_depth_, 0.0, "nearer depths are NaN, m").min(0).dynamic();
    s.param("max_depth", &max_depth_, 0.0, "farther depths are NaN, m (0: no limit)")
        .min(0)
        .dynamic();
  }

  void start(const Params&) override { estimator_ = make(); }

  void process(Context& ctx) override {
    const auto pair = ctx.get(pair_);
    const cv::Mat& l = pair->left.pixels;
    const cv::Mat& r = pair->right.pixels;
    const std::string& who = ctx.node_name();
    if (l.empty() || r.empty())
      throw std::runtime_error("node '" + who + "': empty " + (l.empty() ? "left" : "right") +
                               " image in the pair");
    if (l.size() != r.size())
      throw std::runtime_error("node '" + who + "': left image is " + std::to_string(l.cols) + "x" +
                               std::to_string(l.rows) + " but right image is " +
                               std::to_string(r.cols) + "x" + std::to_string(r.rows));
    const CameraInfo& cam = pair->left.camera;
    if (!(cam.fx > 0) || !(pair->baseline_m > 0))
      throw std::runtime_error("node '" + who + "': the pair has no focal length (fx " +
                               std::to_string(cam.fx) + ") or baseline (" +
                               std::to_string(pair->baseline_m) +
                               " m): give its source a calibration, or fx and baseline_m");
    if (!estimator_) estimator_ = make();  // a dynamic parameter changed
    cv::Rect roi;
    if (roi_) {
      const auto w = ctx.get(window_);
      const auto finite = [](const cv::Rect2d& b) {
        return std::abs(b.x) < 1e6 && std::abs(b.y) < 1e6 && b.width > 0 && b.width < 1e6 &&
               b.height > 0 && b.height < 1e6;  // also false for NaN
      };
      // A window that is empty, absurd or outside the image: the whole frame.
      if (w && !w->full_frame && finite(w->box)) {
        const cv::Rect2d& b = w->box;
        roi = cv::Rect(
            cv::Point(static_cast<int>(std::floor(b.x)), static_cast<int>(std::floor(b.y))),
            cv::Point(static_cast<int>(std::ceil(b.x + b.width)),
                      static_cast<int>(std::ceil(b.y + b.height))));
      }
    }
    cv::Mat disparity;
    try {
      disparity = estimator_->compute(l, r, roi);
    } catch (const std::exception& e) {
      throw std::runtime_error("node '" + who + "': " + e.what());
    }
    DepthImage depth;
    depth.depth = disparity_to_depth(disparity, cam.fx, pair->baseline_m, min_depth_, max_depth_);
    depth.camera = cam;
    depth.camera.width = l.cols;
    depth.camera.height = l.rows;
    Image disp;
    disp.pixels = disparity;
    disp.encoding = "32FC1";
    disp.camera = depth.camera;
    ctx.send(depth_, std::move(depth));
    ctx.send(disparity_, std::move(disp));
  }

 private:
  std::unique_ptr<DisparityEstimator> make() const {
    const std::string err = settings_.check();
    if (!err.empty()) throw std::invalid_argument(err);
    return std::make_unique<DisparityEstimator>(settings_);
  }

  Input<StereoPair> pair_;
  Input<Window> window_;
  Output<DepthImage> depth_;
  Output<Image> disparity_;
  DisparitySettings settings_;
  std::unique_ptr<DisparityEstimator> estimator_;
  bool roi_ = true;
  double min_depth_ = 0, max_depth_ = 0;
};

}  // namespace tether::stereo

TETHER_PLUGIN(tether::stereo::StereoDepthNode, "stereo_depth")
