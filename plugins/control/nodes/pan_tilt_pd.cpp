// pan_tilt_pd: keeps the face centre at half the image width and at 4/5 of its height (from
// the bottom, so the shirt below stays in view) with the paper's PD law (eq. 9) per axis.
// Angles follow REP 103: pan > 0 turns the camera left, tilt > 0 turns it up.
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <algorithm>
#include <cmath>
#include <optional>

#include "control_laws.hpp"
#include "control_params.hpp"

namespace tether::control {

class PanTiltPd : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("PD pan/tilt controller (colour paper eq. 9): face centre to (ref_x, ref_height).");
    target_ = s.input<Target>("target", "tracked target (face centre in pixels)");
    image_ = s.input<Image>("image", "camera frame: its size overrides image_width/height")
                 .latest().optional();
    state_ = s.input<PanTiltCommand>("state", "measured head angles from the driver; when "
                                              "absent the commanded angles are integrated")
                 .latest().optional();
    command_ = s.output<PanTiltCommand>("command", "pan/tilt rates (rad/s) and angles (rad)");
    // Gains and limits are tuned while watching: a change applies from the next command.
    auto gains = [this] { apply_gains(); };
    auto limits = [this] { apply_limits(); };
    s.param("kp_pan", &kp_pan_, 1.5, "pan proportional gain, (rad/s)/rad").on_change(gains);
    s.param("kd_pan", &kd_pan_, 0.05, "pan derivative gain, (rad/s)/(rad/s)").on_change(gains);
    s.param("kp_tilt", &kp_tilt_, 1.5, "tilt proportional gain").on_change(gains);
    s.param("kd_tilt", &kd_tilt_, 0.05, "tilt derivative gain").on_change(gains);
    s.param("gains_file", &gains_file_, "",
            "gains YAML (pan/tilt sections) overriding the kp/kd params (a later run-time "
            "change of a gain applies on top of it)");
    s.param("ref_x", &ref_x_, 0.5,
            "reference column, fraction of the width from the left (paper: 1/2)")
        .range(0, 1);
    s.param("ref_height", &ref_h_, 0.8, "reference row, fraction of the height from the bottom "
                                        "(paper: 4/5)").range(0, 1);
    s.param("hfov_deg", &hfov_deg_, 48.8, "horizontal field of view (Sony EVI-D31 wide: 48.8)")
        .range(1, 179);
    s.param("vfov_deg", &vfov_deg_, 37.6, "vertical field of view").range(1, 179);
    s.param("image_width", &width_, 640, "image width when no image is connected, px")
        .range(1, 100000);
    s.param("image_height", &height_, 480, "image height when no image is connected, px")
        .range(1, 100000);
    s.param("deadband_deg", &deadband_deg_, 0.0, "errors smaller than this give no motion")
        .range(0, 45)
        .dynamic();
    s.param("max_pan_rate", &max_pan_rate_, 1.4, "rad/s (EVI-D31: 80 deg/s)").min(0)
        .on_change(limits);
    s.param("max_tilt_rate", &max_tilt_rate_, 0.9, "rad/s").min(0).on_change(limits);
    s.param("max_pan_accel", &max_pan_accel_, 6.0, "rad/s^2").min(0).on_change(limits);
    s.param("max_tilt_accel", &max_tilt_accel_, 6.0, "rad/s^2").min(0).on_change(limits);
    s.param("pan_limits", &pan_limits_, {-1.745, 1.745}, "[min, max] pan angle, rad").size(2);
    s.param("tilt_limits", &tilt_limits_, {-0.436, 0.436}, "[min, max] tilt angle, rad")
        .size(2);
    s.param("mode", &mode_, "rate", "rate: the driver follows pan_rate/tilt_rate; position: "
                                    "the integrated angles").choices({"rate", "position"});
    s.param("default_period", &default_T_, 1.0 / 30,
            "period used when stamps do not advance, s")
        .range(1e-6, 10);

