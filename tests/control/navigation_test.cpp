// The stereo follower's navigation library (tether_navigation) by hand: the PI following law
// (eq. 2-3) with its anti-windup and limits, unicycle odometry against closed-form motion, the
// target's world position, the target history and pure pursuit on a stored path.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "follow_supervisor.hpp"
#include "odometry.hpp"
#include "pi_follow_law.hpp"
#include "pure_pursuit.hpp"
#include "target_localisation.hpp"

using namespace tether::control;
using tether::OdometryPose;

namespace {

/// Limits and deadbands out of the way: the bare PI law.
PiFollowConfig bare(double kp_d, double ki_d, double kp_x, double ki_x) {
  PiFollowConfig c;
  c.kp_distance = kp_d, c.ki_distance = ki_d, c.kp_column = kp_x, c.ki_column = ki_x;
  c.deadband_m = 0, c.deadband_px = 0;
  c.max_linear = c.max_reverse = c.max_angular = 100;
  c.max_linear_accel = c.max_angular_accel = 1e6;
  return c;
}

}  // namespace

TEST(PiController, ConditionalIntegrationHoldsTheIntegralWhileSaturated) {
  PiController pi(0.5, 1.0);
  pi.set_output_limits(-0.6, 0.6);
  // e = 2: Kp e = 1.0 is past 0.6 already, so integrating would only wind up.
  for (int i = 0; i < 10; ++i) EXPECT_DOUBLE_EQ(pi.update(2.0, 0.1), 0.6);
  EXPECT_DOUBLE_EQ(pi.integral(), 0.0);
  EXPECT_DOUBLE_EQ(pi.update(0.0, 0.1), 0.0);  // no windup to unwind
  // Unsaturated it integrates as before: 0.5*0.4 + 1.0*(0.4*0.1).
  EXPECT_NEAR(pi.update(0.4, 0.1), 0.2 + 0.04, 1e-12);
  // An error that pulls out of saturation still integrates.
  PiController back(0.5, 1.0);
  back.set_output_limits(-0.6, 0.6);
  for (int i = 0; i < 5; ++i) back.update(1.0, 0.1);  // 0.5 + 0.5 = 1.0 -> clamped
  const double held = back.integral();
  back.update(-0.1, 0.1);
  EXPECT_NEAR(back.integral(), held - 0.01, 1e-12);
}

TEST(PiFollowLaw, MatchesEquationsTwoAndThreeByHand) {
  PiFollowLaw law(bare(0.5, 0.1, 0.002, 0.001));
  // d = 2 m, D = 1 m: e = 1; x = 420 px, Xmid = 320: Xmid - x = -100 (right: turn right).
  auto c = law.follow(2.0, 420, 320, 0.1);
  EXPECT_NEAR(c.linear, 0.5 * 1 + 0.1 * (1 * 0.1), 1e-12);
  EXPECT_NEAR(c.angular, 0.002 * -100 + 0.001 * (-100 * 0.1), 1e-12);
  c = law.follow(2.0, 420, 320, 0.1);
  EXPECT_NEAR(c.linear, 0.5 + 0.1 * 0.2, 1e-12);
  EXPECT_NEAR(c.angular, -0.2 + 0.001 * -20, 1e-12);
  // Left of centre turns left; nearer than D backs off only when reversing is allowed.
  PiFollowLaw left(bare(0.5, 0, 0.002, 0));
  c = left.follow(0.6, 220, 320, 0.1);
  EXPECT_NEAR(c.angular, 0.2, 1e-12);
  EXPECT_NEAR(c.linear, -0.2, 1e-12);
}

TEST(PiFollowLaw, UnknownDepthHoldsTheDistanceIntegralAndStopsForwardMotion) {
  PiFollowLaw law(bare(0.5, 0.1, 0.002, 0));
  for (int i = 0; i < 3; ++i) law.follow(2.0, 320, 320, 0.1);
  EXPECT_NEAR(law.distance_loop().integral(), 0.3, 1e-12);
  for (double d : {std::nan(""), 0.0, -1.0}) {
    const auto c = law.follow(d, 420, 320, 0.1);
    EXPECT_DOUBLE_EQ(c.linear, 0);
    EXPECT_NEAR(c.angular, -0.2, 1e-12);  // still turns to the target
  }
  EXPECT_NEAR(law.distance_loop().integral(), 0.3, 1e-12);
  EXPECT_NEAR(law.follow(2.0, 320, 320, 0.1).linear, 0.5 + 0.1 * 0.4, 1e-12);
}

