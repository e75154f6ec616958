// The control laws of the colour paper's follower: the PD camera controller (eq. 9), PI loops
// for the base, and speed/acceleration limits. Pure math, shared with `tether fit gains`.
#pragma once

#include <limits>
#include <string>

namespace tether::control {

/// Speed and acceleration limits applied to a commanded velocity.
struct SlewLimits {
  double max_speed = 1e9;  ///< |u| <= max_speed
  double min_speed = -1e9; ///< u >= min_speed (e.g. 0: never reverse)
  double max_accel = 1e9;  ///< |du/dt| <= max_accel
};

/// Clamps a command to its speed range and its change per period to max_accel * T.
class SlewLimiter {
 public:
  explicit SlewLimiter(SlewLimits limits = {}) : limits_(limits) {}
  /// The limited command for this period; T in seconds.
  double apply(double u, double T);
  double last() const { return last_; }
  void reset(double value = 0) { last_ = value; }
  const SlewLimits& limits() const { return limits_; }
  /// New limits from the next apply() on; the last command is kept (no jump).
  void set_limits(const SlewLimits& limits) { limits_ = limits; }

 private:
  SlewLimits limits_;
  double last_ = 0;
};

/// y_t = Kp x_t + Kd (x_t - x_{t-1}) / T (paper eq. 9); x is the error signal.
class PdController {
 public:
  PdController(double kp = 0, double kd = 0) : kp_(kp), kd_(kd) {}
  /// First call after reset(): no derivative term (no kick from an unknown x_{t-1}).
  double update(double x, double T);
  void reset() { primed_ = false; }
  double kp() const { return kp_; }
  double kd() const { return kd_; }
  /// New gains from the next update() on; the previous error is kept for the derivative.
  void set_gains(double kp, double kd) { kp_ = kp, kd_ = kd; }

 private:
  double kp_, kd_;
  double previous_ = 0;
  bool primed_ = false;
};

/// y = Kp e + Ki * integral(e dt), integral clamped so that |Ki * integral| <= integral_limit
/// (anti-windup).
class PiController {
 public:
  PiController(double kp = 0, double ki = 0, double integral_limit = 1e9)
      : kp_(kp), ki_(ki), limit_(integral_limit) {}
  double update(double e, double T);
  void reset() { integral_ = 0; }
  double integral() const { return integral_; }
  /// New gains and bound from the next update() on; the error integral is kept (and bounded
  /// anew by that update).
  void set_gains(double kp, double ki, double integral_limit) {
    kp_ = kp, ki_ = ki, limit_ = integral_limit;
  }
  /// Conditional integration (a second anti-windup): while Kp e + Ki integral lies outside
  /// [lo, hi] and e pushes it further out, the integral is held; update() returns the output
  /// clamped to [lo, hi]. Unbounded by default.
  void set_output_limits(double lo, double hi) { lo_ = lo, hi_ = hi; }

 private:
  double kp_, ki_, limit_;
  double lo_ = -std::numeric_limits<double>::infinity();
  double hi_ = std::numeric_limits<double>::infinity();
  double integral_ = 0;
};

/// The gains YAML written by `tether fit gains`:
/// `pan: {kp, kd}`, `tilt: {kp, kd}`, `rotation: {kp, ki}`, `speed: {kp, ki}`; the stereo
/// follower's PI loops (pi_follow) add `distance: {kp, ki}` and `column: {kp, ki}`.
struct GainsFile {
  struct Pd { double kp = 0, kd = 0; bool present = false; };
  struct Pi { double kp = 0, ki = 0; bool present = false; };
  Pd pan, tilt;
  Pi rotation, speed;
  Pi distance;  ///< (m/s)/m on depth - D
  Pi column;    ///< (rad/s)/px on Xmid - x

  /// Throws std::runtime_error naming file, line and key for a missing file or bad value.
  static GainsFile load_yaml(const std::string& path);
  void save_yaml(const std::string& path) const;
};

}  // namespace tether::control
