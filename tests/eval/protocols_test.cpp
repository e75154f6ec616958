// OTB's TRE start frames and SRE boxes (splitSeqTRE.m, shiftInitBB.m) against values worked
// out by hand, and the runs each protocol plans.
#include "protocols.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

using namespace tether::eval;

namespace {

std::vector<cv::Rect2d> boxes(size_t n, const cv::Rect2d& b = {10, 10, 20, 20}) {
  return std::vector<cv::Rect2d>(n, b);
}

}  // namespace

TEST(Tre, StartFramesOfAFullyAnnotatedSequence) {
  // 120 frames (OTB Crossing), all annotated. The last start leaves 20 frames: 1-based frame
  // 101 (E = 101). Starts are positions floor(1 + k * 101/19), k = 0..18, then 101:
  // 1, 6, 11, 16, 22, 27, 32, 38, 43, 48, 54, 59, 64, 70, 75, 80, 86, 91, 96, 101 (1-based).
  const std::vector<size_t> expected{0,  5,  10, 15, 21, 26, 31, 37, 42, 47,
                                     53, 58, 63, 69, 74, 79, 85, 90, 95, 100};
  EXPECT_EQ(tre_start_frames(boxes(120), std::vector<bool>(120, true), 120), expected);
}

TEST(Tre, StartFramesSkipUnannotatedFramesAndBoxesOutsideTheImage) {
  // 30 frames; frames 0 and 1 have no box, frame 2's box starts left of the image (OTB: 1-based
  // x <= 0). Candidates: frames 3..29; the last that leaves 20 frames is frame 10, the 8th
  // candidate (E = 8). floor(1 : 8/19 : 8) = 1 1 1 2 2 3 3 3 4 4 5 5 6 6 6 7 7 (17 values: the
  // 18th, 8.16, is past E), then 8: positions map to frames 3 + position - 1.
  auto truth = boxes(30);
  std::vector<bool> has(30, true);
  has[0] = has[1] = false;
  truth[2].x = -3;
  const std::vector<size_t> expected{3, 3, 3, 4, 4, 5, 5, 5, 6, 6, 7, 7, 8, 8, 8, 9, 9, 10};
  EXPECT_EQ(tre_start_frames(truth, has, 30), expected);
}

TEST(Tre, ShortSequencesStartOnceAndUnannotatedOnesNever) {
  EXPECT_EQ(tre_start_frames(boxes(12), std::vector<bool>(12, true), 12), std::vector<size_t>{0});
  std::vector<bool> none(40, false);
  EXPECT_TRUE(tre_start_frames(boxes(40), none, 40).empty());
  // A box with x = -1 in 0-based pixels is OTB's x = 0: not a start either.
  auto truth = boxes(40);
  truth[0].x = -1;
  EXPECT_EQ(tre_start_frames(truth, std::vector<bool>(40, true), 40).front(), 1u);
}

TEST(Sre, TwelveBoxesOfAnEvenBox) {
  // 40x80 box: shifts by round(4) = 4 px in x and round(8) = 8 px in y; scalings about the
  // centre (120, 90).
  const auto b = sre_boxes({100, 50, 40, 80}, {320, 240});
  ASSERT_EQ(b.size(), 12u);
  const std::vector<std::pair<std::string, cv::Rect2d>> expected{
      {"left", {96, 50, 40, 80}},       {"right", {104, 50, 40, 80}},
      {"up", {100, 42, 40, 80}},        {"down", {100, 58, 40, 80}},
      {"topLeft", {96, 42, 40, 80}},    {"topRight", {104, 42, 40, 80}},
      {"bottomLeft", {96, 58, 40, 80}}, {"bottomRight", {104, 58, 40, 80}},
      {"scale_8", {104, 58, 32, 64}},   {"scale_9", {102, 54, 36, 72}},
      {"scale_11", {98, 46, 44, 88}},   {"scale_12", {96, 42, 48, 96}}};
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(b[i].name, expected[i].first);
    EXPECT_EQ(b[i].box, expected[i].second) << b[i].name;
  }
}

