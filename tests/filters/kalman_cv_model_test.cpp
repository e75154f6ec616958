// KalmanCvModel / KalmanCv against the paper's equations (5-8) computed by hand.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <filesystem>
#include <fstream>
#include <random>

#include "kalman_cv_model.hpp"
#include "scratch.hpp"

using tether::filters::KalmanCv;
using tether::filters::KalmanCvModel;

namespace {

KalmanCvModel model(double q, double r) {
  KalmanCvModel m;
  m.q = {q, q};
  m.R = Eigen::Vector2d(r, r).asDiagonal();
  return m;
}

std::string temp_file(const std::string& name, const std::string& text) {
  const std::string p = tether_test::scratch_path(name);
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(KalmanCvModel, MatricesAreThoseOfEquation6) {
  const KalmanCvModel m = model(2.0, 3.0);
  Eigen::Matrix4d A;
  A << 1, 0.5, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0.5, 0, 0, 0, 1;
  EXPECT_TRUE(m.A(0.5).isApprox(A));
  Eigen::Matrix<double, 2, 4> C;
  C << 1, 0, 0, 0, 0, 0, 1, 0;
  EXPECT_TRUE(m.C().isApprox(C));
  // q * [[T^3/3, T^2/2], [T^2/2, T]] with q = 2, T = 0.5.
  const Eigen::Matrix4d Q = m.Q(0.5);
  EXPECT_DOUBLE_EQ(Q(0, 0), 2 * 0.125 / 3);
  EXPECT_DOUBLE_EQ(Q(0, 1), 2 * 0.25 / 2);
  EXPECT_DOUBLE_EQ(Q(1, 1), 2 * 0.5);
  EXPECT_DOUBLE_EQ(Q(2, 3), 2 * 0.25 / 2);
  EXPECT_DOUBLE_EQ(Q(0, 2), 0.0);
}

TEST(KalmanCv, PredictAndUpdateMatchDirectMatrixComputation) {
  const KalmanCvModel m = model(50.0, 4.0);
  KalmanCv kf(m);
  kf.initialize({100, 50}, 400);
  // Hand-set x0, P0 as initialize does: P0 = diag(4, 400, 4, 400).
  Eigen::Vector4d x(100, 0, 50, 0);
  Eigen::Matrix4d P = Eigen::Vector4d(4, 400, 4, 400).asDiagonal();
  const double T = 0.04;
  const Eigen::Vector2d z(103, 49);

  kf.predict(T);
  const Eigen::Matrix4d A = m.A(T);
  x = A * x;                                  // eq. 7
  P = A * P * A.transpose() + m.Q(T);
  EXPECT_TRUE(kf.x().isApprox(x));
  EXPECT_TRUE(kf.P().isApprox(P));

  const auto inn = kf.update(z);
  const Eigen::Matrix<double, 2, 4> C = m.C();
  const Eigen::Matrix2d S = C * P * C.transpose() + m.R;
  const Eigen::Matrix<double, 4, 2> K = P * C.transpose() * S.inverse();
  x = x + K * (z - C * x);                    // eq. 8
  P = (Eigen::Matrix4d::Identity() - K * C) * P;
  EXPECT_TRUE(inn.S.isApprox(S));
  EXPECT_NEAR(inn.nu(0), 3, 1e-12);
  EXPECT_NEAR(inn.nu(1), -1, 1e-12);
  EXPECT_TRUE(kf.x().isApprox(x, 1e-12));
  EXPECT_TRUE(kf.P().isApprox(P, 1e-9));
}

TEST(KalmanCv, PredictionExtrapolatesConstantVelocityByHand) {
  KalmanCv kf(model(0.0, 1.0));
  kf.initialize({10, 20}, 1);
  kf.predict(1.0);
  kf.update({12, 21});  // moves the velocity estimate
  const Eigen::Vector4d x = kf.x();
  kf.predict(0.5);
  EXPECT_NEAR(kf.x()(0), x(0) + 0.5 * x(1), 1e-12);
  EXPECT_NEAR(kf.x()(2), x(2) + 0.5 * x(3), 1e-12);
  EXPECT_DOUBLE_EQ(kf.x()(1), x(1));
}

TEST(KalmanCv, MissedDetectionsGrowTheCovariance) {
  for (auto gain : {KalmanCv::Gain::Full, KalmanCv::Gain::SteadyState}) {
    KalmanCv kf(model(1000.0, 4.0), gain);
    kf.initialize({0, 0}, 100);
    for (int i = 0; i < 10; ++i) {
      kf.predict(1.0 / 30);
      kf.update({i * 3.0, 0});
    }
    double before = kf.P()(0, 0);
    for (int miss = 0; miss < 5; ++miss) {
      kf.predict(1.0 / 30);  // no update: predict only
      EXPECT_GT(kf.P()(0, 0), before);
      before = kf.P()(0, 0);
    }
    // The next update shrinks it again.
    kf.update({30, 0});
    EXPECT_LT(kf.P()(0, 0), before);
  }
}

TEST(KalmanCv, VariablePeriodsComposeExactly) {
  // White-acceleration Q is consistent: predicting 0.1 s then 0.2 s equals predicting 0.3 s.
  const KalmanCvModel m = model(300.0, 2.0);
  KalmanCv a(m), b(m);
  a.initialize({5, 5}, 50);
  a.predict(0.05);
  a.update({6, 5.5});
  b = a;
  a.predict(0.1);
  a.predict(0.2);
  b.predict(0.3);
  EXPECT_TRUE(a.x().isApprox(b.x(), 1e-12));
  EXPECT_TRUE(a.P().isApprox(b.P(), 1e-9));
}

TEST(KalmanCv, TracksVelocityUnderIrregularPeriods) {
  KalmanCv kf(model(10.0, 1.0));
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> period(0.02, 0.12);
  std::normal_distribution<double> noise(0, 1);
  double t = 0;
  kf.initialize({0, 0}, 1e4);
  for (int i = 0; i < 300; ++i) {
    const double T = period(rng);
    t += T;
    kf.predict(T);
    kf.update({80 * t + noise(rng), -40 * t + noise(rng)});  // 80 px/s right, 40 px/s up
  }
  EXPECT_NEAR(kf.x()(1), 80, 4);
  EXPECT_NEAR(kf.x()(3), -40, 4);
}

TEST(KalmanCv, SteadyStateGainIsTheLimitOfTheFullGain) {
  const KalmanCvModel m = model(500.0, 9.0);
  const double T = 1.0 / 30;
  const auto ss = KalmanCv::steady_state(m, T);
  KalmanCv full(m), steady(m, KalmanCv::Gain::SteadyState);
  full.initialize({0, 0}, 100);
  steady.initialize({0, 0}, 100);
  for (int i = 0; i < 2000; ++i) {
    full.predict(T);
    steady.predict(T);
    full.update({i * 0.5, 2.0});
    steady.update({i * 0.5, 2.0});
  }
  // Full filter's covariance and the steady filter's both converge to the Riccati solution.
  EXPECT_TRUE(full.P().isApprox(ss.P_post, 1e-6));
  EXPECT_TRUE(steady.P().isApprox(ss.P_post, 1e-6));
  EXPECT_TRUE(full.x().isApprox(steady.x(), 1e-6));
  // The gain is P C^T S^-1 at the fixed point.
  const Eigen::Matrix<double, 2, 4> C = m.C();
  const Eigen::Matrix2d S = C * ss.P_prior * C.transpose() + m.R;
  EXPECT_TRUE(ss.K.isApprox(ss.P_prior * C.transpose() * S.inverse(), 1e-12));
}

TEST(KalmanCv, RejectsNonPositivePeriod) {
  KalmanCv kf(model(1, 1));
  kf.initialize({0, 0}, 1);
  EXPECT_THROW(kf.predict(0), std::invalid_argument);
  EXPECT_THROW(kf.predict(-0.1), std::invalid_argument);
}

TEST(KalmanCvModelYaml, RoundTripsDiagonalAndFullR) {
  KalmanCvModel m = model(123.5, 7.25);
  const std::string p = temp_file("round.yaml", "");
  m.save_yaml(p);
  KalmanCvModel back = KalmanCvModel::load_yaml(p);
  EXPECT_TRUE(back.q.isApprox(m.q));
  EXPECT_TRUE(back.R.isApprox(m.R));
  m.R << 4, 1, 1, 9;
  m.save_yaml(p);
  back = KalmanCvModel::load_yaml(p);
  EXPECT_TRUE(back.R.isApprox(m.R));
}

TEST(KalmanCvModelYaml, ReadsTheContractFormat) {
  const auto m = KalmanCvModel::load_yaml(
      temp_file("contract.yaml", "model: constant_velocity\nq: [10, 20]\nr: [3, 4]\n"));
  EXPECT_EQ(m.q, Eigen::Vector2d(10, 20));
  EXPECT_EQ(m.R(0, 0), 3);
  EXPECT_EQ(m.R(1, 1), 4);
  EXPECT_EQ(m.R(0, 1), 0);
}

TEST(KalmanCvModelYaml, BadFilesGiveClearErrors) {
  auto message = [](const std::string& text) {
    try {
      KalmanCvModel::load_yaml(temp_file("bad.yaml", text));
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  try {
    KalmanCvModel::load_yaml("/nonexistent/model.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/model.yaml"), std::string::npos);
  }
  EXPECT_NE(message("model: constant_velocity\nq: [abc, 1]\nr: [1, 1]\n").find(":2:"),
            std::string::npos);
  EXPECT_EQ(message("q: [1, 1]\nr: [1, 1]\n"), "no error") << "the model key is optional";
  EXPECT_NE(message("model: constant_acceleration\nq: [1, 1]\nr: [1, 1]\n").find("not supported"),
            std::string::npos);
  EXPECT_NE(message("q: [1]\nr: [1, 1]\n").find("two numbers"), std::string::npos);
  EXPECT_NE(message("q: [1, 1]\n").find("missing key 'r"), std::string::npos);
  EXPECT_NE(message("q: [1, 1]\nr: [-1, 1]\n").find("positive definite"), std::string::npos);
  EXPECT_NE(message("q: [-5, 1]\nr: [1, 1]\n").find("q must be"), std::string::npos);
  EXPECT_NE(message("q: [1, 1]\nr_matrix: [[1, 2], [2, 1]]\n").find("positive definite"),
            std::string::npos);
  EXPECT_NE(message("q: [1, 1\nr: [1, 1]\n").find("malformed YAML"), std::string::npos);
}
