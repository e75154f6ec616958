#include <gtest/gtest.h>

#include "test_nodes.hpp"
#include "tether/runtime.hpp"

using namespace tether;

TEST(Packet, SharesThePayloadAndChecksTypesByName) {
  auto img = std::make_shared<const Image>(Image{cv::Mat(480, 640, CV_8UC3), "bgr8", {}});
  Packet p = Packet::of<Image>(img, 42, 7);
  Packet copy = p;
  EXPECT_EQ(copy.raw(), img.get());
  EXPECT_EQ(img.use_count(), 3);
  EXPECT_EQ(std::string(p.type()), "Image");
  EXPECT_EQ(p.as<Image>()->pixels.data, img->pixels.data);
  EXPECT_THROW(p.as<Target>(), std::logic_error);
  Packet r = p.restamped(50, 8);
  EXPECT_EQ(r.raw(), p.raw());
  EXPECT_EQ(r.stamp_ns, 50);
  EXPECT_EQ(p.stamp_ns, 42);
  EXPECT_TRUE(Packet().empty());
}

namespace {
/// Keeps the image packets it receives, to compare their payload addresses.
class Keep : public Node {
 public:
  void declare(Spec& s) override { in_ = s.input<Image>("image", "frames"); }
  void process(Context& ctx) override { got.push_back(ctx.packet(in_)); }
  std::vector<Packet> got;
  Input<Image> in_;
};
class OneImage : public Node {
 public:
  void declare(Spec& s) override { out_ = s.output<Image>("image", "frame"); }
  void process(Context& ctx) override {
    auto img = std::make_shared<const Image>(Image{cv::Mat(480, 640, CV_8UC3), "bgr8", {}});
    sent = img.get();
    ctx.send(out_, img);
    ctx.finish();
  }
  const Image* sent = nullptr;
  Output<Image> out_;
};
}  // namespace
TETHER_PLUGIN(Keep, "t_keep_image")
TETHER_PLUGIN(OneImage, "t_one_image")

TEST(Packet, AnImageCrossesAChainWithoutACopy) {
  for (bool deterministic : {true, false}) {
    GraphDesc g;
    g.add_node("src", "t_one_image");
    g.add_node("a", "pass_through");
    g.add_node("b", "pass_through");
    g.add_node("k1", "t_keep_image");
    g.add_node("k2", "t_keep_image");
    g.add_edge("src.image", "a.in");
    g.add_edge("a.out", "b.in");
    g.add_edge("b.out", "k1.image");
    g.add_edge("a.out", "k2.image");  // fan-out shares too
    PluginRegistry::global().load_default();
    Diagnostics d;
    auto graph = build_graph(g, PluginRegistry::global(), d);
    ASSERT_NE(graph, nullptr) << d.format();
    Runtime rt(*graph);
    RunOptions o;
    o.deterministic = deterministic;
    ASSERT_TRUE(rt.run(o).ok);
    auto* src = dynamic_cast<OneImage*>(graph->node("src"));
    auto* k1 = dynamic_cast<Keep*>(graph->node("k1"));
    auto* k2 = dynamic_cast<Keep*>(graph->node("k2"));
    ASSERT_EQ(k1->got.size(), 1u);
    ASSERT_EQ(k2->got.size(), 1u);
    EXPECT_EQ(k1->got[0].raw(), src->sent);
    EXPECT_EQ(k2->got[0].raw(), src->sent);
    EXPECT_EQ(k1->got[0].seq, 0u);
  }
}