    // A gains file stands for the gains: read and checked with the graph.
    if (const std::string f = s.config<std::string>("gains_file", ""); !f.empty())
      file_gains_ = load_gains(f);
  }

  void start(const Params&) override {
    if (!gains_file_.empty()) {
      // The file's gains are the ones in use, also for a later change of one of them.
      const GainsFile g = file_gains_ ? *file_gains_ : load_gains(gains_file_);
      kp_pan_ = g.pan.kp, kd_pan_ = g.pan.kd, kp_tilt_ = g.tilt.kp, kd_tilt_ = g.tilt.kd;
    }
    apply_gains();
    apply_limits();
    pan_lim_ = interval(pan_limits_, "pan_limits");
    tilt_lim_ = interval(tilt_limits_, "tilt_limits");
    position_mode_ = mode_ == "position";
  }

  void process(Context& ctx) override {
    auto t = ctx.get(target_);
    const double T = clock_.period(ctx.stamp_ns(), default_T_);
    int W = width_, H = height_;
    if (auto img = ctx.get(image_); img && !img->pixels.empty()) W = img->pixels.cols, H = img->pixels.rows;
    if (auto st = ctx.get(state_)) pan_ = st->pan, tilt_ = st->tilt;

    double pan_cmd = 0, tilt_cmd = 0;
    if (t->present) {
      // Pinhole: focal length from the field of view; error angles toward the face.
      const double hfov = hfov_deg_ * M_PI / 180, vfov = vfov_deg_ * M_PI / 180;
      const double deadband = deadband_deg_ * M_PI / 180;
      const double fx = (W / 2.0) / std::tan(hfov / 2), fy = (H / 2.0) / std::tan(vfov / 2);
      const double u_ref = ref_x_ * W, v_ref = (1 - ref_h_) * H;
      double e_pan = -std::atan((t->center.x - u_ref) / fx);   // right of ref: turn right
      double e_tilt = std::atan((v_ref - t->center.y) / fy);   // above ref: turn up
      if (std::abs(e_pan) < deadband) e_pan = 0;
      if (std::abs(e_tilt) < deadband) e_tilt = 0;
      pan_cmd = pan_pd_.update(e_pan, T);
      tilt_cmd = tilt_pd_.update(e_tilt, T);
    } else {
      pan_pd_.reset();  // no derivative across a gap
      tilt_pd_.reset();
    }
    PanTiltCommand c;
    c.pan_rate = pan_rate_.apply(pan_cmd, T);
    c.tilt_rate = tilt_rate_.apply(tilt_cmd, T);
    pan_ = std::clamp(pan_ + c.pan_rate * T, pan_lim_[0], pan_lim_[1]);
    tilt_ = std::clamp(tilt_ + c.tilt_rate * T, tilt_lim_[0], tilt_lim_[1]);
    // At a mechanical limit the rate pushing further is dropped.
    if ((pan_ <= pan_lim_[0] && c.pan_rate < 0) || (pan_ >= pan_lim_[1] && c.pan_rate > 0))
      c.pan_rate = 0, pan_rate_.reset(0);
    if ((tilt_ <= tilt_lim_[0] && c.tilt_rate < 0) || (tilt_ >= tilt_lim_[1] && c.tilt_rate > 0))
      c.tilt_rate = 0, tilt_rate_.reset(0);
    c.pan = pan_;
    c.tilt = tilt_;
    c.rates = !position_mode_;
    ctx.send(command_, c);
  }

 private:
  static GainsFile load_gains(const std::string& file) {
    GainsFile g = GainsFile::load_yaml(file);
    if (!g.pan.present || !g.tilt.present)
      throw std::runtime_error(file + ": pan_tilt_pd needs the 'pan' and 'tilt' sections");
    return g;
  }
  void apply_gains() {
    pan_pd_.set_gains(kp_pan_, kd_pan_);
    tilt_pd_.set_gains(kp_tilt_, kd_tilt_);
  }
  void apply_limits() {
    pan_rate_.set_limits({max_pan_rate_, -max_pan_rate_, max_pan_accel_});
    tilt_rate_.set_limits({max_tilt_rate_, -max_tilt_rate_, max_tilt_accel_});
  }

  Input<Target> target_;
  Input<Image> image_;
  Input<PanTiltCommand> state_;
  Output<PanTiltCommand> command_;
  PdController pan_pd_, tilt_pd_;
  SlewLimiter pan_rate_, tilt_rate_;
  double kp_pan_ = 0, kd_pan_ = 0, kp_tilt_ = 0, kd_tilt_ = 0;
  double max_pan_rate_ = 0, max_tilt_rate_ = 0, max_pan_accel_ = 0, max_tilt_accel_ = 0;
  std::string gains_file_, mode_;
  std::optional<GainsFile> file_gains_;  ///< read (and checked) when declared
  std::vector<double> pan_limits_, tilt_limits_;
  std::array<double, 2> pan_lim_{}, tilt_lim_{};
  double ref_x_ = 0.5, ref_h_ = 0.8, hfov_deg_ = 48.8, vfov_deg_ = 37.6, deadband_deg_ = 0;
  double default_T_ = 1.0 / 30;
  int width_ = 640, height_ = 480;
  bool position_mode_ = false;
  double pan_ = 0, tilt_ = 0;
  StampClock clock_;
};

}  // namespace tether::control

TETHER_PLUGIN(tether::control::PanTiltPd, "pan_tilt_pd")
