// The robot's dynamics against closed forms: FOPDT and IPDT step responses (the models `tether
// fit gains` identifies), the Pioneer and EVI-D31 limits, unicycle motion on a line and an
// arc, and the odometry's configured error.
#include <gtest/gtest.h>

#include <cmath>

#include "robot.hpp"
#include "simulation.hpp"

using namespace tether::sim;

namespace {
// tau y' = -y + K u(t - d), y(0) = 0, u a unit step at 0.
double fopdt(double K, double tau, double d, double t) {
  return t <= d ? 0 : K * (1 - std::exp(-(t - d) / tau));
}
// y' = w, tau w' = -w + K u(t - d).
double ipdt(double K, double tau, double d, double t) {
  return t <= d ? 0 : K * ((t - d) - tau * (1 - std::exp(-(t - d) / tau)));
}
}  // namespace

TEST(SimPlant, FirstOrderDeadTimeStepIsTheClosedForm) {
  Plant p(Plant::Kind::FirstOrderDeadTime, {0.9, 0.3, 0.12}, {});
  p.command(0, 1.0);
  for (double t = 0.01; t < 2; t += 0.0371) {  // steps that do not fall on the 1 ms grid
    p.advance(t);
    EXPECT_NEAR(p.y(), fopdt(0.9, 0.3, 0.12, t), 1e-12) << t;
  }
  // A second step down at 2 s: superposition.
  p.advance(2);
  p.command(2, -0.5);
  p.advance(3.5);
  EXPECT_NEAR(p.y(), fopdt(0.9, 0.3, 0.12, 3.5) - 1.5 * fopdt(0.9, 0.3, 0.12, 1.5), 1e-12);
}

TEST(SimPlant, IntegratorDeadTimeStepIsTheClosedForm) {
  Plant p(Plant::Kind::IntegratorDeadTime, {1.1, 0.08, 0.1}, {});
  p.command(0, 0.5);
  for (double t = 0.005; t < 1.5; t += 0.0437) {
    p.advance(t);
    EXPECT_NEAR(p.y(), 0.5 * ipdt(1.1, 0.08, 0.1, t), 1e-12) << t;
  }
}

TEST(SimPlant, AccelerationAndRateLimits) {
  PlantLimits l;
  l.max_rate = 1.0, l.max_accel = 0.5;
  Plant p(Plant::Kind::FirstOrderDeadTime, {1.0, 0.1, 0.0}, l);
  p.command(0, 3.0);  // beyond the top speed: clamped to it
  double last = 0;
  for (double t = 0.1; t <= 4; t += 0.1) {
    p.advance(t);
    EXPECT_LE(p.y() - last, 0.5 * 0.1 + 1e-9) << t;  // never faster than max_accel
    last = p.y();
  }
  EXPECT_NEAR(p.y(), 1.0, 1e-6);  // ends at max_rate
}

TEST(SimHead, EviD31SpeedAndRangeLimits) {
  Head h(HeadParams{});
  h.command(0, 5.0, -5.0, true);  // far beyond the top speeds
  double top_pan = 0, top_tilt = 0;
  for (double t = 0.01; t <= 1.0; t += 0.01) {
    h.advance(t);
    top_pan = std::max(top_pan, h.pan_rate());
    top_tilt = std::max(top_tilt, -h.tilt_rate());
  }
  EXPECT_LE(top_pan, 80 * M_PI / 180 + 1e-9);
  EXPECT_NEAR(top_pan, 80 * M_PI / 180, 1e-3);
  EXPECT_LE(top_tilt, 50 * M_PI / 180 + 1e-9);
  EXPECT_NEAR(top_tilt, 50 * M_PI / 180, 0.01);  // the end stop comes at 0.7 s
  h.advance(5);  // into the end stops
  EXPECT_NEAR(h.pan(), 100 * M_PI / 180, 1e-9);
  EXPECT_NEAR(h.tilt(), -25 * M_PI / 180, 1e-9);
  EXPECT_EQ(h.pan_rate(), 0);
  // Measured in the head's position steps (100 deg / 880).
  EXPECT_NEAR(std::remainder(h.measured_pan(), 100 * M_PI / 180 / 880), 0, 1e-12);
}

TEST(SimHead, AngleCommandsAreTrackedAtMostAtTopSpeed) {
  Head h(HeadParams{});
  h.command(0, 0.6, 0.2, false);
  double last = 0;
  for (double t = 0.05; t < 4; t += 0.05) {
    h.advance(t);
    EXPECT_LE(h.pan() - last, 80 * M_PI / 180 * 0.05 + 1e-9);
    last = h.pan();
  }
  EXPECT_NEAR(h.pan(), 0.6, 1e-3);
  EXPECT_NEAR(h.tilt(), 0.2, 1e-3);
  h.command(4, 3.0, 0, false);  // beyond the range: goes to the end stop
  h.advance(8);
  EXPECT_NEAR(h.pan(), 100 * M_PI / 180, 1e-3);
}