TEST(PiFollowLaw, SpeedAndAccelerationLimitsAndDeadbands) {
  PiFollowConfig cfg = bare(2.0, 0.5, 0.01, 0);
  cfg.max_linear = 0.8, cfg.max_reverse = 0, cfg.max_linear_accel = 0.5;
  cfg.max_angular = 0.3, cfg.max_angular_accel = 1.0;
  cfg.deadband_m = 0.1, cfg.deadband_px = 15;
  PiFollowLaw law(cfg);
  double v = 0, w = 0;
  for (int i = 0; i < 40; ++i) {
    const auto c = law.follow(4.0, 600, 320, 0.1);
    EXPECT_LE(c.linear - v, 0.5 * 0.1 + 1e-12);
    EXPECT_LE(std::abs(c.angular - w), 1.0 * 0.1 + 1e-12);
    v = c.linear, w = c.angular;
  }
  EXPECT_DOUBLE_EQ(v, 0.8);
  EXPECT_DOUBLE_EQ(w, -0.3);
  // Saturated all along: no windup, so at D it stops (within the deceleration limit).
  EXPECT_DOUBLE_EQ(law.distance_loop().integral(), 0);
  for (int i = 0; i < 20; ++i) v = law.follow(1.05, 330, 320, 0.1).linear;  // inside deadbands
  EXPECT_DOUBLE_EQ(v, 0);
  // Never reverse by default; the target lost: ramps to rest.
  EXPECT_DOUBLE_EQ(law.follow(0.2, 320, 320, 0.1).linear, 0);
  law.follow(4.0, 320, 320, 0.1);
  const double before = law.last().linear;
  EXPECT_NEAR(law.stop(0.1).linear, std::max(0.0, before - 0.05), 1e-12);
}

TEST(PiFollowLaw, RefusesNegativeOrNonFiniteLimits) {
  PiFollowConfig c;
  c.max_linear = -1;
  try {
    PiFollowLaw law(c);
    FAIL() << "accepted a negative speed limit";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'max_linear' must be >= 0, got -1"), std::string::npos)
        << e.what();
  }
  c = {};
  c.kp_column = std::nan("");
  EXPECT_THROW(PiFollowLaw{c}, std::invalid_argument);
}

TEST(Odometry, StraightLineIsDistanceAlongTheHeading) {
  const OdometryPose p = integrate_unicycle({1, 2, M_PI / 4, 0, 0}, 1.0, 0.0, 2.0);
  EXPECT_NEAR(p.x, 1 + 2 * std::cos(M_PI / 4), 1e-12);
  EXPECT_NEAR(p.y, 2 + 2 * std::sin(M_PI / 4), 1e-12);
  EXPECT_NEAR(p.theta, M_PI / 4, 1e-12);
  EXPECT_DOUBLE_EQ(p.linear, 1.0);
}

TEST(Odometry, ConstantCurvatureArcIsOnItsCircle) {
  // v = 1, w = 0.5: radius 2, centre (0, 2); a quarter turn ends at (2, 2) facing +y.
  const OdometryPose q = integrate_unicycle({}, 1.0, 0.5, M_PI);
  EXPECT_NEAR(q.x, 2, 1e-12);
  EXPECT_NEAR(q.y, 2, 1e-12);
  EXPECT_NEAR(q.theta, M_PI / 2, 1e-12);
  // Many small steps land on the same point (the arc is exact, not Euler), and every
  // intermediate pose is on the circle.
  OdometryPose p;
  for (int i = 0; i < 1000; ++i) {
    p = integrate_unicycle(p, 1.0, 0.5, M_PI / 1000);
    ASSERT_NEAR(std::hypot(p.x - 0, p.y - 2), 2, 1e-9);
  }
  EXPECT_NEAR(p.x, 2, 1e-9);
  EXPECT_NEAR(p.y, 2, 1e-9);
  // A full right-hand circle (w < 0) comes back to the start, theta wrapped.
  p = {};
  for (int i = 0; i < 400; ++i) p = integrate_unicycle(p, 0.5, -0.25, 2 * M_PI / 0.25 / 400);
  EXPECT_NEAR(p.x, 0, 1e-9);
  EXPECT_NEAR(p.y, 0, 1e-9);
  EXPECT_NEAR(std::abs(p.theta), 0, 1e-9);
  EXPECT_NEAR(wrap_angle(3 * M_PI), M_PI, 1e-12);
  EXPECT_NEAR(wrap_angle(-M_PI), M_PI, 1e-12);
}

