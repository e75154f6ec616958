// base_rotation: turns the base so that the camera's pan angle goes to zero (the paper: the
// rotation controller minimises the angle between the camera and robot axes). PI on the pan.
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include "control_laws.hpp"
#include "control_params.hpp"

namespace tether::control {

class BaseRotation : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("PI rotation controller: base turn rate that cancels the camera pan angle.");
    pan_ = s.input<PanTiltCommand>("pan", "camera head angles; `pan` (rad, > 0 left) is used");
    command_ = s.output<VelocityCommand>("command", "angular rate (rad/s, > 0 left); linear 0");
    s.param("kp", 0.8, "proportional gain, (rad/s)/rad");
    s.param("ki", 0.1, "integral gain, (rad/s)/(rad*s)");
    s.param("gains_file", "", "gains YAML: its 'rotation' section overrides kp/ki");
    s.param("max_angular", 0.8, "turn-rate limit, rad/s").min(0);
    s.param("max_angular_accel", 1.5, "turn acceleration limit, rad/s^2").min(0);
    s.param("deadband_deg", 1.0, "pan angles smaller than this give no turn").range(0, 45);
    s.param("default_period", 1.0 / 30, "period used when stamps do not advance, s")
        .range(1e-6, 10);
  }

  void start(const Params& p) override {
    const GainsFile::Pi gains = pi_gains(p, &GainsFile::rotation, "rotation", "base_rotation");
    const double wmax = p.get<double>("max_angular");
    pi_ = PiController(gains.kp, gains.ki, wmax);
    limiter_ = SlewLimiter({wmax, -wmax, p.get<double>("max_angular_accel")});
    deadband_ = p.get<double>("deadband_deg") * M_PI / 180;
    default_T_ = p.get<double>("default_period");
    clock_ = {};
  }

  void process(Context& ctx) override {
    const double T = clock_.period(ctx.stamp_ns(), default_T_);
    double e = ctx.get(pan_)->pan;  // turning left by pan brings the camera axis to zero
    if (std::abs(e) < deadband_) e = 0;
    VelocityCommand c;
    c.angular = limiter_.apply(pi_.update(e, T), T);
    ctx.send(command_, c);
  }

 private:
  Input<PanTiltCommand> pan_;
  Output<VelocityCommand> command_;
  PiController pi_;
  SlewLimiter limiter_;
  double deadband_ = 0, default_T_ = 1.0 / 30;
  StampClock clock_;
};

}  // namespace tether::control

TETHER_PLUGIN(tether::control::BaseRotation, "base_rotation")
