// otb_source: an OTB-layout image sequence, frame by frame, with its ground-truth box, in
// 0-based pixels (OTB's files are 1-based; OtbSequence converts on reading).
#include <stdexcept>
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include "otb_sequence.hpp"

namespace tether::video {

class OtbSource : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("OTB image sequence (img/%04d.jpg + groundtruth_rect.txt): frames and ground truth.");
    image_ = s.output<Image>("image", "frame (bgr8)");
    truth_ = s.output<GroundTruth>("truth", "ground truth of the frame (same stamp): present, "
                                            "box (x,y,w,h in 0-based pixels: the file's 1-based "
                                            "x,y minus 1), its centre, frame number (1-based)");
    s.param("path", &path_, "", "sequence folder").required();
    s.param("fps", &fps_, 30.0, "frame rate for stamps and pacing").range(0.1, 1000);
    s.param("realtime", &realtime_, false, "pace frames to `fps`; false: as fast as possible");
    s.param("loop", &loop_, false, "start again after the last frame");
    s.param("first_frame", &first_frame_, 1, "1-based frame to start at").min(1);
    s.param("max_frames", &max_frames_, 0, "stop after this many frames (0: all)").min(0);
  }

  void start(const Params&) override {
    seq_ = OtbSequence::load(path_);
    period_ns_ = static_cast<int64_t>(1e9 / fps_);
    first_ = static_cast<size_t>(first_frame_ - 1);
    if (first_ >= seq_.size())
      throw std::invalid_argument("first_frame " + std::to_string(first_ + 1) + " beyond the " +
                                  std::to_string(seq_.size()) + " frames of " + seq_.dir);
    next_ = first_;
    t0_ns_ = now_ns();
  }

  void process(Context& ctx) override {
    if (ctx.stopping() || (max_frames_ > 0 && sent_ >= max_frames_)) return ctx.finish();
    if (next_ >= seq_.size()) {
      if (!loop_) return ctx.finish();
      next_ = first_;
    }
    if (realtime_) ctx.sleep_until(t0_ns_ + sent_ * period_ns_);
    Image img;
    img.pixels = seq_.read_frame(next_);
    img.camera.width = img.pixels.cols;
    img.camera.height = img.pixels.rows;
    img.camera.frame_id = seq_.frames[next_];
    GroundTruth t;
    t.frame = static_cast<int>(next_ + 1);
    t.present = seq_.has_truth(next_);
    if (t.present) {
      t.box = seq_.truth[next_];
      t.center = {t.box.x + t.box.width / 2, t.box.y + t.box.height / 2};
    }
    ctx.set_stamp(sent_ * period_ns_);
    ++next_;
    ++sent_;
    ctx.send(image_, std::move(img));
    ctx.send(truth_, std::move(t));
  }

 private:
  Output<Image> image_;
  Output<GroundTruth> truth_;
  OtbSequence seq_;
  std::string path_;
  double fps_ = 30;
  int64_t first_frame_ = 1;
  int64_t period_ns_ = 0, t0_ns_ = 0, max_frames_ = 0, sent_ = 0;
  size_t first_ = 0, next_ = 0;
  bool realtime_ = false, loop_ = false;
};

}  // namespace tether::video

TETHER_PLUGIN(tether::video::OtbSource, "otb_source")
