// The colour pipeline as plugins in graphs: source -> colour_person_detector -> kalman_cv with
// the predicted window fed back on a delayed edge, on the OTB Crossing sequence and on the
// sample video; and the node's errors for bad parameters and images.
#include <gtest/gtest.h>

#include <tether/graph.hpp>
#include <tether/plugin.hpp>
#include <tether/runtime.hpp>
#include <tether/types.hpp>

#include "graph_run.hpp"

using namespace tether;

namespace {

struct Record {
  std::vector<Target> targets;
  std::vector<GroundTruth> truths;
};
Record& rec() {
  static Record r;
  return r;
}

class RecordTargetTruth : public Node {
 public:
  void declare(Spec& s) override {
    target_ = s.input<Target>("target", "tracked target");
    truth_ = s.input<GroundTruth>("truth", "ground truth").optional();
  }
  void process(Context& ctx) override {
    rec().targets.push_back(*ctx.get(target_));
    if (auto t = ctx.get(truth_)) rec().truths.push_back(*t);
  }
  Input<Target> target_;
  Input<GroundTruth> truth_;
};

class GreyImages : public Node {
 public:
  void declare(Spec& s) override {
    out_ = s.output<Image>("image", "mono8 frames");
    s.param("channels", 1, "channels").range(1, 4);
  }
  void start(const Params& p) override { channels_ = p.get<int>("channels"); }
  void process(Context& ctx) override {
    if (sent_++ == 2) return ctx.finish();
    Image img;
    img.pixels = cv::Mat(48, 64, CV_8UC(channels_), cv::Scalar::all(90));
    ctx.set_stamp(sent_ * 1000);
    ctx.send(out_, std::move(img));
  }
  Output<Image> out_;
  int channels_ = 1, sent_ = 0;
};

}  // namespace

TETHER_PLUGIN(RecordTargetTruth, "test_record_target_truth")
TETHER_PLUGIN(GreyImages, "test_grey_images")

namespace {

RunResult run(GraphDesc& g) {
  rec() = {};
  return tether_test::run_deterministic(g);
}

void add_tracker(GraphDesc& g, const std::string& source) {
  // Walking people move slowly in the image: low process noise and a window of the person box
  // times two plus one predicted sigma keep the search on them.
  auto& kf = g.add_node("kf", "kalman_cv");
  kf.params["max_misses"] = tether::ConfigValue(5);
  kf.params["q"] = tether::ConfigValue::parse_yaml("[100, 100]");
  kf.params["window_sigma"] = tether::ConfigValue(1.0);
  g.add_edge(source + ".image", "det.image");
  g.add_edge("det.target", "kf.measurement");
  g.add_edge("kf.window", "det.window").delayed = true;
  g.add_node("rec", "test_record_target_truth");
  g.add_edge("kf.target", "rec.target");
}

}  // namespace

TEST(ColourGraph, TracksThePedestrianOfCrossingWithTheKalmanWindow) {
  GraphDesc g;
  g.add_node("src", "otb_source").params["path"] = tether::ConfigValue(TETHER_SHARED_DATA "/otb/Crossing");
  g.add_node("det", "colour_person_detector").params["init_box"] = tether::ConfigValue::parse_yaml("[205, 151, 17, 50]");
  add_tracker(g, "src");
  g.add_edge("src.truth", "rec.truth");
  const RunResult r = run(g);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(rec().targets.size(), 120u);
  ASSERT_EQ(rec().truths.size(), 120u);
  int near = 0, present = 0;
  for (size_t i = 0; i < 120; ++i) {
    const Target& t = rec().targets[i];
    const cv::Rect2d& b = rec().truths[i].box;
    if (!t.present) continue;
    ++present;
    near += cv::Rect2d(b.x - 10, b.y - 10, b.width + 20, b.height + 20).contains(t.center);
  }
  std::cout << "Crossing through the graph: target present in " << present << "/120 frames, within "
            << "10 px of the truth box in " << near << "\n";
  EXPECT_GE(present, 80);
  EXPECT_GE(near, 55);
}

TEST(ColourGraph, RunsOnTheSampleVideo) {
  GraphDesc g;
  auto& src = g.add_node("src", "video_source");
  src.params["path"] = tether::ConfigValue(TETHER_SHARED_DATA "/video/vtest.avi");
  src.params["max_frames"] = tether::ConfigValue(40);
  src.params["realtime"] = tether::ConfigValue(false);
  // The walker facing the camera in the first frame: face, black shirt... the detector's
  // shirt model is whatever the torso part of this box holds.
  g.add_node("det", "colour_person_detector").params["init_box"] = tether::ConfigValue::parse_yaml("[500, 157, 30, 75]");
  add_tracker(g, "src");
  const RunResult r = run(g);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(rec().targets.size(), 40u);
  int present = 0;
  double max_jump = 0;
  cv::Point2d last(-1, -1);
  for (const Target& t : rec().targets) {
    if (!t.present) continue;
    ++present;
    if (last.x >= 0) max_jump = std::max(max_jump, cv::norm(t.center - last));
    last = t.center;
  }
  std::cout << "vtest.avi: target present in " << present << "/40 frames, largest jump "
            << max_jump << " px\n";
  EXPECT_GE(present, 20);
  EXPECT_TRUE(rec().targets[0].present);
  EXPECT_NEAR(rec().targets[0].center.x, 515, 15);
  EXPECT_LT(max_jump, 40);  // the filtered track follows one walker, it does not hop
}

TEST(ColourGraph, MissingModelFileNamesNodeAndFile) {
  GraphDesc g;
  g.add_node("src", "test_grey_images");
  g.add_node("det", "colour_person_detector").params["model_file"] = tether::ConfigValue("/nonexistent/models.yaml");
  g.add_edge("src.image", "det.image");
  const RunResult r = run(g);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("det"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("/nonexistent/models.yaml"), std::string::npos) << r.error;
}

TEST(ColourGraph, NeedsAModelOrABox) {
  GraphDesc g;
  g.add_node("src", "test_grey_images");
  g.add_node("det", "colour_person_detector");
  g.add_edge("src.image", "det.image");
  const RunResult r = run(g);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("init_box"), std::string::npos) << r.error;
}

TEST(ColourGraph, WrongChannelCountIsAClearError) {
  for (int channels : {1, 4}) {
    GraphDesc g;
    g.add_node("src", "test_grey_images").params["channels"] = tether::ConfigValue(channels);
    g.add_node("det", "colour_person_detector").params["init_box"] = tether::ConfigValue::parse_yaml("[10, 10, 20, 30]");
    g.add_edge("src.image", "det.image");
    const RunResult r = run(g);
    ASSERT_FALSE(r.ok);
    EXPECT_NE(r.error.find("bgr8"), std::string::npos) << r.error;
  }
}

TEST(ColourGraph, MalformedInitBoxIsRejected) {
  GraphDesc g;
  g.add_node("src", "test_grey_images");
  g.add_node("det", "colour_person_detector").params["init_box"] = tether::ConfigValue::parse_yaml("[10, 10, 20]");
  g.add_edge("src.image", "det.image");
  const RunResult r = run(g);
  ASSERT_FALSE(r.ok);
  EXPECT_NE(r.error.find("init_box"), std::string::npos) << r.error;
}