TEST(TargetLocalisation, WorldPositionFromDepthColumnAndFocalLength) {
  CameraModel cam;
  cam.fx = 500, cam.cx = 320;
  const OdometryPose robot{1, 2, M_PI / 2, 0, 0};  // facing +y
  // On the axis, 2 m ahead: (1, 4).
  cv::Point2d p = target_in_world(robot, 2.0, 320, cam);
  EXPECT_NEAR(p.x, 1, 1e-12);
  EXPECT_NEAR(p.y, 4, 1e-12);
  // 500 px right of cx: bearing 45 deg right. Depth along the optical axis: robot frame
  // (2, -2), i.e. world (1 + 2, 2 + 2).
  EXPECT_NEAR(bearing(820, cam), M_PI / 4, 1e-12);
  p = target_in_world(robot, 2.0, 820, cam);
  EXPECT_NEAR(p.x, 3, 1e-12);
  EXPECT_NEAR(p.y, 4, 1e-12);
  // Depth as range along the ray: robot frame (2 cos 45, -2 sin 45).
  cam.depth = DepthKind::Range;
  p = target_in_world(robot, 2.0, 820, cam);
  EXPECT_NEAR(p.x, 1 + std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(p.y, 2 + std::sqrt(2.0), 1e-12);
  // A camera 0.2 m ahead of the base origin, robot at the origin facing -x.
  cam.depth = DepthKind::OpticalAxis;
  cam.forward_m = 0.2;
  p = target_in_world({0, 0, M_PI, 0, 0}, 1.0, 320 - 250, cam);  // half fx left: y = +0.5
  EXPECT_NEAR(p.x, -1.2, 1e-12);
  EXPECT_NEAR(p.y, -0.5, 1e-12);
  cam.fx = 0;
  EXPECT_THROW(bearing(320, cam), std::invalid_argument);
}

TEST(TargetHistory, KeepsTheLastPPositionsOldestFirst) {
  TargetHistory h(100, 0.05);
  for (int i = 0; i < 250; ++i) h.add({i * 0.1, 0});
  ASSERT_EQ(h.points().size(), 100u);
  EXPECT_NEAR(h.points().front().x, 15.0, 1e-9);
  EXPECT_NEAR(h.points().back().x, 24.9, 1e-9);
  EXPECT_FALSE(h.add({24.92, 0}));  // closer than min_spacing to the newest
  EXPECT_TRUE(h.add({24.96, 0}));
  EXPECT_THROW(TargetHistory(0), std::invalid_argument);
}

TEST(PurePursuit, DrivesAnLShapedPathToItsEnd) {
  std::vector<cv::Point2d> path;
  for (int i = 0; i <= 30; ++i) path.push_back({i * 0.1, 0});
  for (int i = 1; i <= 20; ++i) path.push_back({3.0, i * 0.1});
  PurePursuit pp;
  OdometryPose pose{-0.3, 0.1, 0, 0, 0};
  pp.set_path(path, pose);
  double max_dev = 0;
  int steps = 0;
  for (; steps < 2000; ++steps) {
    const auto s = pp.step(pose);
    if (s.arrived) break;
    pose = integrate_unicycle(pose, s.linear, s.angular, 0.05);
    // Distance to the L: to the leg along x or to the leg along y, whichever is nearer.
    const double to_x_leg = std::hypot(std::max(0.0, pose.x - 3), pose.y);
    const double to_y_leg = std::hypot(pose.x - 3, std::max(0.0, -pose.y));
    if (pose.x > 0.5) max_dev = std::max(max_dev, std::min(to_x_leg, to_y_leg));
  }
  ASSERT_LT(steps, 2000);
  EXPECT_NEAR(pose.x, 3.0, 0.1);
  EXPECT_NEAR(pose.y, 2.0, 0.1);
  EXPECT_LT(max_dev, 0.3);  // cuts the corner by less than the look-ahead
}

namespace {

/// A supervisor on a 640 px, fx = 320 camera; `step` feeds one 50 ms frame.
struct Supervised {
  explicit Supervised(SupervisorConfig s = {}) : sup(s, PiFollowConfig{}, PurePursuitConfig{}) {
    cam.fx = 320, cam.cx = 320;
  }
  tether::VelocityCommand step(bool present, double depth, double column,
                               const OdometryPose* pose) {
    t += 0.05;
    return sup.step(t, {present, depth, column}, pose, cam, 0.05);
  }
  FollowSupervisor sup;
  CameraModel cam;
  double t = 0;
};

}  // namespace

TEST(FollowSupervisorLogic, SearchesTheWayThePathTurnedAndGivesUpOnTimeout) {
  SupervisorConfig s;
  s.search_timeout_s = 2.0;
  Supervised f(s);
  // The person walks ahead and turns right (to -y): robot fixed at the origin, facing +x.
  const OdometryPose pose;
  for (int i = 0; i < 20; ++i) f.step(true, 1.0 + 0.1 * i, 320, &pose);               // along +x
  for (int i = 1; i <= 10; ++i) f.step(true, 2.9, 320 + 320 * 0.1 * i / 2.9, &pose);  // to -y
  EXPECT_EQ(f.sup.state().mode, tether::FollowMode::Following);
  EXPECT_NEAR(f.sup.state().target_y, -1.0, 1e-9);
  // Lost for 0.55 s (the robot still at the origin): replicating. Then odometry puts the robot
  // at the path's end: arrived, and it searches turning right, as the path turned.
  const OdometryPose end{f.sup.state().target_x, f.sup.state().target_y, 0, 0, 0};
  for (int i = 0; i < 11; ++i) f.step(false, 0, 0, &pose);
  EXPECT_EQ(f.sup.state().mode, tether::FollowMode::Replicating);
  const double w = f.step(false, 0, 0, &end).angular;
  EXPECT_EQ(f.sup.state().mode, tether::FollowMode::Searching);
  EXPECT_LT(w, 0);
  // The odometry heading never changes, so only search_timeout (2 s) ends the search.
  int steps = 0;
  while (f.sup.state().mode == tether::FollowMode::Searching && steps < 100)
    f.step(false, 0, 0, &end), ++steps;
  EXPECT_EQ(f.sup.state().mode, tether::FollowMode::Stopped);
  EXPECT_NEAR(steps * 0.05, 2.0, 0.051);
  // Stopped ends following: a sighting is ignored unless restart_on_sight.
  EXPECT_DOUBLE_EQ(f.step(true, 3.0, 320, &end).linear, 0);
  EXPECT_EQ(f.sup.state().mode, tether::FollowMode::Stopped);
}

TEST(FollowSupervisorLogic, RestartOnSightAndNoOdometry) {
  SupervisorConfig s;
  s.restart_on_sight = true;
  s.search_angle = 0.3;  // rad: a short search
  Supervised f(s);
  // No odometry at all: nothing is stored, and a loss goes straight to searching, whose
  // angle is then the commanded turn integrated.
  for (int i = 0; i < 5; ++i) f.step(true, 2.0, 320, nullptr);
  EXPECT_FALSE(f.sup.state().target_known);
  EXPECT_EQ(f.sup.history().points().size(), 0u);
  for (int i = 0; i < 11; ++i) f.step(false, 0, 0, nullptr);
  EXPECT_EQ(f.sup.state().mode, tether::FollowMode::Searching);
  for (int i = 0; i < 60 && f.sup.state().mode == tether::FollowMode::Searching; ++i)
    f.step(false, 0, 0, nullptr);
  EXPECT_EQ(f.sup.state().mode, tether::FollowMode::Stopped);
  EXPECT_GE(f.sup.state().searched_rad, 0.3);
  f.step(true, 2.0, 320, nullptr);
  EXPECT_EQ(f.sup.state().mode, tether::FollowMode::Following);
}

TEST(FollowSupervisorLogic, RefusesBadSettings) {
  SupervisorConfig s;
  s.lost_timeout_s = -0.5;
  try {
    FollowSupervisor f(s, {}, {});
    FAIL() << "accepted a negative lost_timeout";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'lost_timeout' must be a positive number, got -0.5"),
              std::string::npos)
        << e.what();
  }
  PurePursuitConfig p;
  p.lookahead = 0;
  EXPECT_THROW(FollowSupervisor(SupervisorConfig{}, PiFollowConfig{}, p), std::invalid_argument);
  Supervised f;
  OdometryPose bad{0, std::nan(""), 0, 0, 0};
  EXPECT_THROW(f.step(true, 2.0, 320, &bad), std::invalid_argument);
}
