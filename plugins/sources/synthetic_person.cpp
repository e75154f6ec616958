// Generated frames of a person (skin-coloured face above a uniformly coloured shirt) walking
// in front of a cluttered wall, with the true box: a source that needs no camera and no data.
#include <opencv2/imgproc.hpp>
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <cmath>

namespace {

class SyntheticPerson : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("Generated frames of a walking person with ground truth (no camera needed).");
    image_ = s.output<tether::Image>("image", "BGR frame");
    truth_ = s.output<tether::GroundTruth>("truth", "true person box, face centre and face "
                                                    "area of each frame (same stamp)");
    s.param("width", &w_, 320, "frame width").range(64, 4096);
    s.param("height", &h_, 240, "frame height").range(48, 4096);
    s.param("frames", &frames_, 300, "frames before the end of stream (0: endless)").min(0);
    s.param("fps", &fps_, 15.0, "frame rate (stamps; pacing in real-time runs)").range(0.1, 1000);
    s.param("realtime", &realtime_, true,
            "pace to fps in real-time runs (false: as fast as possible)");
    s.param("shirt_bgr", &shirt_bgr_, {200, 60, 30}, "shirt colour, B G R")
        .range(0, 255)
        .size(3);
    s.param("noise", &noise_, 2.0, "pixel noise standard deviation").range(0, 64);
    s.param("seed", &seed_, 1, "random seed of the background and noise");
  }

  void start(const tether::Params&) override {
    period_ns_ = static_cast<int64_t>(1e9 / fps_);
    shirt_ = cv::Scalar(shirt_bgr_[0], shirt_bgr_[1], shirt_bgr_[2]);
    rng_ = cv::RNG(static_cast<uint64_t>(seed_));
    background_ = make_background();
  }

  void process(tether::Context& ctx) override {
    if (frames_ > 0 && k_ >= frames_) {
      ctx.finish();
      return;
    }
    if (t0_ == 0) t0_ = tether::now_ns();
    int64_t due = t0_ + k_ * period_ns_;
    if (realtime_) ctx.sleep_until(due);
    ctx.set_stamp(ctx.deterministic() || !realtime_ ? k_ * period_ns_ : due);

    // The person sways across the frame and walks nearer and farther (scale 0.8..1.2).
    double t = static_cast<double>(k_) / 30.0;
    double scale = 1.0 + 0.2 * std::sin(t * 0.7);
    double cx = w_ * (0.5 + 0.3 * std::sin(t * 1.3));
    double face_r = 0.045 * h_ * scale;  // face radius (horizontal)
    double face_cy = h_ * 0.32 + 0.03 * h_ * std::sin(t * 2.1);
    cv::Rect2d shirt(cx - 2.4 * face_r, face_cy + 1.25 * face_r, 4.8 * face_r, 5.5 * face_r);

    tether::Image img;
    img.pixels = background_.clone();
    cv::rectangle(img.pixels, shirt, shirt_, cv::FILLED, cv::LINE_AA);
    cv::ellipse(img.pixels, cv::Point2d(cx, face_cy), cv::Size2d(face_r, face_r * 1.3), 0, 0, 360,
                cv::Scalar(105, 140, 205), cv::FILLED, cv::LINE_AA);
    cv::ellipse(img.pixels, cv::Point2d(cx, face_cy - face_r * 0.9), cv::Size2d(face_r * 1.05, face_r * 0.55),
                0, 180, 360, cv::Scalar(30, 35, 45), cv::FILLED, cv::LINE_AA);  // hair
    if (noise_ > 0) {
      cv::Mat n(img.pixels.size(), CV_16SC3);
      rng_.fill(n, cv::RNG::NORMAL, 0, noise_);
      cv::Mat f;
      img.pixels.convertTo(f, CV_16SC3);
      f += n;
      f.convertTo(img.pixels, CV_8UC3);
    }
    img.camera.width = w_;
    img.camera.height = h_;
    img.camera.fx = img.camera.fy = 0.9 * w_;
    img.camera.cx = w_ / 2.0;
    img.camera.cy = h_ / 2.0;
    img.camera.frame_id = "synthetic";

    tether::GroundTruth truth;
    truth.present = true;
    truth.center = {cx, face_cy};
    truth.area = CV_PI * face_r * face_r * 1.3;
    cv::Rect2d face(cx - face_r, face_cy - 1.3 * face_r, 2 * face_r, 2.6 * face_r);
    truth.box = face | shirt;
    truth.frame = static_cast<int>(k_ + 1);
    ctx.send(image_, std::move(img));
    ctx.send(truth_, truth);
    ++k_;
  }

 private:
  cv::Mat make_background() {
    cv::Mat bg(h_, w_, CV_8UC3);
    for (int y = 0; y < h_; ++y)  // a lit wall: a vertical gradient
      bg.row(y).setTo(cv::Scalar(150 + 40.0 * y / h_, 155 + 30.0 * y / h_, 160 + 20.0 * y / h_));
    for (int i = 0; i < 14; ++i) {  // posters, doors and furniture of many colours
      cv::Rect r(rng_.uniform(0, w_), rng_.uniform(0, h_), rng_.uniform(w_ / 20, w_ / 5),
                 rng_.uniform(h_ / 20, h_ / 4));
      cv::rectangle(bg, r, cv::Scalar(rng_.uniform(0, 255), rng_.uniform(0, 255), rng_.uniform(0, 255)),
                    cv::FILLED);
    }
    cv::rectangle(bg, cv::Rect(0, h_ * 4 / 5, w_, h_ - h_ * 4 / 5), cv::Scalar(70, 80, 90), cv::FILLED);  // floor
    return bg;
  }

  tether::Output<tether::Image> image_;
  tether::Output<tether::GroundTruth> truth_;
  int w_ = 320, h_ = 240;
  int64_t frames_ = 0, seed_ = 1, period_ns_ = 0, k_ = 0, t0_ = 0;
  double fps_ = 15;
  bool realtime_ = true;
  std::vector<double> shirt_bgr_;
  cv::Scalar shirt_;
  double noise_ = 0;
  cv::RNG rng_;
  cv::Mat background_;
};

}  // namespace

TETHER_PLUGIN(SyntheticPerson, "synthetic_person")
