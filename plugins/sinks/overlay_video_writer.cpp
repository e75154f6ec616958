// overlay_video_writer: writes frames with the tracked person drawn on them (box, face centre
// and area, search window, ground truth) to a video file through cv::VideoWriter.
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <cmath>
#include <filesystem>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "output_path.hpp"

namespace tether::sinks {

class OverlayVideoWriter : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("Draws the target (box, face, search window, truth) on frames and writes a video.");
    s.own_thread();  // encodes and writes video: long calls that wait on the disk
    image_ = s.input<Image>("image", "frame (bgr8 or mono8)");
    target_ = s.input<Target>("target", "target of the same frame (synchronised by stamp)");
    window_ = s.input<Window>("window", "search window, drawn dashed-blue").latest().optional();
    truth_ = s.input<GroundTruth>("truth", "ground truth (drawn white when its stamp matches)")
                 .latest()
                 .optional();
    s.param("path", &path_, "", "output video (.avi: MJPG, .mp4: mp4v, or `fourcc`)").required();
    s.param("fps", &fps_, 30.0, "frame rate written in the file").range(0.1, 1000);
    s.param("fourcc", &fourcc_text_, "",
            "four-character codec code overriding the extension's default");
  }

  void start(const Params&) override {
    check_writable(path_, "overlay video");
    std::string cc = fourcc_text_;
    if (cc.empty())
      cc = std::filesystem::path(path_).extension() == ".mp4" ? "mp4v" : "MJPG";
    if (cc.size() != 4)
      throw std::invalid_argument("param 'fourcc' must have four characters, got '" + cc + "'");
    fourcc_ = cv::VideoWriter::fourcc(cc[0], cc[1], cc[2], cc[3]);
  }

  void process(Context& ctx) override {
    auto img = ctx.get(image_);
    auto t = ctx.get(target_);
    if (img->pixels.empty()) throw std::runtime_error("overlay_video_writer: empty frame");
    cv::Mat frame;
    if (img->pixels.channels() == 1)
      cv::cvtColor(img->pixels, frame, cv::COLOR_GRAY2BGR);
    else if (img->pixels.channels() == 3)
      frame = img->pixels.clone();
    else
      throw std::runtime_error("overlay_video_writer: frames must have 1 or 3 channels, got " +
                               std::to_string(img->pixels.channels()));
    if (!writer_.isOpened()) {
      size_ = frame.size();
      if (!writer_.open(path_, fourcc_, fps_, size_))
        throw std::runtime_error("cannot open video writer for '" + path_ +
                                 "' (codec unavailable? try fourcc MJPG with an .avi name)");
    } else if (frame.size() != size_) {
      throw std::runtime_error("overlay_video_writer: frame size changed from " +
                               std::to_string(size_.width) + "x" + std::to_string(size_.height) +
                               " to " + std::to_string(frame.cols) + "x" +
                               std::to_string(frame.rows));
    }
    draw(frame, *t, ctx);
    writer_.write(frame);
    ++frames_;
  }

  void stop() override { writer_.release(); }
  long frames() const { return frames_; }

 private:
  void draw(cv::Mat& f, const Target& t, Context& ctx) const {
    if (auto w = ctx.get(window_); w && !w->full_frame)
      cv::rectangle(f, w->box, {255, 128, 0}, 1, cv::LINE_4);
    if (auto g = ctx.get(truth_); g && g->present && ctx.packet(truth_).stamp_ns == ctx.stamp_ns())
      cv::rectangle(f, g->box, {255, 255, 255}, 1);
    if (t.present) {
      const cv::Scalar colour = t.confidence > 0 ? cv::Scalar(0, 220, 0) : cv::Scalar(0, 160, 255);
      cv::rectangle(f, t.box, colour, 2);
      const int r = std::max(2, static_cast<int>(std::sqrt(std::max(t.area, 0.0) / M_PI)));
      cv::circle(f, t.center, r, {0, 0, 255}, 1);
      cv::drawMarker(f, t.center, {0, 0, 255}, cv::MARKER_CROSS, 8);
    } else {
      cv::putText(f, "lost", {8, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 255}, 2);
    }
  }

  Input<Image> image_;
  Input<Target> target_;
  Input<Window> window_;
  Input<GroundTruth> truth_;
  std::string path_, fourcc_text_;
  double fps_ = 30;
  int fourcc_ = 0;
  cv::VideoWriter writer_;
  cv::Size size_;
  long frames_ = 0;
};

}  // namespace tether::sinks

TETHER_PLUGIN(tether::sinks::OverlayVideoWriter, "overlay_video_writer")
