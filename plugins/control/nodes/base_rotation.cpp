// base_rotation: turns the base so that the camera's pan angle goes to zero (the paper: the
// rotation controller minimises the angle between the camera and robot axes). PI on the pan.
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <cmath>
#include <optional>

#include "control_laws.hpp"
#include "control_params.hpp"

namespace tether::control {

class BaseRotation : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("PI rotation controller: base turn rate that cancels the camera pan angle.");
    pan_ = s.input<PanTiltCommand>("pan", "camera head angles; `pan` (rad, > 0 left) is used");
    command_ = s.output<VelocityCommand>("command", "angular rate (rad/s, > 0 left); linear 0");
    // Gains and limits are tuned while watching: a change applies from the next command.
    auto retune = [this] { apply(); };
    s.param("kp", &kp_, 0.8, "proportional gain, (rad/s)/rad").on_change(retune);
    s.param("ki", &ki_, 0.1, "integral gain, (rad/s)/(rad*s)").on_change(retune);
    s.param("gains_file", &gains_file_, "", "gains YAML: its 'rotation' section overrides "
                                            "kp/ki (a later run-time change applies on top)");
    s.param("max_angular", &max_angular_, 0.8, "turn-rate limit, rad/s").min(0)
        .on_change(retune);
    s.param("max_angular_accel", &max_accel_, 1.5, "turn acceleration limit, rad/s^2").min(0)
        .on_change(retune);
    s.param("deadband_deg", &deadband_deg_, 1.0, "pan angles smaller than this give no turn")
        .range(0, 45)
        .dynamic();
    s.param("default_period", &default_T_, 1.0 / 30,
            "period used when stamps do not advance, s")
        .range(1e-6, 10);
    if (const std::string f = s.config<std::string>("gains_file", ""); !f.empty())
      file_gains_ = pi_gains(f, &GainsFile::rotation, "rotation", "base_rotation");
  }

  void start(const Params&) override {
    if (!gains_file_.empty()) {
      const GainsFile::Pi g = file_gains_ ? *file_gains_
                                          : pi_gains(gains_file_, &GainsFile::rotation,
                                                     "rotation", "base_rotation");
      kp_ = g.kp, ki_ = g.ki;
    }
    apply();
  }

  void process(Context& ctx) override {
    const double T = clock_.period(ctx.stamp_ns(), default_T_);
    double e = ctx.get(pan_)->pan;  // turning left by pan brings the camera axis to zero
    if (std::abs(e) < deadband_deg_ * M_PI / 180) e = 0;
    VelocityCommand c;
    c.angular = limiter_.apply(pi_.update(e, T), T);
    ctx.send(command_, c);
  }

 private:
  void apply() {
    pi_.set_gains(kp_, ki_, max_angular_);
    limiter_.set_limits({max_angular_, -max_angular_, max_accel_});
  }

  Input<PanTiltCommand> pan_;
  Output<VelocityCommand> command_;
  PiController pi_;
  SlewLimiter limiter_;
  double kp_ = 0, ki_ = 0, max_angular_ = 0, max_accel_ = 0;
  std::string gains_file_;
  std::optional<GainsFile::Pi> file_gains_;  ///< read (and checked) when declared
  double deadband_deg_ = 1, default_T_ = 1.0 / 30;
  StampClock clock_;
};

}  // namespace tether::control

TETHER_PLUGIN(tether::control::BaseRotation, "base_rotation")
