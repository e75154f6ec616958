// face_area_speed: forward speed that holds the face area at the reference area (the paper:
// the area seen while building the colour model). PI on the relative distance error
// sqrt(A_ref / A) - 1, since distance goes as 1/sqrt(area); or on the relative area error.
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <cmath>
#include <optional>

#include "control_laws.hpp"
#include "control_params.hpp"

namespace tether::control {

class FaceAreaSpeed : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("PI linear-velocity controller holding the face area at the reference area.");
    target_ = s.input<Target>("target", "tracked target; `area` is the face area in px");
    command_ = s.output<VelocityCommand>("command", "forward speed (m/s); angular 0");
    // Gains and limits are tuned while watching: a change applies from the next command.
    auto retune = [this] { apply(); };
    s.param("kp", &kp_, 0.5, "proportional gain, (m/s) per unit error").on_change(retune);
    s.param("ki", &ki_, 0.05, "integral gain, (m/s) per unit error and second")
        .on_change(retune);
    s.param("kd", &kd_, 0.0,
            "derivative gain on the error, (m/s) per unit error per second: with kd about the "
            "following distance in m, it adds the person's speed relative to the robot")
        .min(0)
        .dynamic();
    s.param("kd_filter", &kd_filter_, 0.2, "time constant of the derivative's low-pass, s")
        .range(0, 10)
        .dynamic();
    s.param("gains_file", &gains_file_, "", "gains YAML: its 'speed' section overrides kp/ki "
                                            "(a later run-time change applies on top)");
    s.param("ref_area", &ref_, 0.0, "face area to hold, px; 0: the first area seen").min(0);
    s.param("error", &error_, "relative_distance",
            "relative_distance: sqrt(ref/area) - 1; relative_area: (ref - area) / ref")
        .choices({"relative_distance", "relative_area"});
    s.param("max_linear", &max_linear_, 0.25, "forward speed limit, m/s (the paper: 0.25)")
        .min(0)
        .on_change(retune);
    s.param("max_reverse", &max_reverse_, 0.0, "backward speed limit, m/s (0: never reverse)")
        .min(0)
        .on_change(retune);
    s.param("max_linear_accel", &max_accel_, 0.5, "acceleration limit, m/s^2")
        .min(0)
        .on_change(retune);
    s.param("deadband", &deadband_, 0.05, "errors smaller than this give no motion")
        .range(0, 1)
        .dynamic();
    s.param("default_period", &default_T_, 1.0 / 30,
            "period used when stamps do not advance, s")
        .range(1e-6, 10);
    if (const std::string f = s.config<std::string>("gains_file", ""); !f.empty())
      file_gains_ = pi_gains(f, &GainsFile::speed, "speed", "face_area_speed");
  }

  void start(const Params&) override {
    if (!gains_file_.empty()) {
      const GainsFile::Pi g = file_gains_ ? *file_gains_
                                          : pi_gains(gains_file_, &GainsFile::speed, "speed",
                                                     "face_area_speed");
      kp_ = g.kp, ki_ = g.ki;
    }
    apply();
    distance_error_ = error_ == "relative_distance";
  }

  void process(Context& ctx) override {
    auto t = ctx.get(target_);
    const double T = clock_.period(ctx.stamp_ns(), default_T_);
    double u = 0;
    if (t->present && t->area > 0) {
      if (ref_ <= 0) ref_ = t->area;
      double e = distance_error_ ? std::sqrt(ref_ / t->area) - 1 : (ref_ - t->area) / ref_;
      // The derivative, low-passed (the area is noisy), before the deadband cuts small errors.
      if (has_prev_) {
        const double de = (e - prev_e_) / T;
        derivative_ += (de - derivative_) * (T / (T + kd_filter_));
      }
      prev_e_ = e, has_prev_ = true;
      if (std::abs(e) < deadband_) e = 0;
      u = pi_.update(e, T) + kd_ * derivative_;
    } else {
      pi_.reset();  // lost: stop (within the deceleration limit), no stale integral
      has_prev_ = false, derivative_ = 0;
    }
    VelocityCommand c;
    c.linear = limiter_.apply(u, T);
    ctx.send(command_, c);
  }

  double reference_area() const { return ref_; }

 private:
  void apply() {
    pi_.set_gains(kp_, ki_, max_linear_);
    limiter_.set_limits({max_linear_, -max_reverse_, max_accel_});
  }

  Input<Target> target_;
  Output<VelocityCommand> command_;
  PiController pi_;
  SlewLimiter limiter_;
  double kp_ = 0, ki_ = 0, max_linear_ = 0, max_reverse_ = 0, max_accel_ = 0;
  std::string gains_file_, error_;
  std::optional<GainsFile::Pi> file_gains_;  ///< read (and checked) when declared
  double ref_ = 0, deadband_ = 0, default_T_ = 1.0 / 30;
  double kd_ = 0, kd_filter_ = 0.2, prev_e_ = 0, derivative_ = 0;
  bool has_prev_ = false;
  bool distance_error_ = true;
  StampClock clock_;
};

}  // namespace tether::control

TETHER_PLUGIN(tether::control::FaceAreaSpeed, "face_area_speed")
