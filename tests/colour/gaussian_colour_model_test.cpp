// Single-Gaussian colour models (eq. 2-3) and their YAML files.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "gaussian_colour_model.hpp"
#include "scratch.hpp"

using namespace tether::colour;
namespace fs = std::filesystem;

namespace {
GaussianColourModel model(double r, double g, double vrr, double vrg, double vgg) {
  GaussianColourModel m;
  m.mu = {r, g};
  m.Sigma << vrr, vrg, vrg, vgg;
  return m;
}
fs::path temp(const std::string& name) {
  return tether_test::scratch_dir() / name;
}
}  // namespace

TEST(GaussianColourModel, MahalanobisByHand) {
  const auto m = model(0.4, 0.3, 0.01, 0, 0.04);
  EXPECT_NEAR(m.mahalanobis2({0.5, 0.3}), 1.0, 1e-12);  // 0.1^2 / 0.01
  EXPECT_NEAR(m.mahalanobis2({0.4, 0.5}), 1.0, 1e-12);  // 0.2^2 / 0.04
  EXPECT_NEAR(m.mahalanobis2({0.5, 0.5}), 2.0, 1e-12);
  EXPECT_NEAR(m.density({0.4, 0.3}), 1.0 / (2 * M_PI * 0.02), 1e-9);
  // Correlated: Sigma = [[2, 1], [1, 2]] * 1e-3, Sigma^-1 = [[2, -1], [-1, 2]] / 3e-3.
  const auto c = model(0.4, 0.3, 2e-3, 1e-3, 2e-3);
  EXPECT_NEAR(c.mahalanobis2({0.41, 0.31}), (2 - 1 - 1 + 2) * 1e-4 / 3e-3, 1e-9);
}

TEST(GaussianColourModel, FitIsEquationTwo) {
  RgStatistics st;
  st.add(0.4, 0.3);
  st.add(0.6, 0.3);
  st.add(0.4, 0.5);
  st.add(0.6, 0.5);
  const auto m = st.model(0);
  EXPECT_NEAR(m.mu(0), 0.5, 1e-12);
  EXPECT_NEAR(m.mu(1), 0.4, 1e-12);
  EXPECT_NEAR(m.Sigma(0, 0), 0.01, 1e-12);  // 1/N, not 1/(N-1)
  EXPECT_NEAR(m.Sigma(1, 1), 0.01, 1e-12);
  EXPECT_NEAR(m.Sigma(0, 1), 0.0, 1e-12);
  RgStatistics line;
  line.add(0.4, 0.3);
  line.add(0.5, 0.4);
  EXPECT_NEAR(line.model(0).Sigma(0, 1), 0.0025, 1e-12);
  EXPECT_TRUE(line.model().valid());  // the floor keeps a degenerate sample invertible
}

TEST(GaussianColourModel, Validity) {
  EXPECT_TRUE(model(0.4, 0.3, 1e-3, 0, 1e-3).valid());
  EXPECT_FALSE(model(0.7, 0.5, 1e-3, 0, 1e-3).valid());     // outside r + g <= 1
  EXPECT_FALSE(model(0.4, 0.3, 1e-3, 2e-3, 1e-3).valid());  // not positive definite
  EXPECT_FALSE(model(0.4, 0.3, 0, 0, 1e-3).valid());
  EXPECT_THROW(model(0.4, 0.3, -1, 0, 1).validate("face"), std::invalid_argument);
}

TEST(ColourModelSet, YamlRoundTrip) {
  ColourModelSet set;
  ColourModelPair a;
  a.name = "interior";
  a.face = model(0.46, 0.31, 4e-4, -1e-4, 3e-4);
  a.shirt = model(0.2, 0.3, 1e-3, 0, 2e-3);
  a.reference_face_area = 900;
  a.reference_shirt_area = 4000;
  a.scene_intensity = 40;
  ColourModelPair b = a;
  b.name = "daylight";
  b.shirt.mu = {0.25, 0.35};
  b.shirt_threshold = 0.2;
  set.pairs = {a, b};
  const auto path = temp("roundtrip.yaml");
  set.save_yaml(path.string());
  const auto back = ColourModelSet::load_yaml(path.string());
  ASSERT_EQ(back.pairs.size(), 2u);
  EXPECT_EQ(back.find("daylight"), 1);
  EXPECT_EQ(back.find("dusk"), -1);
  EXPECT_NEAR(back.pairs[0].face.Sigma(0, 1), -1e-4, 1e-12);
  EXPECT_NEAR(back.pairs[1].shirt.mu(1), 0.35, 1e-12);
  EXPECT_DOUBLE_EQ(back.pairs[0].reference_face_area, 900);
  EXPECT_DOUBLE_EQ(back.pairs[1].shirt_threshold, 0.2);
  EXPECT_DOUBLE_EQ(back.pairs[0].shirt_threshold, 0);
  fs::remove(path);
}

TEST(ColourModelSet, MissingFileSaysHowToMakeOne) {
  try {
    ColourModelSet::load_yaml("/nonexistent/models.yaml");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/models.yaml"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("tether colour-model"), std::string::npos);
  }
}

TEST(ColourModelSet, MalformedFilesNameTheLine) {
  const auto path = temp("bad.yaml");
  std::ofstream(path) << "pairs:\n  - name: x\n    face: {mu: [0.4, 0.3], sigma: [[1e-3, 0], [0, 1e-3]]}\n"
                         "    shirt: {mu: [0.4], sigma: [[1e-3, 0], [0, 1e-3]]}\n";
  try {
    ColourModelSet::load_yaml(path.string());
    FAIL();
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path.string() + ":4"), std::string::npos) << msg;
    EXPECT_NE(msg.find("x.shirt.mu"), std::string::npos) << msg;
  }
  std::ofstream(path) << "pairs:\n  - face: {mu: [0.4, 0.3], sigma: [[1e-3, 5e-3], [5e-3, 1e-3]]}\n"
                         "    shirt: {mu: [0.4, 0.3], sigma: [[1e-3, 0], [0, 1e-3]]}\n";
  EXPECT_THROW(ColourModelSet::load_yaml(path.string()), std::runtime_error);
  std::ofstream(path) << "models: []\n";
  EXPECT_THROW(ColourModelSet::load_yaml(path.string()), std::runtime_error);
  std::ofstream(path) << "pairs: [\n";
  EXPECT_THROW(ColourModelSet::load_yaml(path.string()), std::runtime_error);
  fs::remove(path);
}
