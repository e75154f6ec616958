// stereo_video_source: a side-by-side stereo video file (left half, right half of each frame).
#include <filesystem>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include "rig_params.hpp"
#include "stereo_pair_builder.hpp"

namespace tether::stereo {

class StereoVideoSource : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("Side-by-side stereo video file (left half | right half) as rectified StereoPairs.");
    s.own_thread();  // decodes files
    out_ = s.output<StereoPair>("pair", "left and right half (bgr8) with intrinsics, baseline");
    left_out_ = s.output<Image>("left",
                                "the pair's rectified left image alone (same stamp), "
                                "for nodes that take an Image");
    s.param("path", &path_, "", "side-by-side video file").required();
    s.param("fps", &fps_, 0.0, "rate of stamps and pacing (0: the file's)").range(0, 1000);
    s.param("realtime", &realtime_, false, "pace frames to the rate; false: as fast as possible");
    s.param("loop", &loop_, false, "start again at the end");
    s.param("max_frames", &max_frames_, 0, "stop after this many frames (0: all)").min(0);
    declare_rig_params(s, &rig_);
  }

  void start(const Params&) override {
    if (!std::filesystem::is_regular_file(path_))
      throw std::runtime_error("video file '" + path_ + "' does not exist");
    if (!cap_.open(path_) || !cap_.isOpened())
      throw std::runtime_error("cannot open video '" + path_ + "' (unsupported codec?)");
    builder_ = std::make_unique<StereoPairBuilder>(rig_);
    double fps = fps_ > 0 ? fps_ : cap_.get(cv::CAP_PROP_FPS);
    if (!(fps > 0 && fps < 1000)) fps = 30;  // some containers report 0 or garbage
    period_ns_ = static_cast<int64_t>(1e9 / fps);
    t0_ns_ = now_ns();
  }

  void process(Context& ctx) override {
    if (ctx.stopping() || (max_frames_ > 0 && sent_ >= max_frames_)) return ctx.finish();
    if (realtime_ && !ctx.deterministic()) ctx.sleep_until(t0_ns_ + sent_ * period_ns_);
    cv::Mat frame;
    if (!cap_.read(frame) || frame.empty()) {
      if (sent_ == 0) throw std::runtime_error("'" + path_ + "': no frame could be read");
      if (!loop_) return ctx.finish();
      cap_.release();  // reopening rewinds every backend, seeking does not
      if (!cap_.open(path_) || !cap_.read(frame) || frame.empty())
        throw std::runtime_error("'" + path_ + "': cannot rewind for `loop`");
    }
    cv::Mat l, r;
    StereoPairBuilder::split_side_by_side(frame, l, r);
    StereoPair pair = builder_->make(l, r, path_);
    ctx.set_stamp(sent_ * period_ns_);
    ++sent_;
    send_pair(ctx, out_, left_out_, std::move(pair));
  }

  void stop() override { cap_.release(); }

 private:
  Output<StereoPair> out_;
  Output<Image> left_out_;
  std::string path_;
  RigParams rig_;
  std::unique_ptr<StereoPairBuilder> builder_;
  cv::VideoCapture cap_;
  double fps_ = 0;
  bool realtime_ = false, loop_ = false;
  int64_t max_frames_ = 0, sent_ = 0, period_ns_ = 0, t0_ns_ = 0;
};

}  // namespace tether::stereo

TETHER_PLUGIN(tether::stereo::StereoVideoSource, "stereo_video_source")
