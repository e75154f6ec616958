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
    s.param("kp_pan", 1.5, "pan proportional gain, (rad/s)/rad");
    s.param("kd_pan", 0.05, "pan derivative gain, (rad/s)/(rad/s)");
    s.param("kp_tilt", 1.5, "tilt proportional gain");
    s.param("kd_tilt", 0.05, "tilt derivative gain");
    s.param("gains_file", "", "gains YAML (pan/tilt sections) overriding the kp/kd params");
    s.param("ref_x", 0.5, "reference column, fraction of the width from the left (paper: 1/2)")
        .range(0, 1);
    s.param("ref_height", 0.8, "reference row, fraction of the height from the bottom "
                               "(paper: 4/5)").range(0, 1);
    s.param("hfov_deg", 48.8, "horizontal field of view (Sony EVI-D31 wide: 48.8)")
        .range(1, 179);
    s.param("vfov_deg", 37.6, "vertical field of view").range(1, 179);
    s.param("image_width", 640, "image width when no image is connected, px").range(1, 100000);
    s.param("image_height", 480, "image height when no image is connected, px")
        .range(1, 100000);
    s.param("deadband_deg", 0.0, "errors smaller than this give no motion").range(0, 45);
    s.param("max_pan_rate", 1.4, "rad/s (EVI-D31: 80 deg/s)").min(0);
    s.param("max_tilt_rate", 0.9, "rad/s").min(0);
    s.param("max_pan_accel", 6.0, "rad/s^2").min(0);
    s.param("max_tilt_accel", 6.0, "rad/s^2").min(0);
    s.param("pan_limits", std::vector<double>{-1.745, 1.745}, "[min, max] pan angle, rad");
    s.param("tilt_limits", std::vector<double>{-0.436, 0.436}, "[min, max] tilt angle, rad");
    s.param("mode", "rate", "rate: the driver follows pan_rate/tilt_rate; position: the "
                            "integrated angles").choices({"rate", "position"});
    s.param("default_period", 1.0 / 30, "period used when stamps do not advance, s")
        .range(1e-6, 10);
  }

  void start(const Params& p) override {
    double kp_pan = p.get<double>("kp_pan"), kd_pan = p.get<double>("kd_pan");
    double kp_tilt = p.get<double>("kp_tilt"), kd_tilt = p.get<double>("kd_tilt");
    const std::string file = p.get<std::string>("gains_file");
    if (!file.empty()) {
      const GainsFile g = GainsFile::load_yaml(file);
      if (!g.pan.present || !g.tilt.present)
        throw std::runtime_error(file + ": pan_tilt_pd needs the 'pan' and 'tilt' sections");
      kp_pan = g.pan.kp, kd_pan = g.pan.kd, kp_tilt = g.tilt.kp, kd_tilt = g.tilt.kd;
    }
    pan_pd_ = PdController(kp_pan, kd_pan);
    tilt_pd_ = PdController(kp_tilt, kd_tilt);
    pan_rate_ = SlewLimiter({p.get<double>("max_pan_rate"), -p.get<double>("max_pan_rate"),
                             p.get<double>("max_pan_accel")});
    tilt_rate_ = SlewLimiter({p.get<double>("max_tilt_rate"), -p.get<double>("max_tilt_rate"),
                              p.get<double>("max_tilt_accel")});
    pan_lim_ = interval(p, "pan_limits");
    tilt_lim_ = interval(p, "tilt_limits");
    ref_x_ = p.get<double>("ref_x");
    ref_h_ = p.get<double>("ref_height");
    hfov_ = p.get<double>("hfov_deg") * M_PI / 180;
    vfov_ = p.get<double>("vfov_deg") * M_PI / 180;
    width_ = p.get<int>("image_width");
    height_ = p.get<int>("image_height");
    deadband_ = p.get<double>("deadband_deg") * M_PI / 180;
    position_mode_ = p.get<std::string>("mode") == "position";
    default_T_ = p.get<double>("default_period");
    pan_ = tilt_ = 0;
    clock_ = {};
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
      const double fx = (W / 2.0) / std::tan(hfov_ / 2), fy = (H / 2.0) / std::tan(vfov_ / 2);
      const double u_ref = ref_x_ * W, v_ref = (1 - ref_h_) * H;
      double e_pan = -std::atan((t->center.x - u_ref) / fx);   // right of ref: turn right
      double e_tilt = std::atan((v_ref - t->center.y) / fy);   // above ref: turn up
      if (std::abs(e_pan) < deadband_) e_pan = 0;
      if (std::abs(e_tilt) < deadband_) e_tilt = 0;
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
  Input<Target> target_;
  Input<Image> image_;
  Input<PanTiltCommand> state_;
  Output<PanTiltCommand> command_;
  PdController pan_pd_, tilt_pd_;
  SlewLimiter pan_rate_, tilt_rate_;
  std::array<double, 2> pan_lim_{}, tilt_lim_{};
  double ref_x_ = 0.5, ref_h_ = 0.8, hfov_ = 1, vfov_ = 1, deadband_ = 0, default_T_ = 1.0 / 30;
  int width_ = 640, height_ = 480;
  bool position_mode_ = false;
  double pan_ = 0, tilt_ = 0;
  StampClock clock_;
};

}  // namespace tether::control

TETHER_PLUGIN(tether::control::PanTiltPd, "pan_tilt_pd")
