// Weights trained on the training thread are swapped in while forward passes run on another:
// no pass may ever see a mix of old and new weights. Also built under ThreadSanitizer
// (scripts/check-sanitizers.sh).
#include <gtest/gtest.h>

#include <atomic>
#include <thread>

#include "online_net.hpp"

using namespace tether::cnn;

TEST(WeightSwap, ForwardPassesNeverSeeTornWeights) {
  NetConfig c;
  OnlineNet net(c);
  cv::RNG rng(5);
  TrainingSet set;
  for (int i = 0; i < 16; ++i) {
    cv::Mat p(c.patch_h, c.patch_w, CV_32FC3);
    rng.fill(p, cv::RNG::UNIFORM, -0.5, 0.5);
    set.patches.push_back(p);
    set.labels.push_back(i % 2);
  }
  cv::Mat region(64, 40, CV_32FC3);
  rng.fill(region, cv::RNG::UNIFORM, -0.5, 0.5);

  std::atomic<bool> done{false};
  std::atomic<int> passes{0}, torn{0}, changed{0};
  uint64_t first_version = snapshot_version(*net.current());
  uint64_t last_version = first_version;
  std::thread scorer([&] {
    // Swaps and scores as fast as it can while rounds publish new weights.
    while (!done.load()) {
      net.swap_in();
      auto w = net.current();
      const cv::Mat a = net.score(region, w);
      if (!snapshot_intact(*w)) ++torn;
      const cv::Mat b = net.score(region, w);  // the same weights give the same scores
      if (cv::norm(a, b, cv::NORM_INF) != 0) ++changed;
      if (snapshot_version(*w) < last_version) ++torn;  // never back to older weights
      last_version = snapshot_version(*w);
      ++passes;
    }
  });
  for (int round = 0; round < 20; ++round) {
    while (!net.submit(set, 3)) std::this_thread::yield();
    net.wait();
  }
  done = true;
  scorer.join();
  EXPECT_EQ(torn.load(), 0);
  EXPECT_EQ(changed.load(), 0);
  EXPECT_GT(passes.load(), 20);
  EXPECT_EQ(net.rounds_done(), 20);
  EXPECT_GT(last_version, first_version);  // swaps did happen under the passes
  // The trainer's own weights keep changing: a snapshot is a copy, not a view of them.
  auto before = net.published();
  ASSERT_TRUE(net.submit(set, 3));
  net.wait();
  EXPECT_TRUE(snapshot_intact(*before));
  EXPECT_NE(snapshot_version(*before), snapshot_version(*net.published()));
}
