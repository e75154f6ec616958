// The built-in page in a real browser (page_check.js: Debian's headless Chromium driven by
// puppeteer-core) against a running `tether run --live` graph.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "live_process.hpp"

using nlohmann::json;

TEST(LivePage, ShowsTheGraphAnImageAndChangesParameters) {
  const std::string why = live_test::missing_tool(true);
  if (!why.empty()) GTEST_SKIP() << why;
  ASSERT_EQ(live_test::npm_ready(), "");
  const std::string chromium = tether_test::sh("command -v chromium").out;
  live_test::TetherProcess tether("tests/live/live_test_graph.yaml --live 0");
  ASSERT_FALSE(tether.url().empty()) << tether.log();
  const auto s = live_test::node("page_check.js", tether.url() + " " +
                                                      chromium.substr(0, chromium.find('\n')));
  std::string text = s.out;
  while (!text.empty() && text.back() == '\n') text.pop_back();
  json r;
  try {
    r = json::parse(text.substr(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1));
  } catch (const json::exception&) {
    FAIL() << "no JSON report from page_check.js:\n" << s.out;
  }
  ASSERT_TRUE(r["errors"].empty()) << r.dump(2) << "\n" << tether.log();
  EXPECT_TRUE(r["console"].empty()) << r["console"].dump(2);

  // The node list and the picture of the graph, with live figures.
  const json nodes = {"frames", "det", "kf", "head", "head_sink", "target_sink"};
  EXPECT_EQ(r["nodes"], nodes);
  EXPECT_EQ(r["svgNodes"], nodes);
  EXPECT_EQ(r["svgEdges"], 7);
  EXPECT_NEAR(r["framesRate"].get<double>(), 15, 4);
  EXPECT_NE(r["graphRateText"].get<std::string>().find("Hz"), std::string::npos);
  EXPECT_NE(r["edgeLabel"].get<std::string>().find("/8"), std::string::npos);  // depth/of

  // An image, with the track and the search window drawn.
  EXPECT_NE(r["imageInfo"].get<std::string>().find("/frames/image: 320×240 jpeg"), std::string::npos)
      << r["imageInfo"];
  EXPECT_EQ(r["imageSize"], json({320, 240}));
  const auto& drawn = r["drawn"];
  EXPECT_NE(std::find(drawn.begin(), drawn.end(), "/kf/target"), drawn.end()) << drawn;
  EXPECT_NE(std::find(drawn.begin(), drawn.end(), "/kf/window"), drawn.end()) << drawn;
  EXPECT_GT(r["overlayPixels"].get<int>(), 100);

  // Parameters changed on the page are in the graph; a refused one shows its error.
  EXPECT_EQ(r["fieldReadback"], 4.25);
  EXPECT_GT(r["sliderValue"].get<double>(), r["sliderBefore"].get<double>());
  EXPECT_EQ(r["sliderReadback"], r["sliderValue"]);
  EXPECT_EQ(r["refusedText"], "node 'kf': parameter 'window_scale' value 50 is out of range [1, 20]");
  EXPECT_EQ(r["afterRefusal"], 4.25);
  EXPECT_EQ(r["fieldAfterRefusal"], 4.25);  // the field shows the value in force again
  EXPECT_EQ(r["staticEditable"], 0);
  EXPECT_EQ(r["staticText"], "320");
  EXPECT_EQ(r["rangeText"], "[1, 20], default 2");
  EXPECT_EQ(r["docText"], "search window = person box times this factor");
  EXPECT_EQ(tether.stop(), 130);
}
