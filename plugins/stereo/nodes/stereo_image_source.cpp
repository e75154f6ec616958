// stereo_image_source: left/right image files, as printf patterns (left_%03d.png) numbered
// from `first_index`, or one pair given as two plain file names.
#include <cctype>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include "rig_params.hpp"
#include "stereo_pair_builder.hpp"

namespace tether::stereo {
namespace {

// A file-name pattern with at most one %d-style field (%d, %03d, %5d); "%%" is a literal %.
// Checked here rather than handed to snprintf, so that a stray %s cannot crash the source.
class FramePattern {
 public:
  FramePattern() = default;
  FramePattern(const std::string& param, const std::string& pattern) {
    for (size_t i = 0; i < pattern.size(); ++i) {
      if (pattern[i] != '%') {
        (field_ ? suffix_ : prefix_) += pattern[i];
        continue;
      }
      if (i + 1 < pattern.size() && pattern[i + 1] == '%') {
        (field_ ? suffix_ : prefix_) += '%';
        ++i;
        continue;
      }
      size_t j = i + 1;
      if (j < pattern.size() && pattern[j] == '0') zero_ = true;
      while (j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j]))) ++j;
      if (j >= pattern.size() || pattern[j] != 'd' || field_)
        throw std::invalid_argument("parameter '" + param + "' value '" + pattern +
                                    "': use one integer field such as %d or %03d (and %% for "
                                    "a literal %)");
      width_ = std::stoi("0" + pattern.substr(i + 1, j - i - 1));
      field_ = true;
      i = j;
    }
  }
  bool numbered() const { return field_; }
  std::string name(int64_t index) const {
    if (!field_) return prefix_;
    std::string n = std::to_string(index);
    if (static_cast<int>(n.size()) < width_) n.insert(0, width_ - n.size(), zero_ ? '0' : ' ');
    return prefix_ + n + suffix_;
  }

 private:
  std::string prefix_, suffix_;
  bool field_ = false, zero_ = false;
  int width_ = 0;
};

}  // namespace

class StereoImageSource : public Node {
 public:
  void declare(Spec& s) override {
    s.doc(
        "Left/right image files (printf patterns such as left_%03d.png, or one pair of plain "
        "file names) as rectified StereoPairs.");
    s.own_thread();  // reads files
    out_ = s.output<StereoPair>("pair", "left and right image (bgr8) with intrinsics, baseline");
    left_out_ = s.output<Image>("left",
                                "the pair's rectified left image alone (same stamp), "
                                "for nodes that take an Image");
    s.param("left", &left_, "", "left images: a pattern such as left_%03d.png, or one file")
        .required();
    s.param("right", &right_, "", "right images, as `left`").required();
    s.param("first_index", &first_, 0, "number of the first pair (patterns)").min(0);
    s.param("count", &count_, 0,
            "pairs to read (0: until a file is missing); a missing file before that is an error")
        .min(0);
    s.param("fps", &fps_, 30.0, "rate of the stamps (and of pacing with `realtime`)")
        .range(0.01, 1000);
    s.param("realtime", &realtime_, false, "pace pairs to `fps`; false: as fast as possible");
    s.param("loop", &loop_, false, "start again after the last pair");
    declare_rig_params(s, &rig_);
  }

  void start(const Params&) override {
    lp_ = FramePattern("left", left_);
    rp_ = FramePattern("right", right_);
    if (lp_.numbered() != rp_.numbered())
      throw std::invalid_argument(
          "`left` and `right` must both be patterns or both be files "
          "(got '" +
          left_ + "' and '" + right_ + "')");
    if (!lp_.numbered()) count_ = 1;
    for (const auto& [side, p] : {std::pair{"left", &lp_}, std::pair{"right", &rp_}})
      if (!std::filesystem::is_regular_file(p->name(first_)))
        throw std::runtime_error(
            std::string(side) + " image '" + p->name(first_) + "' does not exist" +
            (lp_.numbered() ? " (first_index " + std::to_string(first_) + ")" : ""));
    builder_ = std::make_unique<StereoPairBuilder>(rig_);
    period_ns_ = static_cast<int64_t>(1e9 / fps_);
    t0_ns_ = now_ns();
  }

  void process(Context& ctx) override {
    if (ctx.stopping()) return ctx.finish();
    if (count_ > 0 && index_ >= count_) {
      if (!loop_) return ctx.finish();
      index_ = 0;
    }
    const std::string ln = lp_.name(first_ + index_), rn = rp_.name(first_ + index_);
    if (count_ == 0 && !(std::filesystem::exists(ln) && std::filesystem::exists(rn))) {
      if (!loop_ || index_ == 0) return ctx.finish();
      index_ = 0;
      return;  // the next call reads the first pair again
    }
    if (realtime_ && !ctx.deterministic()) ctx.sleep_until(t0_ns_ + sent_ * period_ns_);
    cv::Mat l = cv::imread(ln, cv::IMREAD_COLOR), r = cv::imread(rn, cv::IMREAD_COLOR);
    if (l.empty() || r.empty())
      throw std::runtime_error("cannot read " + std::string(l.empty() ? "left" : "right") +
                               " image '" + (l.empty() ? ln : rn) + "' (missing or not an image)");
    StereoPair pair = builder_->make(l, r, ln);
    ctx.set_stamp(sent_ * period_ns_);
    ++index_;
    ++sent_;
    send_pair(ctx, out_, left_out_, std::move(pair));
  }

 private:
  Output<StereoPair> out_;
  Output<Image> left_out_;
  std::string left_, right_;
  FramePattern lp_, rp_;
  RigParams rig_;
  std::unique_ptr<StereoPairBuilder> builder_;
  int64_t first_ = 0, count_ = 0, index_ = 0, sent_ = 0, period_ns_ = 0, t0_ns_ = 0;
  double fps_ = 30;
  bool realtime_ = false, loop_ = false;
};

}  // namespace tether::stereo

TETHER_PLUGIN(tether::stereo::StereoImageSource, "stereo_image_source")
