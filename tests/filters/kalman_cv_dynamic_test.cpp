// kalman_cv's dynamic parameters (tether/testing.hpp harness): q and r changed between two
// measurements change the gain the filter uses from the next one (steady-state gain
// recomputed), bad values are refused with the graph file's words and leave the filter as it
// was, and a model file is checked as q and r are, with its own line and column.
#include <gtest/gtest.h>
#include <tether/graph.hpp>
#include <tether/plugin.hpp>
#include <tether/registry.hpp>
#include <tether/testing.hpp>
#include <tether/types.hpp>

#include <fstream>
#include <regex>

#include "kalman_cv_model.hpp"
#include "scratch.hpp"

using namespace tether;
using tether::filters::KalmanCv;
using tether::filters::KalmanCvModel;
using tether::testing::Harness;
using tether::testing::ParamMap;

namespace {

/// A Target source for graphs that are only checked, never run.
class NoTargets : public Node {
 public:
  void declare(Spec& s) override { out_ = s.output<Target>("target", "nothing"); }
  void process(Context& ctx) override { ctx.finish(); }

 private:
  Output<Target> out_;
};

}  // namespace

TETHER_PLUGIN(NoTargets, "kf_dyn_no_targets")

namespace {

constexpr int64_t kPeriod = 40'000'000;  // 25 Hz
constexpr double kT = 0.04;

Target at(double x, double y) {
  Target t;
  t.present = true;
  t.center = {x, y};
  t.area = 100;
  t.box = {x - 10, y - 10, 20, 60};
  t.confidence = 1;
  return t;
}

/// A zig-zag around x = 100 so that every innovation is far from zero.
double zig(int k) { return 100 + 10 * (k % 2); }

/// Feeds measurement k of the zig-zag and returns the position gain the filter used for it:
/// (x_post - x_pred) / (z - x_pred), with x_pred = A(T) x_prev. NaN for the first one.
double step(Harness& h, int k) {
  const size_t before = h.outputs<StateEstimate>("estimate").size();
  h.feed("measurement", at(zig(k), 50), k * kPeriod);
  EXPECT_TRUE(h.run()) << h.error();
  const auto e = h.outputs<StateEstimate>("estimate");
  EXPECT_EQ(e.size(), before + 1);
  if (e.size() < 2) return std::nan("");
  const Eigen::VectorXd& prev = e[e.size() - 2]->x;
  const Eigen::VectorXd& post = e.back()->x;
  const double pred = prev(0) + kT * prev(1);
  return (post(0) - pred) / (zig(k) - pred);
}

/// The steady-state position gain of the paper's filter for q, r at 25 Hz.
double steady_gain(double q, double r) {
  KalmanCvModel m;
  m.q = {q, q};
  m.R = Eigen::Vector2d(r, r).asDiagonal();
  return KalmanCv::steady_state(m, kT).K(0, 0);
}

ParamMap params(std::initializer_list<std::pair<const std::string, ConfigValue>> p) {
  return ParamMap(p);
}

/// `tether check` on a graph of one kalman_cv node named "node" with `params` (YAML flow map
/// entries), fed by a source: the diagnostics, with the file name kf.yaml.
Diagnostics check(const std::string& params_yaml) {
  PluginRegistry::global().load_default();
  const std::string yaml = "nodes:\n"
                           "  src: {plugin: kf_dyn_no_targets}\n"
                           "  node:\n"
                           "    plugin: kalman_cv\n"
                           "    params: {" + params_yaml + "}\n"
                           "edges:\n"
                           "  - src.target -> node.measurement\n";
  Diagnostics d;
  GraphDesc g = load_graph_string(yaml, "kf.yaml", d);
  if (d.ok()) build_graph(g, PluginRegistry::global(), d);
  return d;
}

std::vector<double> param_list(const Harness& h, const std::string& name) {
  for (const auto& p : h.params())
    if (p.spec.name == name) return std::get<std::vector<double>>(p.value);
  return {};
}

}  // namespace

