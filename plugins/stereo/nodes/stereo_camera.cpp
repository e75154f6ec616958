// stereo_camera: a side-by-side UVC stereo camera over V4L2 (how a ZED appears: one frame
// holding the left image in its left half and the right image in its right half).
#include <algorithm>
#include <cctype>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include "rig_params.hpp"
#include "stereo_pair_builder.hpp"

namespace tether::stereo {

class StereoCamera : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("Side-by-side UVC stereo camera (V4L2): each frame split into left and right half.");
    s.own_thread();  // blocks on the device
    out_ = s.output<StereoPair>("pair", "left and right half (bgr8) with intrinsics, baseline");
    left_out_ = s.output<Image>("left",
                                "the pair's rectified left image alone (same stamp), "
                                "for nodes that take an Image");
    s.param("device", &device_, "/dev/video0", "V4L2 device path, or its index (\"0\")");
    s.param("width", &width_, 1344,
            "width of the whole side-by-side frame (ZED: 1344 = 2 x 672 for 672x376)")
        .range(2, 16384);
    s.param("height", &height_, 376, "frame height").range(1, 16384);
    s.param("fps", &fps_, 30.0, "requested frame rate").range(1, 1000);
    s.param("max_frames", &max_frames_, 0, "stop after this many frames (0: no limit)").min(0);
    declare_rig_params(s, &rig_);
  }

  void start(const Params&) override {
    builder_ = std::make_unique<StereoPairBuilder>(rig_);
    const bool index = !device_.empty() && std::all_of(device_.begin(), device_.end(), [](char c) {
      return std::isdigit(static_cast<unsigned char>(c));
    });
    const bool ok =
        index ? cap_.open(std::stoi(device_), cv::CAP_V4L2) : cap_.open(device_, cv::CAP_V4L2);
    if (!ok || !cap_.isOpened())
      throw std::runtime_error("cannot open stereo camera '" + device_ +
                               "' over V4L2: is it connected, and readable by this user "
                               "(group video)?");
    cap_.set(cv::CAP_PROP_FRAME_WIDTH, width_);
    cap_.set(cv::CAP_PROP_FRAME_HEIGHT, height_);
    cap_.set(cv::CAP_PROP_FPS, fps_);
  }

  void process(Context& ctx) override {
    if (ctx.stopping() || (max_frames_ > 0 && sent_ >= max_frames_)) return ctx.finish();
    cv::Mat frame;
    if (!cap_.read(frame) || frame.empty())
      throw std::runtime_error("stereo camera '" + device_ + "' delivered no frame");
    if (frame.cols != width_ || frame.rows != height_)
      throw std::runtime_error("stereo camera '" + device_ + "' delivers " +
                               std::to_string(frame.cols) + "x" + std::to_string(frame.rows) +
                               " frames, not the " + std::to_string(width_) + "x" +
                               std::to_string(height_) +
                               " asked for: set width and height to "
                               "a mode it supports (v4l2-ctl --list-formats-ext)");
    cv::Mat l, r;
    StereoPairBuilder::split_side_by_side(frame, l, r);
    StereoPair pair = builder_->make(l.clone(), r.clone(), device_);  // the driver reuses frame
    ctx.set_stamp(now_ns());
    ++sent_;
    send_pair(ctx, out_, left_out_, std::move(pair));
  }

  void stop() override { cap_.release(); }

 private:
  Output<StereoPair> out_;
  Output<Image> left_out_;
  std::string device_;
  RigParams rig_;
  std::unique_ptr<StereoPairBuilder> builder_;
  cv::VideoCapture cap_;
  int width_ = 1344, height_ = 376;
  double fps_ = 30;
  int64_t max_frames_ = 0, sent_ = 0;
};

}  // namespace tether::stereo

TETHER_PLUGIN(tether::stereo::StereoCamera, "stereo_camera")
