// The controllers' dynamic gains and limits (tether/testing.hpp harness): a change between two
// messages scales or clamps the next command, a gains file's values stay in use for the gains
// not changed, and bad values are refused with the graph file's words.
#include <gtest/gtest.h>
#include <tether/graph.hpp>
#include <tether/plugin.hpp>
#include <tether/registry.hpp>
#include <tether/testing.hpp>
#include <tether/types.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <regex>

#include "scratch.hpp"

using namespace tether;
using tether::testing::Harness;
using tether::testing::ParamMap;

namespace {

/// Message sources for graphs that are only checked, never run.
class NoTargets : public Node {
 public:
  void declare(Spec& s) override {
    t_ = s.output<Target>("target", "nothing");
    p_ = s.output<PanTiltCommand>("pan", "nothing");
  }
  void process(Context& ctx) override { ctx.finish(); }

 private:
  Output<Target> t_;
  Output<PanTiltCommand> p_;
};

}  // namespace

TETHER_PLUGIN(NoTargets, "ctl_dyn_no_input")

namespace {

constexpr int64_t kPeriod = 40'000'000;
const double kDeg = M_PI / 180;

Target face_at(double x, double y, double area = 400) {
  Target t;
  t.present = true;
  t.center = {x, y};
  t.area = area;
  t.box = {x - 10, y - 10, 20, 60};
  t.confidence = 1;
  return t;
}

PanTiltCommand head_at(double pan) {
  PanTiltCommand c;
  c.pan = pan;
  c.rates = true;
  return c;
}

/// Feeds one message on `input` at frame k and returns the command it gave.
template <class Out, class In>
Out command(Harness& h, const std::string& input, const In& msg, int k) {
  h.feed(input, msg, k * kPeriod);
  EXPECT_TRUE(h.run()) << h.error();
  const auto out = h.outputs<Out>("command");
  EXPECT_FALSE(out.empty());
  return out.empty() ? Out{} : *out.back();
}

/// `tether check` on one node named "node" of `plugin` with `params_yaml` (flow map entries),
/// its input fed: the diagnostics, with the file name ctl.yaml.
Diagnostics check(const std::string& plugin, const std::string& input,
                  const std::string& params_yaml) {
  PluginRegistry::global().load_default();
  const std::string out = input == "pan" ? "pan" : "target";
  const std::string yaml = "nodes:\n"
                           "  src: {plugin: ctl_dyn_no_input}\n"
                           "  node:\n"
                           "    plugin: " + plugin + "\n"
                           "    params: {" + params_yaml + "}\n"
                           "edges:\n"
                           "  - src." + out + " -> node." + input + "\n";
  Diagnostics d;
  GraphDesc g = load_graph_string(yaml, "ctl.yaml", d);
  if (d.ok()) build_graph(g, PluginRegistry::global(), d);
  return d;
}

/// The pan_tilt_pd of these tests: P only, limits far away; the face 100 px right of the
/// reference (640x480: (320, 96)).
ParamMap pd_params() {
  return {{"kp_pan", 1.5}, {"kd_pan", 0.0}, {"max_pan_rate", 100.0}, {"max_pan_accel", 1e4}};
}
const double kPanError = -std::atan(100 / (320 / std::tan(48.8 * kDeg / 2)));

}  // namespace

TEST(ControlDynamic, GainsAndLimitsAreDynamic) {
  const std::map<std::string, std::vector<std::string>> dynamic{
      {"pan_tilt_pd", {"kp_pan", "kd_pan", "kp_tilt", "kd_tilt", "max_pan_rate",
                       "max_tilt_rate", "max_pan_accel", "max_tilt_accel", "deadband_deg"}},
      {"base_rotation", {"kp", "ki", "max_angular", "max_angular_accel", "deadband_deg"}},
      {"face_area_speed", {"kp", "ki", "kd", "kd_filter", "max_linear", "max_reverse",
                           "max_linear_accel", "deadband"}}};
  for (const auto& [plugin, names] : dynamic) {
    auto h = Harness::node(plugin);
    for (const auto& p : h.params()) {
      const bool expected = std::find(names.begin(), names.end(), p.spec.name) != names.end();
      EXPECT_EQ(p.spec.dynamic, expected) << plugin << "." << p.spec.name;
    }
  }
}