TEST(KalmanCvDynamic, QAndRAreDynamicTwoElementLists) {
  auto h = Harness::node("kalman_cv");
  for (const auto& p : h.params()) {
    if (p.spec.name == "q" || p.spec.name == "r") {
      EXPECT_TRUE(p.spec.dynamic) << p.spec.name;
      EXPECT_EQ(p.spec.min_size, 2u) << p.spec.name;
      EXPECT_EQ(p.spec.max_size, 2u) << p.spec.name;
    }
    if (p.spec.name == "gain") EXPECT_FALSE(p.spec.dynamic);  // read once at start
  }
}

// Steady-state mode: the gain in use is the off-line one of the q and r in effect, so a
// change must recompute it (a stale cache would keep the old gain).
TEST(KalmanCvDynamic, SteadyStateGainFollowsQAndRChanges) {
  auto h = Harness::node("kalman_cv", params({{"q", std::vector<double>{100, 100}},
                                              {"r", std::vector<double>{9, 9}},
                                              {"gain", "steady_state"}}));
  const double k100 = steady_gain(100, 9), k5000 = steady_gain(5000, 9);
  const double k5000_r400 = steady_gain(5000, 400);
  ASSERT_GT(k5000, k100 + 0.1);  // the two gains are told apart easily
  int k = 0;
  step(h, k++);
  for (; k < 6; ++k) EXPECT_NEAR(step(h, k), k100, 1e-6) << "measurement " << k;

  EXPECT_EQ(h.set_param("q", std::vector<double>{5000, 5000}), "");
  for (; k < 10; ++k) EXPECT_NEAR(step(h, k), k5000, 1e-6) << "measurement " << k;

  EXPECT_EQ(h.set_param("r", std::vector<double>{400, 400}), "");
  for (; k < 14; ++k) EXPECT_NEAR(step(h, k), k5000_r400, 1e-6) << "measurement " << k;
  EXPECT_LT(k5000_r400, k5000 - 0.1);
  EXPECT_EQ(param_list(h, "q"), (std::vector<double>{5000, 5000}));
}

// Full mode: the gain comes from the propagated P; a larger q makes it larger from the next
// measurement on than in the same run without the change.
TEST(KalmanCvDynamic, FullGainRisesWithQFromTheNextMeasurement) {
  const ParamMap p = params({{"q", std::vector<double>{100, 100}},
                             {"r", std::vector<double>{9, 9}}});
  auto changed = Harness::node("kalman_cv", p);
  auto reference = Harness::node("kalman_cv", p);
  for (int k = 0; k < 30; ++k) {
    if (k == 20) {
      ASSERT_EQ(changed.set_param("q", std::vector<double>{5000, 5000}), "");
    }
    const double g_changed = step(changed, k), g_ref = step(reference, k);
    if (k < 20) {
      if (k > 0) EXPECT_DOUBLE_EQ(g_changed, g_ref) << "measurement " << k;
    } else {
      // Larger at once (P grows by the new Q), and far larger once P has grown.
      EXPECT_GT(g_changed, g_ref + (k < 22 ? 0.005 : 0.1)) << "measurement " << k;
    }
  }
  const auto t = changed.outputs<Target>("target");
  ASSERT_EQ(t.size(), 30u);
  EXPECT_TRUE(t.back()->present);
}

