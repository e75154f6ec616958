// video_source: frames from a camera (device index or V4L2 path) or a video file, through
// cv::VideoCapture.
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>
#include <string>
#include <tether/plugin.hpp>
#include <tether/types.hpp>

namespace tether::video {

class VideoSource : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("Camera or video file through cv::VideoCapture; one bgr8 Image per frame.");
    out_ = s.output<Image>("image", "captured frame (bgr8)");
    s.param("path", &path_, "", "video file, V4L2 device path (/dev/video0) or GStreamer "
                                "pipeline; empty: use `device`");
    s.param("device", &device_, -1, "camera index (used when path is empty)").min(-1);
    s.param("width", &width_, 0, "requested frame width (0: as delivered); frames of another "
                                 "size are resized").range(0, 16384);
    s.param("height", &height_, 0, "requested frame height (0: as delivered)").range(0, 16384);
    s.param("fps", &fps_, 0.0, "requested camera rate; for files the playback rate (0: the "
                               "file's)").range(0, 1000);
    s.param("loop", &loop_, false, "files: start again at the end");
    s.param("realtime", &realtime_, true, "pace files to their frame rate; false: as fast as "
                                          "possible (stamps then follow the frame rate, not "
                                          "the wall clock)");
    s.param("max_frames", &max_frames_, 0, "stop after this many frames (0: no limit)").min(0);
  }

  void start(const Params&) override {
    if (path_.empty() && device_ < 0)
      throw std::invalid_argument("set `path` (file or /dev/videoN) or `device` (camera index)");
    live_ = path_.empty() || path_.rfind("/dev/video", 0) == 0;
    // Plain file paths are checked first: OpenCV's own message for a missing file is cryptic.
    const bool url_or_pipeline = path_.find("://") != std::string::npos ||
                                 path_.find('!') != std::string::npos ||
                                 path_.find('%') != std::string::npos;
    if (!path_.empty() && !live_ && !url_or_pipeline && !std::filesystem::exists(path_))
      throw std::runtime_error("video file '" + path_ + "' does not exist");
    const bool ok = path_.empty() ? cap_.open(device_) : cap_.open(path_);
    source_name_ = path_.empty() ? "camera " + std::to_string(device_) : "'" + path_ + "'";
    if (!ok || !cap_.isOpened())
      throw std::runtime_error("cannot open " + source_name_ +
                               (live_ ? " (is the camera connected and readable?)"
                                      : " (missing file or unsupported codec)"));
    if (live_) {
      if (width_ > 0) cap_.set(cv::CAP_PROP_FRAME_WIDTH, width_);
      if (height_ > 0) cap_.set(cv::CAP_PROP_FRAME_HEIGHT, height_);
      if (fps_ > 0) cap_.set(cv::CAP_PROP_FPS, fps_);
    }
    double fps = fps_;
    if (fps <= 0) fps = cap_.get(cv::CAP_PROP_FPS);
    if (!(fps > 0 && fps < 1000)) fps = 30;  // some containers report 0 or garbage
    period_ns_ = static_cast<int64_t>(1e9 / fps);
    t0_ns_ = now_ns();
  }

  void process(Context& ctx) override {
    if (ctx.stopping() || (max_frames_ > 0 && frame_ >= max_frames_)) return ctx.finish();
    const bool pace = realtime_ && !live_ && !ctx.deterministic();
    if (pace) ctx.sleep_until(t0_ns_ + frame_ * period_ns_);
    Image img;
    if (!cap_.read(img.pixels) || img.pixels.empty()) {
      if (frame_ == 0 && !looped_)
        throw std::runtime_error(source_name_ + ": no frame could be read");
      if (!loop_ || live_) return ctx.finish();
      // Rewind; reopen when the backend cannot seek.
      if (!cap_.set(cv::CAP_PROP_POS_FRAMES, 0) || !cap_.read(img.pixels) || img.pixels.empty()) {
        cap_.open(path_);
        if (!cap_.read(img.pixels) || img.pixels.empty())
          throw std::runtime_error(source_name_ + ": cannot rewind for `loop`");
      }
      looped_ = true;
    }
    if (img.pixels.channels() == 1) cv::cvtColor(img.pixels, img.pixels, cv::COLOR_GRAY2BGR);
    if (img.pixels.channels() == 4) cv::cvtColor(img.pixels, img.pixels, cv::COLOR_BGRA2BGR);
    if ((width_ > 0 && img.pixels.cols != width_) || (height_ > 0 && img.pixels.rows != height_)) {
      const int w = width_ > 0 ? width_ : img.pixels.cols * height_ / img.pixels.rows;
      const int h = height_ > 0 ? height_ : img.pixels.rows * width_ / img.pixels.cols;
      cv::resize(img.pixels, img.pixels, cv::Size(w, h), 0, 0, cv::INTER_AREA);
    }
    img.camera.width = img.pixels.cols;
    img.camera.height = img.pixels.rows;
    img.camera.frame_id = source_name_;
    // Capture time when it is real; otherwise the frame's time at the nominal rate.
    ctx.set_stamp(pace || (live_ && !ctx.deterministic()) ? now_ns() : frame_ * period_ns_);
    ++frame_;
    ctx.send(out_, std::move(img));
  }

  void stop() override { cap_.release(); }

 private:
  Output<Image> out_;
  cv::VideoCapture cap_;
  std::string path_, source_name_;
  int device_ = -1, width_ = 0, height_ = 0;
  double fps_ = 0;
  bool loop_ = false, realtime_ = true, live_ = false, looped_ = false;
  int64_t max_frames_ = 0, frame_ = 0, period_ns_ = 0, t0_ns_ = 0;
};

}  // namespace tether::video

TETHER_PLUGIN(tether::video::VideoSource, "video_source")