TEST(ControlDynamic, PanTiltKpChangeScalesTheNextCommand) {
  auto h = Harness::node("pan_tilt_pd", pd_params());
  int k = 0;
  for (; k < 3; ++k)
    EXPECT_NEAR(command<PanTiltCommand>(h, "target", face_at(420, 96), k).pan_rate,
                1.5 * kPanError, 1e-12);
  ASSERT_EQ(h.set_param("kp_pan", 3.0), "");
  const PanTiltCommand after = command<PanTiltCommand>(h, "target", face_at(420, 96), k++);
  EXPECT_NEAR(after.pan_rate, 3.0 * kPanError, 1e-12);  // twice the command, at once
  EXPECT_NEAR(after.tilt_rate, 0, 1e-12);               // tilt untouched

  // kd: the derivative of a moving face, weighted by the new gain from the next message.
  ASSERT_EQ(h.set_param("kd_pan", 0.5), "");
  const PanTiltCommand moving = command<PanTiltCommand>(h, "target", face_at(440, 96), k++);
  const double fx = 320 / std::tan(48.8 * kDeg / 2);
  const double e1 = -std::atan(120 / fx);
  EXPECT_NEAR(moving.pan_rate, 3.0 * e1 + 0.5 * (e1 - kPanError) / 0.04, 1e-9);
}

TEST(ControlDynamic, PanTiltRateAndAccelerationLimitsClampTheNextCommand) {
  auto h = Harness::node("pan_tilt_pd", pd_params());
  int k = 0;
  command<PanTiltCommand>(h, "target", face_at(420, 96), k++);
  ASSERT_EQ(h.set_param("max_pan_rate", 0.1), "");
  EXPECT_NEAR(command<PanTiltCommand>(h, "target", face_at(420, 96), k++).pan_rate, -0.1, 1e-12);
  // Acceleration limit: the step back to the full command is at most 0.5 rad/s^2 * 40 ms.
  ASSERT_EQ(h.set_param("max_pan_rate", 100.0), "");
  ASSERT_EQ(h.set_param("max_pan_accel", 0.5), "");
  EXPECT_NEAR(command<PanTiltCommand>(h, "target", face_at(420, 96), k++).pan_rate,
              -0.1 - 0.5 * 0.04, 1e-12);
}

TEST(ControlDynamic, PanTiltChangeAppliesOnTopOfTheGainsFile) {
  const std::string file = tether_test::scratch_path("ctl_dyn_gains.yaml");
  std::ofstream(file) << "pan: {kp: 0.5, kd: 0}\ntilt: {kp: 0, kd: 0}\n";
  ParamMap p = pd_params();
  p["gains_file"] = file;
  p["kd_pan"] = 9.0;  // overridden by the file's kd 0, also after kp changes
  auto h = Harness::node("pan_tilt_pd", p);
  int k = 0;
  EXPECT_NEAR(command<PanTiltCommand>(h, "target", face_at(420, 96), k++).pan_rate,
              0.5 * kPanError, 1e-12);
  ASSERT_EQ(h.set_param("kp_pan", 1.0), "");
  const double fx = 320 / std::tan(48.8 * kDeg / 2);
  EXPECT_NEAR(command<PanTiltCommand>(h, "target", face_at(440, 96), k++).pan_rate,
              -std::atan(120 / fx), 1e-12);  // kp 1, still no derivative
}

TEST(ControlDynamic, BaseRotationGainsAndLimitFollowChanges) {
  auto h = Harness::node("base_rotation", {{"kp", 1.0}, {"ki", 0.0}, {"max_angular", 10.0},
                                           {"max_angular_accel", 1e4}, {"deadband_deg", 0.0}});
  int k = 0;
  EXPECT_NEAR(command<VelocityCommand>(h, "pan", head_at(0.3), k++).angular, 0.3, 1e-12);
  ASSERT_EQ(h.set_param("kp", 2.0), "");
  EXPECT_NEAR(command<VelocityCommand>(h, "pan", head_at(0.3), k++).angular, 0.6, 1e-12);
  ASSERT_EQ(h.set_param("ki", 1.0), "");  // the integral starts from the change on
  EXPECT_NEAR(command<VelocityCommand>(h, "pan", head_at(0.3), k++).angular,
              0.6 + 1.0 * 0.3 * 0.04, 1e-12);
  ASSERT_EQ(h.set_param("max_angular", 0.2), "");
  EXPECT_NEAR(command<VelocityCommand>(h, "pan", head_at(0.3), k++).angular, 0.2, 1e-12);
  ASSERT_EQ(h.set_param("deadband_deg", 20.0), "");  // 0.3 rad = 17 deg: inside it
  EXPECT_NEAR(command<VelocityCommand>(h, "pan", head_at(0.3), k++).angular,
              1.0 * 2 * 0.3 * 0.04, 1e-12);  // the integral alone
}

