// The follower's state and path in a log: follow_supervisor's FollowerState and Path2D
// outputs through mcap_recorder, their schemas, and their JSON read back.
#include <gtest/gtest.h>
#include <tether/testing.hpp>
#include <tether/json_messages.hpp>
#include <tether/json_schemas.hpp>
#include <tether/types.hpp>

#include <set>
#include <string>

#include "mcap_reader.hpp"
#include "packet_codec.hpp"
#include "scratch.hpp"
#include "targets.hpp"

using namespace tether;
using namespace tether::record;
using namespace tether::msgs;
using nlohmann::json;

namespace {

/// What `j` holds is what `schema` requires and declares, no more.
void expect_matches_schema(const json& j, const std::string& schema_name) {
  const json schema = json::parse(schema_text(schema_name));
  std::set<std::string> required, declared, written;
  for (const auto& k : schema["required"]) required.insert(k.get<std::string>());
  for (const auto& [k, v] : schema["properties"].items()) declared.insert(k);
  for (const auto& [k, v] : j.items()) written.insert(k);
  EXPECT_EQ(written, required) << schema_name;
  EXPECT_EQ(written, declared) << schema_name;
}

}  // namespace

TEST(FollowRecord, StateAndPathJsonRoundTripAndMatchTheirSchemas) {
  FollowerState s;
  s.mode = FollowMode::Searching;
  s.unseen_s = 1.25, s.target_known = true, s.target_x = 6.0, s.target_y = 0.4;
  s.path_points = 57, s.path_index = 40, s.searched_rad = 1.5;
  const json sj = to_json(s, 7);
  expect_matches_schema(sj, "tether.FollowerState");
  EXPECT_EQ(sj["mode"], "searching");
  EXPECT_EQ(sj["mode_id"], 2);
  const FollowerState back = follower_state_from_json(sj);
  EXPECT_EQ(back.mode, FollowMode::Searching);
  EXPECT_EQ(back.path_points, 57);
  EXPECT_DOUBLE_EQ(back.target_y, 0.4);
  EXPECT_DOUBLE_EQ(back.searched_rad, 1.5);
  json bad = sj;
  bad["mode"] = "wandering";
  try {
    follower_state_from_json(bad);
    FAIL() << "an unknown mode was read";
  } catch (const CodecError& e) {
    EXPECT_NE(std::string(e.what()).find("\"wandering\""), std::string::npos) << e.what();
  }

  Path2D p;
  p.points = {{0, 0}, {1.5, -0.25}, {2, std::nan("")}};
  const json pj = to_json(p, 7);
  expect_matches_schema(pj, "tether.Path2D");
  const Path2D pb = path_from_json(pj);
  ASSERT_EQ(pb.points.size(), 3u);
  EXPECT_DOUBLE_EQ(pb.points[1].y, -0.25);
  EXPECT_TRUE(std::isnan(pb.points[2].y));
  EXPECT_EQ(pb.frame_id, "odom");
  EXPECT_TRUE(is_recordable("FollowerState"));
  EXPECT_TRUE(is_recordable("Path2D"));
}

TEST(FollowRecord, McapRecorderWritesTheSupervisorsStateAndPath) {
  const std::string log_path = tether_test::scratch_path("follow.mcap");
  auto h = tether::testing::Harness::graph(R"(
nodes:
  sup: {plugin: follow_supervisor}
  rec: {plugin: mcap_recorder, params: {path: ")" +
                                           log_path + R"(",
                                         topics: "/follow/state,/follow/path"}}
edges:
  - sup.state -> rec.in0
  - sup.path -> rec.in1
)");
  // Seen for 1 s walking away along +x, then gone: the state goes to replicating.
  for (int k = 0; k < 40; ++k) {
    const int64_t t = k * 50'000'000LL + 1;
    h.feed("sup.odometry", OdometryPose{}, t);
    Target target;
    if (k < 20) {
      target = tether_test::target_at(320, 240);
      target.depth_m = 1.5 + 0.03 * k;
    }
    h.feed("sup.target", target, t);
    ASSERT_TRUE(h.run()) << h.error();
  }
  const auto states = h.outputs<FollowerState>("sup.state");
  ASSERT_EQ(states.size(), 40u);
  const RunResult r = h.finish();
  ASSERT_TRUE(r.ok) << r.error;

  McapReader log(log_path);
  ASSERT_TRUE(log.status().complete) << log.status().problem;
  const McapChannel* sc = log.find_topic("/follow/state");
  const McapChannel* pc = log.find_topic("/follow/path");
  ASSERT_TRUE(sc && pc);
  EXPECT_EQ(log.schema_of(*sc)->name, "tether.FollowerState");
  EXPECT_EQ(log.schema_of(*pc)->name, "tether.Path2D");
  const auto msgs = log.messages_of(*sc);
  ASSERT_EQ(msgs.size(), 40u);
  std::multiset<FollowMode> modes;
  for (size_t i = 0; i < msgs.size(); ++i) {
    const Packet p = decode_packet(channel_tether_type(*sc, log.schema_of(*sc)),
                                   log.read_data(msgs[i]), static_cast<int64_t>(msgs[i].log_time));
    ASSERT_TRUE(p.is<FollowerState>());
    EXPECT_EQ(p.as<FollowerState>()->mode, states[i]->mode) << i;
    EXPECT_EQ(p.as<FollowerState>()->path_points, states[i]->path_points) << i;
    modes.insert(p.as<FollowerState>()->mode);
  }
  // 20 frames seen, then 0.5 s (10 frames, give or take the rounding of the boundary) of grace.
  EXPECT_NEAR(static_cast<double>(modes.count(FollowMode::Following)), 29.5, 0.5);
  EXPECT_EQ(modes.count(FollowMode::Following) + modes.count(FollowMode::Replicating), 40u);
  const auto paths = log.messages_of(*pc);
  ASSERT_EQ(paths.size(), 40u);
  const Path2D last = path_from_json(json::parse(log.read_data(paths.back())));
  // 20 sightings 3 cm apart are more than min_spacing (5 cm) apart only every other one.
  EXPECT_GE(last.points.size(), 9u);
  EXPECT_NEAR(last.points.back().x, 1.5 + 0.03 * 19, 0.031);
}
