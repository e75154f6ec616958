// follow_supervisor: the whole stereo follower behaviour in one node (paper Sec. IV): PI
// following while the target is seen (the law of pi_follow), replication of the target's
// stored path once it has been unseen for lost_timeout, a turn on the spot at the path's
// end, and a stop when that finds nothing. Its state and path are outputs for recording.
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <memory>

#include "control_params.hpp"
#include "follow_params.hpp"
#include "follow_supervisor.hpp"

namespace tether::control {

class FollowSupervisorNode : public Node {
 public:
  void declare(Spec& s) override {
    s.doc(
        "Stereo follower: PI following, path replication when the target is lost, search, "
        "stop.");
    target_ = s.input<Target>("target", "tracked target, one per frame, present or not");
    odometry_ = s.input<OdometryPose>("odometry",
                                      "base pose in the odometry frame (driver or "
                                      "odometry_integrator)")
                    .latest();
    command_ = s.output<VelocityCommand>("command",
                                         "base speed (m/s), turn rate (rad/s, > 0 "
                                         "left)");
    state_ = s.output<FollowerState>("state",
                                     "mode (following, replicating, searching, "
                                     "stopped) and the last target position");
    path_ = s.output<Path2D>("path",
                             "stored target positions (odom frame); while "
                             "replicating, the path being driven");
    params_.declare(s, "follow_supervisor", [this] {
      if (sup_) sup_->configure_follow(params_.c);
    });
    camera_.declare(s);
    s.param("lost_timeout", &sup_cfg_.lost_timeout_s, 0.5,
            "target unseen this long: replicate its path, s (paper: 0.5)")
        .range(1e-3, 60);
    s.param("history", &history_, 100, "target positions kept (paper: p = 100)").range(1, 100000);
    s.param("min_spacing", &sup_cfg_.min_spacing_m, 0.05,
            "a target position closer than this to the last one stored is not stored, m")
        .range(0, 10);
    s.param("search_angle_deg", &search_angle_deg_, 360.0,
            "turn this far on the spot at the path's end before stopping")
        .range(1, 3600);
    s.param("search_rate", &sup_cfg_.search_rate, 0.6, "turn rate while searching, rad/s")
        .range(1e-3, 10);
    s.param("search_timeout", &sup_cfg_.search_timeout_s, 20.0, "stop after searching this long, s")
        .range(1e-3, 3600);
    s.param("restart_on_sight", &sup_cfg_.restart_on_sight, false,
            "once stopped, a sighting of the target starts following again");
    s.param("path_speed", &pursuit_.speed, 0.5, "cruise speed along the path, m/s").range(1e-3, 10);
    s.param("lookahead", &pursuit_.lookahead, 0.4, "pure-pursuit look-ahead along the path, m")
        .range(1e-3, 10);
    s.param("arrive_radius", &pursuit_.arrive_radius, 0.1,
            "within this of the path's end: arrived, m")
        .range(1e-3, 10);
    s.param("slow_radius", &pursuit_.slow_radius, 0.6,
            "the path speed falls off linearly inside this of its end, m")
        .range(1e-3, 100);
    s.param("default_period", &default_T_, 1.0 / 30, "period used when stamps do not advance, s")
        .range(1e-6, 10);
  }

  void start(const Params&) override {
    params_.apply_file("follow_supervisor");
    params_.c.validate("follow_supervisor");
    sup_cfg_.history = static_cast<std::size_t>(history_);
    sup_cfg_.search_angle = search_angle_deg_ * M_PI / 180;
    sup_cfg_.validate("follow_supervisor");
    pursuit_.validate("follow_supervisor");
    sup_ = std::make_unique<FollowSupervisor>(sup_cfg_, params_.c, pursuit_);
  }

  void process(Context& ctx) override {
    auto t = ctx.get(target_);
    auto pose = ctx.get(odometry_);
    const double T = clock_.period(ctx.stamp_ns(), default_T_);
    FollowSupervisor::Observation o{t->present, t->depth_m, t->center.x};
    VelocityCommand c;
    try {
      c = sup_->step(ctx.stamp_ns() * 1e-9, o, pose.get(), camera_.model(ctx), T);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("follow_supervisor: ") + e.what());
    }
    ctx.send(command_, c);
    ctx.send(state_, sup_->state());
    ctx.send(path_, sup_->path());
  }

  const FollowSupervisor& supervisor() const { return *sup_; }

 private:
  Input<Target> target_;
  Input<OdometryPose> odometry_;
  Output<VelocityCommand> command_;
  Output<FollowerState> state_;
  Output<Path2D> path_;
  FollowParams params_;
  CameraParams camera_;
  SupervisorConfig sup_cfg_;
  PurePursuitConfig pursuit_;
  int history_ = 100;
  double search_angle_deg_ = 360, default_T_ = 1.0 / 30;
  std::unique_ptr<FollowSupervisor> sup_;
  StampClock clock_;
};

}  // namespace tether::control

TETHER_PLUGIN(tether::control::FollowSupervisorNode, "follow_supervisor")