TEST(SimBase, StraightLineIsTheIntegralOfTheSpeedResponse) {
  BaseParams p;
  p.speed = {0.95, 0.4, 0.15};
  p.max_accel = 100;  // limits out of the way of the closed form
  Base b(p, {}, {1, 2, 0.3});
  b.command(0, 0.8, 0);
  for (double t = 0.5; t <= 6; t += 0.5) {
    b.advance(t);
    const double s = 0.8 * ipdt(0.95, 0.4, 0.15, t);  // distance = integral of the FOPDT speed
    EXPECT_NEAR(b.pose().x, 1 + s * std::cos(0.3), 1e-5) << t;
    EXPECT_NEAR(b.pose().y, 2 + s * std::sin(0.3), 1e-5) << t;
    EXPECT_NEAR(b.pose().theta, 0.3, 1e-12);
    EXPECT_NEAR(b.linear(), 0.8 * fopdt(0.95, 0.4, 0.15, t), 1e-12);
  }
}

TEST(SimBase, ConstantCurvatureArc) {
  BaseParams p;
  p.speed = p.rotation = {1.0, 0.3, 0.1};  // same response: the ratio v / w stays 0.6 / 0.4
  p.max_accel = p.max_turn_accel = 100;
  Base b(p, {}, {0, 0, 0});
  b.command(0, 0.6, 0.4);
  const double R = 0.6 / 0.4;
  for (double t = 0.5; t <= 12; t += 0.5) {
    b.advance(t);
    EXPECT_NEAR(std::hypot(b.pose().x, b.pose().y - R), R, 1e-6) << t;  // on the circle
    EXPECT_NEAR(std::remainder(b.pose().theta - 0.4 * ipdt(1, 0.3, 0.1, t), 2 * M_PI), 0, 1e-5);
  }
}

TEST(SimBase, PioneerAccelerationLimit) {
  BaseParams p;
  p.speed = {1.0, 0.05, 0.0};
  p.max_accel = 0.5;
  Base b(p, {}, {0, 0, 0});
  b.command(0, 1.0, 0);
  b.advance(1.0);
  EXPECT_NEAR(b.linear(), 0.5, 1e-6);       // ramping at 0.5 m/s^2
  EXPECT_NEAR(b.pose().x, 0.25, 1e-3);       // a t^2 / 2
  b.command(1.0, 5.0, 0);                    // beyond the top speed
  b.advance(6);
  EXPECT_NEAR(b.linear(), 1.2, 1e-9);
}

TEST(SimOdometry, ScaleDriftAndNoiseAsConfigured) {
  BaseParams p;
  OdometryError e;
  e.scale = 0.05;
  Base b(p, e, {3, 4, 1.0});
  b.command(0, 0.5, 0);
  b.advance(10);
  // Odometry starts at its own origin, heading 0, and sees 5% more distance.
  const double true_d = std::hypot(b.pose().x - 3, b.pose().y - 4);
  EXPECT_NEAR(b.odom().x, 1.05 * true_d, 1e-6);
  EXPECT_NEAR(b.odom().y, 0, 1e-12);

  OdometryError drift;
  drift.heading_drift = 0.01;
  Base d(p, drift, {0, 0, 0});
  d.advance(5);  // standing still: no drift
  EXPECT_EQ(d.odom().theta, 0);
  d.command(5, 0.5, 0);
  d.advance(15);
  EXPECT_NEAR(d.pose().theta, 0, 1e-12);
  EXPECT_GT(d.odom().theta, 0.01 * 9);  // drifting while it moves (from ~5.2 s on)
  EXPECT_LT(d.odom().theta, 0.01 * 10 + 1e-9);

  OdometryError noisy;
  noisy.noise_linear = 0.02, noisy.noise_angular = 0.01, noisy.seed = 4;
  auto run = [&](uint64_t seed) {
    noisy.seed = seed;
    Base n(p, noisy, {0, 0, 0});
    n.command(0, 0.5, 0.1);
    for (int i = 1; i <= 100; ++i) n.advance(i / 15.0);
    return n.odom();
  };
  const Pose2 a = run(4), a2 = run(4), c = run(5);
  EXPECT_EQ(a.x, a2.x);  // seeded: the same error every run
  EXPECT_EQ(a.theta, a2.theta);
  EXPECT_NE(a.x, c.x);
}

TEST(SimBase, WallsStopTheBaseButNotItsOdometry) {
  World w;
  w.file = "test";
  w.walls.push_back({{{-5, 1.0}, {5, 1.0}}, false});  // a wall 1 m to the left
  w.target.start_x = 4;
  w.robot_theta = M_PI / 2;                           // facing it
  SimConfig c;
  c.width = 16, c.height = 12, c.duration_s = 10;
  Simulation sim(w, c);
  for (int k = 0; k < 90; ++k) {  // 6 s at 0.5 m/s: 3 m of wheel motion
    sim.command_base(0.5, 0);
    sim.step();
  }
  const SimFrame f = sim.frame();
  EXPECT_NEAR(f.state.robot_y, 1.0 - c.robot_radius, 1e-9);  // against the wall
  EXPECT_TRUE(f.state.robot_bumped);
  EXPECT_GT(f.odom.x, 2.5);  // the wheels turned on (odometry frame: x ahead)
  c.robot_radius = 0;        // no footprint: through it
  Simulation ghost(w, c);
  for (int k = 0; k < 90; ++k) {
    ghost.command_base(0.5, 0);
    ghost.step();
  }
  EXPECT_GT(ghost.frame().state.robot_y, 2.5);
}
