// The selection rule: face above the shirt, bordering it, areas plausible; one person.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "person_selector.hpp"

using namespace tether::colour;

namespace {

struct Scene {
  cv::Mat face = cv::Mat(60, 80, CV_8UC1, cv::Scalar(0));
  cv::Mat shirt = cv::Mat(60, 80, CV_8UC1, cv::Scalar(0));
  ConnectedComponents fcc, scc;
  std::vector<std::pair<int, int>> pairs;
  void person(int x, int y, int face_size = 4, int shirt_w = 8, int shirt_h = 10) {
    face(cv::Rect(x, y, face_size, face_size)).setTo(255);
    shirt(cv::Rect(x + face_size / 2 - shirt_w / 2, y + face_size, shirt_w, shirt_h)).setTo(255);
  }
  // The selector works on masks dilated once, so that face and shirt share pixels.
  void label() {
    cv::Mat k = cv::getStructuringElement(cv::MORPH_RECT, {3, 3});
    cv::Mat fd, sd;
    cv::dilate(face, fd, k);
    cv::dilate(shirt, sd, k);
    fcc.label(fd);
    scc.label(sd);
    pairs = touching_pairs(fcc, scc);
    fcc.measure(face);
    scc.measure(shirt);
  }
};

}  // namespace

TEST(PersonSelector, FindsTheFaceAboveTheShirt) {
  Scene s;
  s.person(10, 5);
  s.label();
  ASSERT_EQ(s.pairs.size(), 1u);
  const Person p = select_person(s.fcc, s.scc, s.pairs, 16, {});
  ASSERT_TRUE(p.found);
  EXPECT_DOUBLE_EQ(p.face_region.cx, 11.5);
  EXPECT_DOUBLE_EQ(p.face_region.cy, 6.5);
  EXPECT_EQ(p.face_region.area, 16);
  EXPECT_EQ(p.shirt_region.area, 80);
  EXPECT_EQ(p.box, cv::Rect2d(8, 5, 8, 14));  // face box union shirt box
  EXPECT_DOUBLE_EQ(p.confidence, 1.0);       // area equal to the reference
}

TEST(PersonSelector, ShirtAboveFaceIsRejected) {
  Scene s;
  s.shirt(cv::Rect(8, 5, 8, 10)).setTo(255);
  s.face(cv::Rect(10, 15, 4, 4)).setTo(255);
  s.label();
  ASSERT_EQ(s.pairs.size(), 1u);
  EXPECT_FALSE(select_person(s.fcc, s.scc, s.pairs, 16, {}).found);
}

TEST(PersonSelector, FaceAndShirtThatDoNotBorderAreNotAPerson) {
  Scene s;
  s.face(cv::Rect(10, 5, 4, 4)).setTo(255);
  s.shirt(cv::Rect(8, 20, 8, 10)).setTo(255);
  s.label();
  EXPECT_TRUE(s.pairs.empty());
  EXPECT_FALSE(select_person(s.fcc, s.scc, s.pairs, 16, {}).found);
}

TEST(PersonSelector, AreasMustBePlausible) {
  Scene s;
  s.person(10, 5);
  s.label();
  SelectionRule rule;
  EXPECT_FALSE(select_person(s.fcc, s.scc, s.pairs, 16 / 0.05, rule).found);  // face far too small
  EXPECT_FALSE(select_person(s.fcc, s.scc, s.pairs, 1, rule).found);          // far too large
  EXPECT_TRUE(select_person(s.fcc, s.scc, s.pairs, 0, rule).found);           // no reference
  rule.shirt_face_min_ratio = 6;  // shirt 80 px < 6 * 16
  EXPECT_FALSE(select_person(s.fcc, s.scc, s.pairs, 16, rule).found);
}

TEST(PersonSelector, SideBySideIsNotAboveAndAligned) {
  Component f{16, 30.0, 7.0, {28, 5, 4, 4}}, sh{80, 10.0, 12.0, {6, 7, 8, 10}};
  EXPECT_FALSE(plausible_pair(f, sh, 16, {}));
  f.cx = 12;
  f.box.x = 10;
  EXPECT_TRUE(plausible_pair(f, sh, 16, {}));
}

TEST(PersonSelector, OnePersonAmongSeveral) {
  Scene s;
  s.person(10, 5);           // face area 16
  s.person(50, 5, 6, 10, 12);  // face area 36
  s.label();
  ASSERT_EQ(s.pairs.size(), 2u);
  // Reference 36: the second person's face fits it.
  Person p = select_person(s.fcc, s.scc, s.pairs, 36, {});
  ASSERT_TRUE(p.found);
  EXPECT_EQ(p.candidates, 2);
  EXPECT_NEAR(p.face_region.cx, 52.5, 1e-9);
  // A prior near the first person wins over the area preference.
  p = select_person(s.fcc, s.scc, s.pairs, 36, {}, cv::Point2d(12, 7), 5);
  EXPECT_NEAR(p.face_region.cx, 11.5, 1e-9);
  // Without reference or prior: the larger (nearer) person.
  p = select_person(s.fcc, s.scc, s.pairs, 0, {});
  EXPECT_NEAR(p.face_region.cx, 52.5, 1e-9);
}
