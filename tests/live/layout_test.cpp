// The Foxglove layout shipped for the colour follower (plugins/live/layouts/colour_follow.json)
// names channels that graphs/colour_follow.yaml has when it runs with --live.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>
#include <set>

#include <tether/graph.hpp>

#include "live_view.hpp"

using nlohmann::json;

namespace {

// Every "/topic" a layout's panels name (topic paths such as "/kf/target.center.x").
void topics_of(const json& j, std::set<std::string>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      if (v.is_string() && (k == "value" || k == "topicPath" || k == "imageTopic")) {
        const std::string s = v.get<std::string>();
        if (!s.empty() && s[0] == '/') out.insert(s.substr(0, s.find('.')));
      }
      topics_of(v, out);
    }
  } else if (j.is_array()) {
    for (const auto& v : j) topics_of(v, out);
  }
}

}  // namespace

TEST(LiveLayout, ColourFollowLayoutNamesChannelsOfTheGraph) {
  auto& reg = tether::PluginRegistry::global();
  reg.load_default();
  tether::Diagnostics d;
  auto g = tether::load_graph(std::string(TETHER_SOURCE_DIR) + "/graphs/colour_follow.yaml", {},
                              reg, d);
  ASSERT_TRUE(g) << d.format();
  tether::Runtime rt(*g);
  tether::live::LiveOptions o;
  o.server.port = 0;
  tether::live::LiveView view(rt, o);
  std::set<std::string> channels;
  const json graph = view.graph_json();
  for (const auto& n : graph["nodes"])
    for (const auto& p : n["outputs"])
      if (p.contains("topic")) channels.insert(p["topic"].get<std::string>());
  channels.insert(graph["stats_topic"].get<std::string>());
  EXPECT_TRUE(channels.count("/cam/image"));

  std::ifstream in(std::string(TETHER_SOURCE_DIR) + "/plugins/live/layouts/colour_follow.json");
  const json layout = json::parse(in);
  std::set<std::string> named;
  topics_of(layout, named);
  EXPECT_GE(named.size(), 6u);
  for (const auto& t : named) EXPECT_TRUE(channels.count(t)) << t << " is no channel of the graph";
}
