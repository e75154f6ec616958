// The example plugin's test: its node in tether's own runner, fed from the test.
#include <gtest/gtest.h>
#include <tether/testing.hpp>
#include <tether/types.hpp>

using tether::testing::Harness;

tether::Image grey(int level) {
  tether::Image img;
  img.pixels = cv::Mat(4, 4, CV_8UC3, cv::Scalar::all(level));
  return img;
}

TEST(ImageBrightness, ForwardsOnlyBrightEnoughFrames) {
  auto h = Harness::node("image_brightness", {{"min_level", 50}});
  h.feed("image", grey(20), 1'000);
  h.feed("image", grey(80), 2'000);
  ASSERT_TRUE(h.run());
  auto kept = h.outputs<tether::Image>("image");
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].stamp_ns, 2'000);  // forwarded: same packet, same stamp
  EXPECT_EQ(kept[0]->pixels.at<cv::Vec3b>(0, 0)[0], 80);
}

TEST(ImageBrightness, MinLevelChangesWhileRunning) {
  auto h = Harness::node("image_brightness");  // default 40
  h.feed("image", grey(30), 1);
  h.run();
  EXPECT_EQ(h.set_param("min_level", 10), "");  // applied before the next message
  EXPECT_EQ(h.set_param("min_level", 300),
            "node 'node': parameter 'min_level' value 300 is out of range [0, 255]");
  h.feed("image", grey(30), 2);
  h.run();
  auto kept = h.outputs<tether::Image>("image");
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_EQ(kept[0].stamp_ns, 2);
}

TEST(ImageBrightness, BadParameterIsRefusedLikeInAGraphFile) {
  EXPECT_THROW(Harness::node("image_brightness", {{"min_level", "dark"}}), std::invalid_argument);
}
