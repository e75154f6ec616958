// The example plugin's test: its node in tether's own runner, fed from the test.
#include <gtest/gtest.h>
#include <tether/testing.hpp>
#include <tether/message_registry.hpp>
#include <tether/types.hpp>

#include "brightness_level.hpp"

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
  auto levels = h.outputs<acme::BrightnessLevel>("level");  // one per frame, kept or not
  ASSERT_EQ(levels.size(), 2u);
  EXPECT_DOUBLE_EQ(levels[0]->mean_level, 20);
  EXPECT_FALSE(levels[0]->kept);
  EXPECT_TRUE(levels[1]->kept);
}

// The package's message type has a JSON form in tether's registry: what makes mcap_recorder
// and the live view take it.
TEST(BrightnessLevel, RoundTripsThroughItsRegisteredJsonForm) {
  auto h = Harness::node("image_brightness");  // loads the plugin, which registers the type
  const tether::MessageType* t = tether::MessageRegistry::global().find("BrightnessLevel");
  ASSERT_NE(t, nullptr);
  ASSERT_TRUE(t->json);
  EXPECT_EQ(t->json->schema({}).name, "acme.BrightnessLevel");
  const auto p = tether::Packet::of(
      std::make_shared<const acme::BrightnessLevel>(acme::BrightnessLevel{62.5, true}),
      1'500'000'000);
  const std::string text = t->json->encode(p, {});
  EXPECT_EQ(text, R"({"kept":true,"mean_level":62.5,"timestamp":{"nsec":500000000,"sec":1}})");
  const tether::Packet back = t->json->decode(text, 7);
  EXPECT_EQ(back.stamp_ns, 7);
  EXPECT_DOUBLE_EQ(back.as<acme::BrightnessLevel>()->mean_level, 62.5);
  EXPECT_THROW(t->json->decode(R"({"mean_level": "dark"})", 0), tether::CodecError);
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
