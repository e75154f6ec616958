// Tests of the two documented nodes in docs/examples/centre_nodes.cpp.
#include <gtest/gtest.h>
#include <tether/testing.hpp>
#include <tether/types.hpp>

#include <fstream>
#include <sstream>

#include "scratch.hpp"

using tether::testing::Harness;

tether::Target at(double x, double y) {
  tether::Target t;
  t.present = true;
  t.center = {x, y};
  t.box = {x - 5, y - 5, 10, 10};
  return t;
}

TEST(DocCentreShift, SendsAChangedCopyAndLeavesTheInputAlone) {
  auto h = Harness::node("doc_centre_shift", {{"dx", 3}});
  auto input = std::make_shared<const tether::Target>(at(10, 20));
  h.feed_packet("target", tether::Packet::of<tether::Target>(input, 5));
  ASSERT_TRUE(h.run());
  auto out = h.outputs<tether::Target>("target");
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0]->center.x, 13);
  EXPECT_EQ(out[0]->box.x, 8);
  EXPECT_EQ(out[0].stamp_ns, 5);
  EXPECT_EQ(input->center.x, 10);  // the sent input is unchanged
  EXPECT_EQ(h.set_param("dx", -1), "");
  h.feed("target", at(10, 20), 6);
  h.run();
  EXPECT_EQ(h.outputs<tether::Target>("target").back()->center.x, 9);
}

TEST(DocCentreLog, WritesALinePerTargetAndClosesInStop) {
  const std::string path = tether_test::scratch_path("centres.txt");
  auto h = Harness::node("doc_centre_log", {{"path", path}});
  h.feed("target", at(1, 2), 100);
  h.feed("target", at(3, 4), 200);
  h.run();
  EXPECT_EQ(tether_test::slurp(path), "100 1 2\n200 3 4\n");  // flushed per line
  EXPECT_TRUE(h.finish().ok);

  auto bad = Harness::node("doc_centre_log", {{"path", "/nonexistent/dir/c.txt"}});
  EXPECT_FALSE(bad.run());
  EXPECT_NE(bad.error().find("cannot write '/nonexistent/dir/c.txt'"), std::string::npos)
      << bad.error();
}
