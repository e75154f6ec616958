// Drops frames that are too dark to track in: forwards an image only when its mean grey
// level is at least `min_level`, which may be turned while the graph runs. Each frame's
// level goes out on `level`, a message type of this package (brightness_level.hpp).
#include <opencv2/core.hpp>
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include "brightness_level.hpp"

class ImageBrightness : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("Forwards images whose mean level is at least min_level.");
    in_ = s.input<tether::Image>("image", "camera frame");
    out_ = s.output<tether::Image>("image", "the frames bright enough");
    level_ = s.output<acme::BrightnessLevel>("level", "each frame's mean level");
    s.param("min_level", &min_level_, 40.0, "darkest mean level kept (0-255)")
        .range(0, 255)
        .dynamic();
  }
  void process(tether::Context& ctx) override {
    auto img = ctx.get(in_);
    cv::Scalar m = cv::mean(img->pixels);
    const double level = (m[0] + m[1] + m[2]) / 3;
    const bool kept = level >= min_level_;
    if (kept) ctx.forward(out_, ctx.packet(in_));
    ctx.send(level_, acme::BrightnessLevel{level, kept});
  }

 private:
  tether::Input<tether::Image> in_;
  tether::Output<tether::Image> out_;
  tether::Output<acme::BrightnessLevel> level_;
  double min_level_;
};

TETHER_PLUGIN(ImageBrightness, "image_brightness")
