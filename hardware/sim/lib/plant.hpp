// The actuator dynamics `tether fit gains` identifies (plugins/fit/lib/plant_model.hpp, same
// names K, tau, delay), with the limits of the real devices:
//   first order plus dead time   tau y' = -y + K u(t - delay)          (base turn rate, speed)
//   integrator plus dead time    y' = w, tau w' = -w + K u(t - delay)  (head pan, tilt angle)
// Commands are held until the next one. The state advances exactly (exponentials) between
// events, in steps of at most `max_step` so that the limits act at a fine time scale; with
// no limit reached the response equals the closed form whatever the step.
#pragma once

#include <deque>
#include <limits>

namespace tether::sim {

struct PlantParams {
  double K = 1, tau = 0.2, delay = 0.1;
};

/// Saturations: 0 or inf means none.
struct PlantLimits {
  double max_rate = 0;   ///< FOPDT: |y| and |u|; IPDT: |w| and |K u|
  double max_accel = 0;  ///< FOPDT: |y'|; IPDT: |w'|
  double lo = -std::numeric_limits<double>::infinity();  ///< IPDT: range of y (end stops)
  double hi = std::numeric_limits<double>::infinity();
};

class Plant {
 public:
  enum class Kind { FirstOrderDeadTime, IntegratorDeadTime };
  Plant(Kind kind, PlantParams p, PlantLimits l, double t0 = 0, double y0 = 0);

  /// Command u given at time t (>= the last one); it acts from t + delay. `angle`: u is a
  /// target angle the device tracks with its own position loop (IPDT only; u fed to the
  /// plant = clamp(position_gain * (target - y), +-max_rate)).
  void command(double t, double u, bool angle = false);
  /// Advances the state to time t.
  void advance(double t, double max_step = 1e-3);

  double time() const { return now_; }
  double y() const { return y_; }
  double w() const { return w_; }  ///< IPDT: rate y'; FOPDT: y' of the last step
  const PlantParams& params() const { return p_; }
  double position_gain = 4.0;      ///< 1/s, the device's own angle loop (absolute commands)

 private:
  struct Pending {
    double at, u;
    bool angle;
  };
  void step(double h);
  double input() const;

  Kind kind_;
  PlantParams p_;
  PlantLimits l_;
  double now_, y_, w_ = 0;
  double held_ = 0;
  bool held_angle_ = false;
  std::deque<Pending> queue_;
};

}  // namespace tether::sim
