// colour_person_detector's dynamic tuning (tether/testing.hpp harness): thresholds, the
// achromatic bounds and the selection rule changed between two frames change what the next
// frame detects (tables and LUT rebuilt), a run-time threshold replaces a model file's own,
// and bad values, in the graph or in a model file, are refused with the graph file's words.
#include <gtest/gtest.h>
#include <tether/graph.hpp>
#include <tether/plugin.hpp>
#include <tether/registry.hpp>
#include <tether/testing.hpp>
#include <tether/types.hpp>

#include <algorithm>
#include <fstream>
#include <regex>

#include "model_fitting.hpp"
#include "scratch.hpp"
#include "synthetic_scene.hpp"

using namespace tether;
using tether::testing::Harness;

namespace {

/// An Image source for graphs that are only checked, never run.
class NoFrames : public Node {
 public:
  void declare(Spec& s) override { out_ = s.output<Image>("image", "nothing"); }
  void process(Context& ctx) override { ctx.finish(); }

 private:
  Output<Image> out_;
};

}  // namespace

TETHER_PLUGIN(NoFrames, "colour_dyn_no_frames")

namespace {

const cv::Size kSize(160, 120);
const cv::Point2d kHead(80, 40);
constexpr int kRadius = 6;

Image frame(uint64_t seed) {
  Image img;
  img.pixels = ttest::person_frame(kSize, kHead, kRadius, {}, seed);
  return img;
}

std::vector<double> init_box() {
  const cv::Rect2d b = ttest::person_box(kHead, kRadius);
  return {b.x, b.y, b.width, b.height};
}

/// Detects frame k (seeded by k) and returns the target.
Target detect(Harness& h, int k) {
  h.feed("image", frame(10 + k), k * 40'000'000LL);
  EXPECT_TRUE(h.run()) << h.error();
  const auto t = h.outputs<Target>("target");
  EXPECT_FALSE(t.empty());
  return t.empty() ? Target{} : *t.back();
}

/// `tether check` on one colour_person_detector named "node" with `params_yaml`.
Diagnostics check(const std::string& params_yaml) {
  PluginRegistry::global().load_default();
  const std::string yaml = "nodes:\n"
                           "  src: {plugin: colour_dyn_no_frames}\n"
                           "  node:\n"
                           "    plugin: colour_person_detector\n"
                           "    params: {" + params_yaml + "}\n"
                           "edges:\n"
                           "  - src.image -> node.image\n";
  Diagnostics d;
  GraphDesc g = load_graph_string(yaml, "det.yaml", d);
  if (d.ok()) build_graph(g, PluginRegistry::global(), d);
  return d;
}

/// A model file fitted on frame 0, its pair calibrated with `face_threshold` (0: none).
std::string model_file(const std::string& name, double face_threshold) {
  tether::colour::ColourModelSet set;
  set.pairs.push_back(tether::colour::fit_models_from_box(
      frame(10).pixels, ttest::person_box(kHead, kRadius)));
  set.pairs[0].face_threshold = face_threshold;
  const std::string path = tether_test::scratch_path(name);
  set.save_yaml(path);
  return path;
}

}  // namespace

TEST(ColourDynamic, DetectorTuningIsDynamic) {
  auto h = Harness::node("colour_person_detector", {{"init_box", init_box()}});
  for (const char* name :
       {"face_threshold", "shirt_threshold", "intensity_low", "intensity_high", "saturation_min",
        "min_face_area", "face_area_min_ratio", "face_area_max_ratio", "shirt_area_min_ratio",
        "shirt_area_max_ratio", "max_dilations", "min_window"}) {
    bool found = false;
    for (const auto& p : h.params())
      if (p.spec.name == name) {
        found = true;
        EXPECT_TRUE(p.spec.dynamic) << name;
      }
    EXPECT_TRUE(found) << name;
  }
  for (const auto& p : h.params())
    if (p.spec.name == "model_file" || p.spec.name == "init_box" || p.spec.name == "lighting")
      EXPECT_FALSE(p.spec.dynamic) << p.spec.name;
}

TEST(ColourDynamic, ThresholdChangeChangesTheNextDetection) {
  auto h = Harness::node("colour_person_detector",
                         {{"init_box", init_box()}, {"adapt", false}});
  const Target before = detect(h, 0);
  ASSERT_TRUE(before.present);
  EXPECT_NEAR(before.center.x, kHead.x, 1.5);
  ASSERT_EQ(h.set_param("face_threshold", 0.999), "");
  const Target strict = detect(h, 1);
  EXPECT_TRUE(!strict.present || strict.area < 0.5 * before.area)
      << "present " << strict.present << ", area " << strict.area << " (was " << before.area
      << ")";
  ASSERT_EQ(h.set_param("face_threshold", 0.1), "");
  const Target again = detect(h, 2);
  ASSERT_TRUE(again.present);
  EXPECT_NEAR(again.area, before.area, 0.2 * before.area);
}

