// sim_world in tether's own runner: its ports and stamps, commands fed back moving the robot
// and the head, stereo and depth, the end of the run, errors, and bit-identical reruns.
#include <gtest/gtest.h>

#include <tether/sim_types.hpp>
#include <tether/testing.hpp>
#include <tether/types.hpp>

#include <cmath>
#include <cstring>

using tether::testing::Harness;

namespace {

const std::string kCorridor = std::string(TETHER_SOURCE_DIR) + "/graphs/sim/worlds/corridor.yaml";

Harness small(tether::testing::ParamMap extra = {}) {
  tether::testing::ParamMap p{{"world", kCorridor}, {"width", 96}, {"height", 72},
                              {"duration_s", 2.0}};
  for (const auto& [k, v] : extra) p[k] = v;
  return Harness::node("sim_world", p);
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

}  // namespace

TEST(SimWorldNode, SendsEveryStreamStampedWithSimTime) {
  auto h = small();
  ASSERT_TRUE(h.run()) << h.error();
  const auto images = h.outputs<tether::Image>("image");
  ASSERT_EQ(images.size(), 31u);  // 0 to 2 s at 15 fps
  EXPECT_EQ(h.outputs<tether::DepthImage>("depth").size(), 31u);
  EXPECT_EQ(h.outputs<tether::GroundTruth>("truth").size(), 31u);
  EXPECT_EQ(h.outputs<tether::OdometryPose>("odom").size(), 31u);
  EXPECT_EQ(h.outputs<tether::PanTiltCommand>("head").size(), 31u);
  EXPECT_EQ(h.outputs<tether::StereoPair>("pair").size(), 0u);  // stereo off
  const auto states = h.outputs<tether::sim::SimState>("state");
  ASSERT_EQ(states.size(), 31u);
  for (size_t k = 0; k < images.size(); ++k) {
    EXPECT_EQ(images[k].stamp_ns, 1'000'000'000 + static_cast<int64_t>(k) * 66'666'667);
    EXPECT_NEAR(states[k]->t_s, k / 15.0, 1e-8);
  }
  EXPECT_EQ(images[0]->encoding, "bgr8");
  EXPECT_EQ(images[0]->pixels.cols, 96);
  EXPECT_EQ(images[0]->camera.width, 96);
  EXPECT_NEAR(images[0]->camera.fx, 48 / std::tan(48.8 * M_PI / 360), 1e-9);
  EXPECT_EQ(states[0]->scenario, "corridor");
  ASSERT_EQ(states[0]->people.size(), 1u);
  EXPECT_TRUE(states[0]->people[0].target);
  EXPECT_NEAR(states[0]->people[0].x, 1.5, 1e-12);
  // The target stands 1.5 m ahead, in view: its box and face are in the image.
  const auto truth = h.outputs<tether::GroundTruth>("truth");
  EXPECT_TRUE(truth[0]->present);
  EXPECT_GT(truth[0]->area, 0);
  EXPECT_EQ(truth[0]->frame, 1);
  EXPECT_TRUE(states[0]->people[0].visible);
  h.finish();
}

TEST(SimWorldNode, CommandsMoveTheBaseAndTheHead) {
  auto h = small({{"duration_s", 3.0}});
  tether::VelocityCommand v{0.5, 0.2};
  tether::PanTiltCommand head;
  head.rates = true;
  head.pan_rate = 0.3;
  for (int k = 0; k < 46; ++k) {
    h.feed("cmd_vel", v, k);
    h.feed("head_cmd", head, k);
    h.step();
  }
  h.finish();
  const auto st = h.outputs<tether::sim::SimState>("state");
  const auto odom = h.outputs<tether::OdometryPose>("odom");
  const auto measured = h.outputs<tether::PanTiltCommand>("head");
  ASSERT_GE(st.size(), 40u);
  const auto& last = *st.back();
  EXPECT_GT(last.robot_x, 0.6);           // driving forward and turning left
  EXPECT_GT(last.robot_y, 0.05);
  EXPECT_GT(last.robot_theta, 0.2);
  EXPECT_NEAR(last.robot_linear, 0.5, 0.02);
  EXPECT_NEAR(odom.back()->x, last.robot_x, 1e-9);  // no odometry error configured
  EXPECT_NEAR(odom.back()->angular, 0.2, 0.01);
  EXPECT_NEAR(last.head_pan, 0.3 * (last.t_s - 0.12 - 0.1), 0.02);  // after the dead time
  EXPECT_FALSE(measured.back()->rates);
  EXPECT_NEAR(measured.back()->pan, last.head_pan, 0.002);  // in the head's steps
}

TEST(SimWorldNode, AbsoluteHeadAnglesAreTracked) {
  auto h = small({{"duration_s", 3.0}});
  tether::PanTiltCommand head;
  head.pan = -0.4;
  head.tilt = 0.1;
  for (int k = 0; k < 46; ++k) {
    h.feed("head_cmd", head, k);
    h.step();
  }
  h.finish();
  const auto st = h.outputs<tether::sim::SimState>("state");
  EXPECT_NEAR(st.back()->head_pan, -0.4, 0.01);
  EXPECT_NEAR(st.back()->head_tilt, 0.1, 0.01);
}

TEST(SimWorldNode, StereoPairAndTrueDepth) {
  auto h = small({{"stereo", true}, {"baseline", 0.2}, {"duration_s", 0.1}});
  ASSERT_TRUE(h.run()) << h.error();
  const auto pairs = h.outputs<tether::StereoPair>("pair");
  const auto images = h.outputs<tether::Image>("image");
  const auto depth = h.outputs<tether::DepthImage>("depth");
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_DOUBLE_EQ(pairs[0]->baseline_m, 0.2);
  EXPECT_TRUE(same(pairs[0]->left.pixels, images[0]->pixels));  // left = the mono view
  EXPECT_FALSE(same(pairs[0]->left.pixels, pairs[0]->right.pixels));
  EXPECT_EQ(pairs[0]->right.camera.fx, pairs[0]->left.camera.fx);
  EXPECT_EQ(depth[0]->depth.type(), CV_32FC1);
  // Column 10 on the horizon row sees the left wall (y = 1.2 m): z = 1.2 / |x_c|.
  const auto& cam = depth[0]->camera;
  EXPECT_NEAR(depth[0]->depth.at<float>(36, 10), 1.2 / std::abs((10 - cam.cx) / cam.fx), 1e-3);
  h.finish();
}

TEST(SimWorldNode, SameSeedAndCommandsGiveIdenticalBytes) {
  auto run = [](int64_t seed) {
    auto h = small({{"seed", seed}, {"odom_noise_linear", 0.01}, {"odom_scale_error", 0.02},
                    {"stereo", true}});
    for (int k = 0; k < 31; ++k) {
      h.feed("cmd_vel", tether::VelocityCommand{0.3 + 0.01 * k, 0.1 * std::sin(k)}, k);
      h.step();
    }
    h.finish();
    return h;
  };
  auto a = run(7), b = run(7), c = run(8);
  const auto ia = a.outputs<tether::Image>("image"), ib = b.outputs<tether::Image>("image"),
             ic = c.outputs<tether::Image>("image");
  const auto pa = a.outputs<tether::StereoPair>("pair"), pb = b.outputs<tether::StereoPair>("pair");
  const auto da = a.outputs<tether::DepthImage>("depth"), db = b.outputs<tether::DepthImage>("depth");
  const auto oa = a.outputs<tether::OdometryPose>("odom"), ob = b.outputs<tether::OdometryPose>("odom"),
             oc = c.outputs<tether::OdometryPose>("odom");
  ASSERT_EQ(ia.size(), ib.size());
  ASSERT_GT(ia.size(), 20u);
  for (size_t k = 0; k < ia.size(); ++k) {
    EXPECT_EQ(ia[k].stamp_ns, ib[k].stamp_ns);
    EXPECT_TRUE(same(ia[k]->pixels, ib[k]->pixels)) << k;
    EXPECT_TRUE(same(pa[k]->right.pixels, pb[k]->right.pixels)) << k;
    EXPECT_TRUE(same(da[k]->depth, db[k]->depth)) << k;
    EXPECT_EQ(std::memcmp(&*oa[k], &*ob[k], sizeof(tether::OdometryPose)), 0) << k;
  }
  EXPECT_FALSE(same(ia[5]->pixels, ic[5]->pixels));  // another seed: other camera noise
  EXPECT_NE(oa.back()->x, oc.back()->x);             // and other odometry noise
}

TEST(SimWorldNode, EndsAfterTheTargetsScript) {
  // corridor.yaml: the script ends at about 64 s; duration 0 runs it plus 3 s.
  auto h = small({{"duration_s", 0.0}, {"width", 16}, {"height", 16}});
  ASSERT_TRUE(h.run()) << h.error();
  const auto st = h.outputs<tether::sim::SimState>("state");
  ASSERT_FALSE(st.empty());
  EXPECT_TRUE(st.back()->target_done);
  EXPECT_GT(st.back()->target_walked_m, 60);
  EXPECT_LT(st.back()->t_s, 90);
}

TEST(SimWorldNode, MissingWorldFileIsAClearError) {
  auto h = Harness::node("sim_world", {{"world", "no/such.yaml"}});
  EXPECT_FALSE(h.run());
  EXPECT_NE(h.error().find("cannot read world file 'no/such.yaml'"), std::string::npos) << h.error();
}

TEST(SimWorldNode, NonFiniteCommandStopsTheRunNamingThePort) {
  auto h = small();
  h.feed("cmd_vel", tether::VelocityCommand{0.3, 0}, 0);
  h.step();
  h.feed("cmd_vel", tether::VelocityCommand{std::nan(""), 0}, 1);
  EXPECT_FALSE(h.run());
  EXPECT_NE(h.error().find("input 'cmd_vel' got a non-finite command (nan)"), std::string::npos)
      << h.error();
  auto g = small();
  tether::PanTiltCommand head;
  head.rates = true;
  head.tilt_rate = INFINITY;
  g.feed("head_cmd", head, 0);
  EXPECT_FALSE(g.run());
  EXPECT_NE(g.error().find("input 'head_cmd' got a non-finite command (inf)"), std::string::npos)
      << g.error();
}

TEST(SimWorldNode, BadParameterIsRefused) {
  EXPECT_THROW(Harness::node("sim_world", {{"fps", 0.0}}), std::invalid_argument);
  EXPECT_THROW(Harness::node("sim_world", {{"pan_tau", -1.0}}), std::invalid_argument);
}
