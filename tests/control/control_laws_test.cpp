// PD (paper eq. 9) and PI laws, limits and the gains file, as step responses by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "control_laws.hpp"
#include "scratch.hpp"

using namespace tether::control;

TEST(PdController, StepResponseIsKpAfterTheDerivativeKick) {
  PdController pd(2.0, 0.5);
  EXPECT_DOUBLE_EQ(pd.update(0.0, 0.1), 0.0);
  // Step 0 -> 1: y = Kp*1 + Kd*(1-0)/T = 2 + 5.
  EXPECT_DOUBLE_EQ(pd.update(1.0, 0.1), 7.0);
  EXPECT_DOUBLE_EQ(pd.update(1.0, 0.1), 2.0);
}

TEST(PdController, RampGivesTheDerivativeTerm) {
  PdController pd(1.0, 0.2);
  pd.update(0.0, 0.05);
  // x rises 0.1 per 0.05 s = 2 /s: y = 1*x + 0.2*2.
  EXPECT_NEAR(pd.update(0.1, 0.05), 0.1 + 0.4, 1e-12);
  EXPECT_NEAR(pd.update(0.2, 0.05), 0.2 + 0.4, 1e-12);
}

TEST(PdController, NoDerivativeKickAfterReset) {
  PdController pd(1.0, 1.0);
  pd.update(5.0, 0.1);
  pd.reset();
  EXPECT_DOUBLE_EQ(pd.update(-3.0, 0.1), -3.0);
}

TEST(PdController, ClosedLoopPanSettlesOnTheFace) {
  // Camera head as an integrator of the commanded rate; the face stays at 0.3 rad.
  PdController pd(3.0, 0.05);
  SlewLimiter rate({1.4, -1.4, 6.0});
  double pan = 0, peak = 0;
  const double T = 1.0 / 30;
  for (int k = 0; k < 120; ++k) {
    const double error = 0.3 - pan;
    pan += rate.apply(pd.update(error, T), T) * T;
    peak = std::max(peak, pan);
  }
  EXPECT_NEAR(pan, 0.3, 1e-3);
  EXPECT_LT(peak, 0.3 * 1.1);  // no more than 10% overshoot
}

TEST(PiController, IntegratesAndRemovesSteadyError) {
  PiController pi(1.0, 2.0);
  EXPECT_NEAR(pi.update(1.0, 0.5), 1.0 + 2.0 * 0.5, 1e-12);
  EXPECT_NEAR(pi.update(1.0, 0.5), 1.0 + 2.0 * 1.0, 1e-12);
  EXPECT_NEAR(pi.integral(), 1.0, 1e-12);
}

TEST(PiController, AntiWindupBoundsTheIntegralTerm) {
  PiController pi(0.0, 1.0, 0.5);
  for (int i = 0; i < 100; ++i) pi.update(1.0, 0.1);
  EXPECT_NEAR(pi.update(0.0, 0.1), 0.5, 1e-12);
}

TEST(SlewLimiter, ClampsSpeedAndAcceleration) {
  SlewLimiter l({1.0, -0.5, 2.0});
  // Step to 10: at most 2 m/s^2 * 0.1 s per period, and at most 1.
  EXPECT_NEAR(l.apply(10, 0.1), 0.2, 1e-12);
  EXPECT_NEAR(l.apply(10, 0.1), 0.4, 1e-12);
  for (int i = 0; i < 10; ++i) l.apply(10, 0.1);
  EXPECT_DOUBLE_EQ(l.last(), 1.0);
  for (int i = 0; i < 20; ++i) l.apply(-10, 0.1);
  EXPECT_DOUBLE_EQ(l.last(), -0.5);
  EXPECT_DOUBLE_EQ(l.apply(NAN, 0.1), -0.3);  // NaN is a zero command, still rate limited
}

TEST(GainsFile, ReadsTheContractAndRoundTrips) {
  const auto p = std::filesystem::path(tether_test::scratch_path("gains.yaml"));
  std::ofstream(p) << "pan: {kp: 1.2, kd: 0.1}\ntilt: {kp: 0.9, kd: 0.05}\n"
                      "rotation: {kp: 0.7, ki: 0.02}\nspeed: {kp: 0.4, ki: 0.01}\n";
  GainsFile g = GainsFile::load_yaml(p.string());
  EXPECT_DOUBLE_EQ(g.pan.kp, 1.2);
  EXPECT_DOUBLE_EQ(g.tilt.kd, 0.05);
  EXPECT_DOUBLE_EQ(g.rotation.ki, 0.02);
  EXPECT_DOUBLE_EQ(g.speed.kp, 0.4);
  g.save_yaml(p.string());
  const GainsFile back = GainsFile::load_yaml(p.string());
  EXPECT_DOUBLE_EQ(back.speed.ki, 0.01);
  EXPECT_TRUE(back.pan.present);
}

TEST(GainsFile, BadFilesNameFileLineAndKey) {
  const auto p = std::filesystem::path(tether_test::scratch_path("gains_bad.yaml"));
  auto error = [&](const std::string& text) {
    std::ofstream(p) << text;
    try {
      GainsFile::load_yaml(p.string());
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("pan: {kp: high, kd: 0.1}\n").find("'pan.kp' must be a number"),
            std::string::npos);
  EXPECT_NE(error("pan: {kp: 1}\n").find("lacks 'kd'"), std::string::npos);
  EXPECT_NE(error("tilt: 3\n").find("'tilt' must be {kp"), std::string::npos);
  EXPECT_NE(error("pan: {kp: 1, kd: [1\n").find("malformed YAML"), std::string::npos);
  EXPECT_NE(error("\npan: {kp: 1, kd: x}\n").find(":2:"), std::string::npos);
  try {
    GainsFile::load_yaml("/nonexistent/gains.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/gains.yaml"), std::string::npos);
  }
}