TEST(ColourDynamic, AchromaticBoundChangeRebuildsTheLut) {
  auto h = Harness::node("colour_person_detector",
                         {{"init_box", init_box()}, {"adapt", false}});
  ASSERT_TRUE(detect(h, 0).present);
  ASSERT_EQ(h.set_param("intensity_high", 1.0), "");  // every pixel achromatic
  EXPECT_FALSE(detect(h, 1).present);
  ASSERT_EQ(h.set_param("intensity_high", 95.0), "");
  EXPECT_TRUE(detect(h, 2).present);
}

TEST(ColourDynamic, SelectionRuleChangeAppliesToTheNextFrame) {
  auto h = Harness::node("colour_person_detector",
                         {{"init_box", init_box()}, {"adapt", false}});
  const Target t = detect(h, 0);
  ASSERT_TRUE(t.present);
  ASSERT_EQ(h.set_param("min_face_area", 10 * t.area), "");
  EXPECT_FALSE(detect(h, 1).present);
  ASSERT_EQ(h.set_param("min_face_area", 4.0), "");
  EXPECT_TRUE(detect(h, 2).present);
}

// At start a model pair's calibrated threshold wins over the parameter (as before); a
// threshold set while running replaces it.
TEST(ColourDynamic, RunTimeThresholdReplacesTheModelFilesOwn) {
  const std::string file = model_file("colour_dyn_strict.yaml", 0.999);
  auto strict = Harness::node("colour_person_detector",
                              {{"model_file", file}, {"adapt", false}});
  auto plain = Harness::node("colour_person_detector",
                             {{"model_file", model_file("colour_dyn_plain.yaml", 0)},
                              {"adapt", false}});
  const Target reference = detect(plain, 0);
  ASSERT_TRUE(reference.present);
  const Target calibrated = detect(strict, 0);
  EXPECT_TRUE(!calibrated.present || calibrated.area < 0.5 * reference.area);
  ASSERT_EQ(strict.set_param("face_threshold", 0.1), "");  // the default value, set anew
  const Target tuned = detect(strict, 1);
  ASSERT_TRUE(tuned.present);
  EXPECT_NEAR(tuned.area, reference.area, 0.2 * reference.area);
}

TEST(ColourDynamic, BadValuesGetTheGraphFileError) {
  auto h = Harness::node("colour_person_detector", {{"init_box", init_box()}});
  const std::regex located(R"(det\.yaml:5:\d+: )");
  for (const auto& [param, bad] : std::vector<std::pair<std::string, std::string>>{
           {"face_threshold", "1.5"}, {"shirt_threshold", "0"}, {"intensity_low", ".nan"},
           {"max_dilations", "2.5"}, {"min_window", "0"}}) {
    const Diagnostics d = check(param + ": " + bad);
    ASSERT_EQ(d.items().size(), 1u) << d.format();
    EXPECT_TRUE(std::regex_search(d.format(), located)) << d.format();
    EXPECT_EQ(h.set_param(param, ConfigValue::parse_yaml(bad)), d.items()[0].message);
  }
  EXPECT_NE(h.set_param("lighting", "interior").find("cannot change while the graph runs"),
            std::string::npos);
  EXPECT_TRUE(detect(h, 0).present);  // nothing refused reached the detector
}

TEST(ColourDynamic, ModelFileThresholdsAreCheckedAsTheParameters) {
  const std::string file = model_file("colour_dyn_bad.yaml", 0.5);
  std::string text = tether_test::slurp(file);
  const auto at = text.find("face_threshold: 0.5");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 19, "face_threshold: 0.0005");
  std::ofstream(file) << text;
  int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + at, '\n'));
  const std::string err = check("model_file: " + file).format();
  EXPECT_NE(err.find("det.yaml:"), std::string::npos) << err;
  EXPECT_NE(err.find(file + ":" + std::to_string(line) + ":"), std::string::npos) << err;
  EXPECT_NE(err.find("'face_threshold' value 0.0005 is out of range [0.001, 0.999]"),
            std::string::npos)
      << err;
  const std::string missing = check("model_file: /nonexistent/colour.yaml").format();
  EXPECT_NE(missing.find("/nonexistent/colour.yaml: cannot open colour model file"),
            std::string::npos)
      << missing;
  EXPECT_EQ(check("model_file: " + model_file("colour_dyn_ok.yaml", 0.2)).format(), "");
}