TEST(KalmanCvDynamic, BadValuesGetTheGraphFileErrorAndKeepTheFilter) {
  auto h = Harness::node("kalman_cv", params({{"q", std::vector<double>{100, 100}},
                                              {"r", std::vector<double>{9, 9}},
                                              {"gain", "steady_state"}}));
  int k = 0;
  for (; k < 4; ++k) step(h, k);
  const std::regex located(R"(kf\.yaml:5:\d+: )");
  for (const char* bad : {"[1, .nan]", "[1, 2, 3]", "[]", "[1, -2]"}) {
    const Diagnostics d = check(std::string("q: ") + bad);
    ASSERT_EQ(d.items().size(), 1u) << bad << "\n" << d.format();
    EXPECT_TRUE(std::regex_search(d.format(), located)) << d.format();
    EXPECT_EQ(h.set_param("q", ConfigValue::parse_yaml(bad)), d.items()[0].message) << bad;
  }
  EXPECT_NE(check("q: [1, .nan]").format().find("parameter 'q' element 2 is not a finite number"),
            std::string::npos);
  EXPECT_NE(check("q: [1, 2, 3]").format().find("parameter 'q' has 3 elements, expects exactly 2"),
            std::string::npos);
  const Diagnostics r_bad = check("r: [0, 9]");
  ASSERT_EQ(r_bad.items().size(), 1u) << r_bad.format();
  EXPECT_EQ(h.set_param("r", ConfigValue::parse_yaml("[0, 9]")), r_bad.items()[0].message);
  EXPECT_NE(h.set_param("gain", "full").find("cannot change while the graph runs"),
            std::string::npos);

  // Nothing refused reached the filter: same q, same gain.
  EXPECT_EQ(param_list(h, "q"), (std::vector<double>{100, 100}));
  for (; k < 8; ++k) EXPECT_NEAR(step(h, k), steady_gain(100, 9), 1e-6);
  EXPECT_TRUE(h.ok()) << h.error();
}

TEST(KalmanCvDynamic, ModelFileIsCheckedAsQAndRWithItsLineAndColumn) {
  const std::string file = tether_test::scratch_path("kf_dyn_model.yaml");
  auto check_file = [&](const std::string& text) {
    std::ofstream(file) << text;
    return check("model_file: " + file).format();
  };
  std::string err = check_file("model: constant_velocity\nq: [1, .nan]\nr: [9, 9]\n");
  EXPECT_NE(err.find("kf.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find(file + ":2:8: 'q' element 2 is not a finite number"), std::string::npos)
      << err;
  err = check_file("model: constant_velocity\nq: [100, 100]\nr: [0, 9]\n");
  EXPECT_NE(err.find(file + ":3:5: 'r' element 1: value 0 is out of range (minimum 1e-09)"),
            std::string::npos)
      << err;
  err = check_file("model: constant_velocity\nq: [-1, 100]\nr_matrix: [[9, 0], [0, 9]]\n");
  EXPECT_NE(err.find(file + ":2:5: 'q' element 1: value -1 is out of range (minimum 0)"),
            std::string::npos)
      << err;
  err = check_file("model: constant_velocity\nq: [100, 100]\nr_matrix: [[9, 0], [0, .inf]]\n");
  EXPECT_NE(err.find(file + ":3:24: 'r' element 2 is not a finite number"), std::string::npos)
      << err;
  err = check("model_file: /nonexistent/kf.yaml").format();
  EXPECT_NE(err.find("kf.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find("/nonexistent/kf.yaml: cannot open Kalman model file"), std::string::npos)
      << err;
  EXPECT_TRUE(check_file("model: constant_velocity\nq: [100, 100]\nr: [16, 16]\n").empty());
}

// A run-time q change applies on top of the model file: the file's r stays.
TEST(KalmanCvDynamic, ChangeAppliesOnTopOfTheModelFile) {
  const std::string file = tether_test::scratch_path("kf_dyn_model_ok.yaml");
  std::ofstream(file) << "model: constant_velocity\nq: [100, 100]\nr: [16, 16]\n";
  auto h = Harness::node("kalman_cv", params({{"model_file", file},
                                              {"r", std::vector<double>{9, 9}},
                                              {"gain", "steady_state"}}));
  int k = 0;
  step(h, k++);
  for (; k < 4; ++k) EXPECT_NEAR(step(h, k), steady_gain(100, 16), 1e-6);
  ASSERT_EQ(h.set_param("q", std::vector<double>{5000, 5000}), "");
  for (; k < 8; ++k) EXPECT_NEAR(step(h, k), steady_gain(5000, 16), 1e-6);
}
