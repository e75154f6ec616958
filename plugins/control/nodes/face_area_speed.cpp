// face_area_speed: forward speed that holds the face area at the reference area (the paper:
// the area seen while building the colour model). PI on the relative distance error
// sqrt(A_ref / A) - 1, since distance goes as 1/sqrt(area); or on the relative area error.
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <cmath>

#include "control_laws.hpp"
#include "control_params.hpp"

namespace tether::control {

class FaceAreaSpeed : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("PI linear-velocity controller holding the face area at the reference area.");
    target_ = s.input<Target>("target", "tracked target; `area` is the face area in px");
    command_ = s.output<VelocityCommand>("command", "forward speed (m/s); angular 0");
    s.param("kp", 0.5, "proportional gain, (m/s) per unit error");
    s.param("ki", 0.05, "integral gain, (m/s) per unit error and second");
    s.param("gains_file", "", "gains YAML: its 'speed' section overrides kp/ki");
    s.param("ref_area", 0.0, "face area to hold, px; 0: the first area seen").min(0);
    s.param("error", "relative_distance",
            "relative_distance: sqrt(ref/area) - 1; relative_area: (ref - area) / ref")
        .choices({"relative_distance", "relative_area"});
    s.param("max_linear", 0.25, "forward speed limit, m/s (the paper: 0.25)").min(0);
    s.param("max_reverse", 0.0, "backward speed limit, m/s (0: never reverse)").min(0);
    s.param("max_linear_accel", 0.5, "acceleration limit, m/s^2").min(0);
    s.param("deadband", 0.05, "errors smaller than this give no motion").range(0, 1);
    s.param("default_period", 1.0 / 30, "period used when stamps do not advance, s")
        .range(1e-6, 10);
  }

  void start(const Params& p) override {
    const GainsFile::Pi gains = pi_gains(p, &GainsFile::speed, "speed", "face_area_speed");
    const double vmax = p.get<double>("max_linear");
    pi_ = PiController(gains.kp, gains.ki, vmax);
    limiter_ = SlewLimiter({vmax, -p.get<double>("max_reverse"), p.get<double>("max_linear_accel")});
    ref_ = p.get<double>("ref_area");
    distance_error_ = p.get<std::string>("error") == "relative_distance";
    deadband_ = p.get<double>("deadband");
    default_T_ = p.get<double>("default_period");
    clock_ = {};
  }

  void process(Context& ctx) override {
    auto t = ctx.get(target_);
    const double T = clock_.period(ctx.stamp_ns(), default_T_);
    double u = 0;
    if (t->present && t->area > 0) {
      if (ref_ <= 0) ref_ = t->area;
      double e = distance_error_ ? std::sqrt(ref_ / t->area) - 1 : (ref_ - t->area) / ref_;
      if (std::abs(e) < deadband_) e = 0;
      u = pi_.update(e, T);
    } else {
      pi_.reset();  // lost: stop (within the deceleration limit), no stale integral
    }
    VelocityCommand c;
    c.linear = limiter_.apply(u, T);
    ctx.send(command_, c);
  }

  double reference_area() const { return ref_; }

 private:
  Input<Target> target_;
  Output<VelocityCommand> command_;
  PiController pi_;
  SlewLimiter limiter_;
  double ref_ = 0, deadband_ = 0, default_T_ = 1.0 / 30;
  bool distance_error_ = true;
  StampClock clock_;
};

}  // namespace tether::control

TETHER_PLUGIN(tether::control::FaceAreaSpeed, "face_area_speed")