TEST(ControlDynamic, FaceAreaSpeedGainAndSpeedLimitFollowChanges) {
  // ref 400, face 100: twice as far, relative distance error sqrt(4) - 1 = 1.
  auto h = Harness::node("face_area_speed", {{"kp", 0.1}, {"ki", 0.0}, {"ref_area", 400.0},
                                             {"max_linear", 10.0}, {"max_linear_accel", 1e4},
                                             {"deadband", 0.0}});
  int k = 0;
  EXPECT_NEAR(command<VelocityCommand>(h, "target", face_at(320, 96, 100), k++).linear, 0.1,
              1e-12);
  ASSERT_EQ(h.set_param("kp", 0.3), "");
  EXPECT_NEAR(command<VelocityCommand>(h, "target", face_at(320, 96, 100), k++).linear, 0.3,
              1e-12);
  ASSERT_EQ(h.set_param("max_linear", 0.25), "");
  EXPECT_NEAR(command<VelocityCommand>(h, "target", face_at(320, 96, 100), k++).linear, 0.25,
              1e-12);
  ASSERT_EQ(h.set_param("max_linear_accel", 1.0), "");
  ASSERT_EQ(h.set_param("kp", 0.0), "");  // asks for 0: decelerates at 1 m/s^2
  EXPECT_NEAR(command<VelocityCommand>(h, "target", face_at(320, 96, 100), k++).linear,
              0.25 - 0.04, 1e-12);
}

TEST(ControlDynamic, BadValuesGetTheGraphFileErrorAndKeepTheOldOne) {
  auto h = Harness::node("pan_tilt_pd", pd_params());
  const std::regex located(R"(ctl\.yaml:5:\d+: )");
  for (const auto& [param, bad] : std::vector<std::pair<std::string, std::string>>{
           {"max_pan_rate", "-1"}, {"kp_pan", "fast"}, {"kp_pan", ".nan"},
           {"max_tilt_accel", "[1, 2]"}}) {
    const Diagnostics d = check("pan_tilt_pd", "target", param + ": " + bad);
    ASSERT_EQ(d.items().size(), 1u) << d.format();
    EXPECT_TRUE(std::regex_search(d.format(), located)) << d.format();
    EXPECT_EQ(h.set_param(param, ConfigValue::parse_yaml(bad)), d.items()[0].message);
  }
  EXPECT_NE(h.set_param("mode", "position").find("cannot change while the graph runs"),
            std::string::npos);
  EXPECT_NEAR(command<PanTiltCommand>(h, "target", face_at(420, 96), 0).pan_rate,
              1.5 * kPanError, 1e-12);

  const Diagnostics d = check("base_rotation", "pan", "max_angular_accel: -0.5");
  ASSERT_EQ(d.items().size(), 1u) << d.format();
  auto rot = Harness::node("base_rotation");
  EXPECT_EQ(rot.set_param("max_angular_accel", -0.5), d.items()[0].message);
  EXPECT_NE(d.items()[0].message.find("out of range (minimum 0)"), std::string::npos);
}

TEST(ControlDynamic, GainsFilesAreCheckedWithTheGraph) {
  const std::string file = tether_test::scratch_path("ctl_dyn_bad_gains.yaml");
  std::ofstream(file) << "pan: {kp: .nan, kd: 0}\ntilt: {kp: 1, kd: 0}\n";
  std::string err = check("pan_tilt_pd", "target", "gains_file: " + file).format();
  EXPECT_NE(err.find("ctl.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find(file + ":1:11: 'pan.kp' must be finite"), std::string::npos) << err;
  std::ofstream(file) << "speed: {kp: 1, ki: 0}\n";
  err = check("base_rotation", "pan", "gains_file: " + file).format();
  EXPECT_NE(err.find("base_rotation needs the 'rotation: {kp, ki}' section"), std::string::npos)
      << err;
  EXPECT_EQ(check("face_area_speed", "target", "gains_file: " + file).format(), "");
}