TEST(Sre, RoundingOfCrossingsFirstBox) {
  // OTB Crossing's first box, 0-based: (204, 150, 17, 50); centre (212.5, 175).
  // Shifts: round(1.7) = 2, round(5) = 5. scale_8: w 13.6 -> 14, h 40, x round(205.7) = 206,
  // y 155. scale_9: w 15.3 -> 15, h 45, x round(204.85) = 205, y round(152.5) = 153 (halves
  // away from zero). scale_11: w 18.7 -> 19, h 55, x round(203.15) = 203, y round(147.5) = 148.
  // scale_12: w 20.4 -> 20, h 60, x round(202.3) = 202, y 145.
  const auto b = sre_boxes({204, 150, 17, 50}, {360, 240});
  EXPECT_EQ(b[0].box, cv::Rect2d(202, 150, 17, 50));
  EXPECT_EQ(b[7].box, cv::Rect2d(206, 155, 17, 50));
  EXPECT_EQ(b[8].box, cv::Rect2d(206, 155, 14, 40));
  EXPECT_EQ(b[9].box, cv::Rect2d(205, 153, 15, 45));
  EXPECT_EQ(b[10].box, cv::Rect2d(203, 148, 19, 55));
  EXPECT_EQ(b[11].box, cv::Rect2d(202, 145, 20, 60));
}

TEST(Sre, BoxesPushedOverTheBorderMoveBackInside) {
  auto b = sre_boxes({0, 0, 20, 20}, {100, 100});
  EXPECT_EQ(b[0].box, cv::Rect2d(0, 0, 20, 20));   // left by 2: clamped
  EXPECT_EQ(b[4].box, cv::Rect2d(0, 0, 20, 20));   // topLeft
  EXPECT_EQ(b[11].box, cv::Rect2d(0, 0, 24, 24));  // scale_12 about (10, 10): x, y -2
  b = sre_boxes({85, 85, 15, 15}, {100, 100});
  EXPECT_EQ(b[1].box, cv::Rect2d(85, 85, 15, 15));  // right by round(1.5) = 2: back to 85
  EXPECT_EQ(b[7].box, cv::Rect2d(85, 85, 15, 15));  // bottomRight
}

TEST(Protocols, PlansOneTwentyAndTwelveRuns) {
  const auto truth = boxes(120, {204, 150, 17, 50});
  const std::vector<bool> has(120, true);
  const cv::Size image(360, 240);
  auto ope = plan_runs(Protocol::kOpe, truth, has, 120, image);
  ASSERT_EQ(ope.size(), 1u);
  EXPECT_EQ(ope[0].start, 0u);
  EXPECT_EQ(ope[0].init, truth[0]);
  auto tre = plan_runs(Protocol::kTre, truth, has, 120, image);
  ASSERT_EQ(tre.size(), 20u);
  EXPECT_EQ(tre[1].name, "tre-from-0006");
  EXPECT_EQ(tre[1].start, 5u);
  EXPECT_EQ(tre.back().start, 100u);
  auto sre = plan_runs(Protocol::kSre, truth, has, 120, image);
  ASSERT_EQ(sre.size(), 12u);
  EXPECT_EQ(sre[0].name, "sre-left");
  EXPECT_EQ(sre[0].init, cv::Rect2d(202, 150, 17, 50));
  for (const auto& r : sre) EXPECT_EQ(r.start, 0u);
}

TEST(Protocols, RefusalsAndNames) {
  std::vector<bool> has(30, true);
  has[0] = false;
  EXPECT_THROW(plan_runs(Protocol::kOpe, boxes(30), has, 30, {100, 100}), std::invalid_argument);
  EXPECT_THROW(plan_runs(Protocol::kSre, boxes(30), has, 30, {100, 100}), std::invalid_argument);
  // TRE starts at the first annotated frame instead.
  EXPECT_EQ(plan_runs(Protocol::kTre, boxes(30), has, 30, {100, 100}).front().start, 1u);
  EXPECT_EQ(parse_protocol("tre"), Protocol::kTre);
  EXPECT_EQ(protocol_name(Protocol::kSre), "sre");
  EXPECT_THROW(parse_protocol("OPE2"), std::invalid_argument);
}
