// sim_score's bookkeeping on hand-made runs whose figures are known.
#include <gtest/gtest.h>

#include <cmath>

#include "follow_score.hpp"

using namespace tether::sim;

namespace {

// The person walks along +x at 1 m/s; the robot keeps `gap` m behind and `side` m aside.
ScoreFrame frame(double t, bool tracked, double gap = 1.5, double side = 0, double walk_until = 1e9) {
  ScoreFrame f;
  f.t_s = t;
  double walked = std::min(t, walk_until);
  f.person_x = walked, f.person_y = 0;
  f.robot_x = walked - gap, f.robot_y = side;
  f.walked_m = walked;
  f.person_done = t >= walk_until;
  f.tracked = tracked;
  return f;
}

constexpr double kDt = 0.1;

}  // namespace

TEST(FollowScore, AWholeWalkFollowedAtTheSetDistanceIsASuccessWithNoError) {
  FollowScore s({1.5, 3.0});
  for (int k = 0; k <= 700; ++k) s.add(frame(k * kDt, true, 1.5, 0, 60));
  auto r = s.summary();
  EXPECT_EQ(r.ended, "success");
  EXPECT_NEAR(r.followed_m, 60, 1e-9);
  EXPECT_NEAR(r.distance_error_mean_m, 0, 1e-9);
  EXPECT_FALSE(r.replication_error_max_m.has_value());
  EXPECT_EQ(r.frames, 701);
}

TEST(FollowScore, DistanceErrorIsMeanAndMaxOfTheTrackedFrames) {
  FollowScore s({1.5, 3.0});
  for (int k = 0; k < 100; ++k) s.add(frame(k * kDt, true, k < 50 ? 1.7 : 1.4));
  s.add(frame(100 * kDt, false, 5.0));  // not tracked: not counted
  for (int k = 101; k < 110; ++k) s.add(frame(k * kDt, true, 1.4));
  auto r = s.summary();
  EXPECT_NEAR(r.distance_error_mean_m, (50 * 0.2 + 59 * 0.1) / 109, 1e-9);
  EXPECT_NEAR(r.distance_error_max_m, 0.2, 1e-9);
  EXPECT_EQ(r.ended, "stopped");  // the person had not finished
}

TEST(FollowScore, ALossNotRecoveredEndsFollowingWhereThePersonWasLastTracked) {
  FollowScore s({1.5, 3.0});
  for (int k = 0; k <= 400; ++k) s.add(frame(k * kDt, k * kDt <= 30.0));
  auto r = s.summary();
  EXPECT_EQ(r.ended, "lost");
  EXPECT_NEAR(r.followed_m, 30.0, 1e-6);
  ASSERT_TRUE(r.lost_at_s.has_value());
  EXPECT_NEAR(*r.lost_at_s, 30.1, 1e-6);
}

TEST(FollowScore, AShortGapThatIsRecoveredIsNotALoss) {
  FollowScore s({1.5, 3.0});
  for (int k = 0; k <= 600; ++k) s.add(frame(k * kDt, !(k > 200 && k < 260), 1.5, 0, 50));
  auto r = s.summary();
  EXPECT_EQ(r.ended, "success");
  EXPECT_NEAR(r.followed_m, 50, 1e-9);
}

TEST(FollowScore, AnUntrackedEndShorterThanTheLimitIsNotALossButGivingUpIs) {
  {
    FollowScore s({1.5, 3.0});
    for (int k = 0; k <= 100; ++k) s.add(frame(k * kDt, k < 90));  // 1 s untracked at the end
    EXPECT_EQ(s.summary().ended, "stopped");
  }
  FollowScore s({1.5, 3.0});
  for (int k = 0; k <= 100; ++k) {
    auto f = frame(k * kDt, k < 90);
    f.follower_gave_up = k > 95;
    s.add(f);
  }
  auto r = s.summary();
  EXPECT_EQ(r.ended, "lost");
  EXPECT_NEAR(r.followed_m, 8.9, 1e-6);
}

TEST(FollowScore, ReplicationErrorIsTheRobotsLargestDistanceFromThePersonsPath) {
  FollowScore s({1.5, 3.0});
  // Replicating 0.25 m to the side of the path the person walked, then 0.1 m.
  for (int k = 0; k <= 200; ++k) {
    auto f = frame(k * kDt, k < 100, 1.5, k < 150 ? 0.25 : 0.1);
    f.replicating = k >= 100;
    s.add(f);
  }
  auto r = s.summary();
  ASSERT_TRUE(r.replication_error_max_m.has_value());
  EXPECT_NEAR(*r.replication_error_max_m, 0.25, 1e-9);
  EXPECT_NEAR(s.distance_to_path(3.0, 0.4, 200), 0.4, 1e-9);
}

TEST(FollowScore, AnEmptyRunIsStopped) {
  FollowScore s;
  EXPECT_EQ(s.summary().ended, "stopped");
  EXPECT_EQ(s.summary().frames, 0);
}
