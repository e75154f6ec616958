// pi_follow: the stereo follower's PI following (paper eq. 2-3): forward speed from the
// target's depth error d - D, turn rate from its image column error, with REP 103 signs (a
// target right of Xmid turns the robot right, angular < 0).
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include "control_params.hpp"
#include "follow_params.hpp"
#include "pi_follow_law.hpp"

namespace tether::control {

class PiFollow : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("PI following on depth and image column (stereo follower, eq. 2-3).");
    target_ = s.input<Target>("target",
                              "tracked target: center.x (px), depth_m (m, 0 or NaN: "
                              "unknown), present");
    command_ = s.output<VelocityCommand>(
        "command",
        "base speed (m/s) and turn rate (rad/s, > 0 left); ramps to 0 while the "
        "target is absent");
    params_.declare(s, "pi_follow", [this] { law_.configure(params_.c); });
    camera_.declare(s);
    s.param("default_period", &default_T_, 1.0 / 30, "period used when stamps do not advance, s")
        .range(1e-6, 10);
  }

  void start(const Params&) override {
    params_.apply_file("pi_follow");
    params_.c.validate("pi_follow");
    law_.configure(params_.c);
  }

  void process(Context& ctx) override {
    auto t = ctx.get(target_);
    const double T = clock_.period(ctx.stamp_ns(), default_T_);
    const CameraModel cam = camera_.model(ctx);
    ctx.send(command_, t->present ? law_.follow(t->depth_m, t->center.x, cam.cx, T) : law_.stop(T));
  }

  const PiFollowLaw& law() const { return law_; }

 private:
  Input<Target> target_;
  Output<VelocityCommand> command_;
  FollowParams params_;
  CameraParams camera_;
  PiFollowLaw law_;
  double default_T_ = 1.0 / 30;
  StampClock clock_;
};

}  // namespace tether::control

TETHER_PLUGIN(tether::control::PiFollow, "pi_follow")
