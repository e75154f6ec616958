// odometry_integrator: dead reckoning for a base or simulator that gives no pose: integrates
// each VelocityCommand over the time to the next (zero-order hold) along the unicycle's arc.
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

#include "odometry.hpp"

namespace tether::control {

class OdometryIntegrator : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("Integrates base velocities into an OdometryPose (x, y, theta).");
    velocity_ = s.input<VelocityCommand>("velocity", "base speed (m/s) and turn rate (rad/s)");
    odometry_ = s.output<OdometryPose>(
        "odometry",
        "pose at this stamp (the previous velocity held since the previous one); "
        "linear/angular: the velocity now");
    s.param("initial_pose", &initial_, {0.0, 0.0, 0.0}, "[x (m), y (m), theta (rad)] at start")
        .size(3);
  }

  void start(const Params&) override { pose_ = {initial_[0], initial_[1], initial_[2], 0, 0}; }

  void process(Context& ctx) override {
    const auto v = ctx.get(velocity_);
    if (!std::isfinite(v->linear) || !std::isfinite(v->angular))
      throw std::invalid_argument("odometry_integrator: velocity is not finite (linear " +
                                  std::to_string(v->linear) + ", angular " +
                                  std::to_string(v->angular) + ")");
    const int64_t now = ctx.stamp_ns();
    if (primed_ && now > last_ns_)
      pose_ = integrate_unicycle(pose_, pose_.linear, pose_.angular, (now - last_ns_) * 1e-9);
    last_ns_ = now;
    primed_ = true;
    pose_.linear = v->linear;
    pose_.angular = v->angular;
    ctx.send(odometry_, pose_);
  }

 private:
  Input<VelocityCommand> velocity_;
  Output<OdometryPose> odometry_;
  std::vector<double> initial_;
  OdometryPose pose_;
  int64_t last_ns_ = 0;
  bool primed_ = false;
};

}  // namespace tether::control

TETHER_PLUGIN(tether::control::OdometryIntegrator, "odometry_integrator")
