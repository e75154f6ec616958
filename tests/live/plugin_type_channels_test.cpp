// A message type the live view was never told about (defined, and its JSON form registered,
// in this test program as a plugin would) gets a channel; a type without a JSON form gets
// none. (The out-of-tree example's type is checked the same way against an installed tether
// by tests/install/out_of_tree_plugin.sh.)
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include <tether/graph.hpp>
#include <tether/message_registry.hpp>
#include <tether/plugin.hpp>
#include <tether/runtime.hpp>

#include "live_view.hpp"

using nlohmann::json;

namespace livetest {
struct Reading {
  double value = 0;
};
struct Opaque {
  int secret = 0;
};
}  // namespace livetest

TETHER_MESSAGE_TYPE(livetest::Reading, "LiveTestReading")
TETHER_MESSAGE_TYPE(livetest::Opaque, "LiveTestOpaque")

TETHER_MESSAGE_CODECS(register_live_test_reading) {
  tether::JsonCodec c;
  c.schema = [](const tether::CodecOptions&) {
    return tether::JsonSchema{"livetest.Reading", "jsonschema",
                              R"({"title":"livetest.Reading","type":"object"})"};
  };
  c.encode = [](const tether::Packet& p, const tether::CodecOptions&) {
    return json{{"value", p.as<livetest::Reading>()->value}}.dump();
  };
  c.decode = [](std::string_view, int64_t stamp) {
    return tether::Packet::of(std::make_shared<const livetest::Reading>(), stamp);
  };
  registry.add_json<livetest::Reading>(std::move(c));
}

class ReadingSource : public tether::Node {
 public:
  void declare(tether::Spec& s) override {
    s.doc("test source of a plugin's own message types");
    reading_ = s.output<livetest::Reading>("reading", "a reading");
    opaque_ = s.output<livetest::Opaque>("opaque", "a type with no JSON form");
  }
  void process(tether::Context& ctx) override {
    ctx.send(reading_, livetest::Reading{2.5});
    ctx.send(opaque_, livetest::Opaque{7});
    if (++sent_ == 3) ctx.finish();
  }

 private:
  tether::Output<livetest::Reading> reading_;
  tether::Output<livetest::Opaque> opaque_;
  int sent_ = 0;
};
TETHER_PLUGIN(ReadingSource, "live_test_reading_source")

TEST(LiveView, APluginsRegisteredTypeGetsAChannelAndOneWithoutAJsonFormNone) {
  auto& reg = tether::PluginRegistry::global();
  reg.load_default();
  const std::string path =
      (std::filesystem::temp_directory_path() / "live_plugin_type_channels.yaml").string();
  std::ofstream(path) << R"(nodes:
  src: {plugin: live_test_reading_source}
  a: {plugin: null_sink}
  b: {plugin: null_sink}
edges:
  - src.reading -> a.in
  - src.opaque -> b.in
)";
  tether::Diagnostics d;
  auto g = tether::load_graph(path, {}, reg, d);
  ASSERT_TRUE(g) << d.format();
  tether::Runtime rt(*g);
  tether::live::LiveOptions o;
  o.server.port = 0;
  tether::live::LiveView view(rt, o);
  const json graph = view.graph_json();
  json reading, opaque;
  for (const auto& n : graph["nodes"])
    if (n["name"] == "src")
      for (const auto& p : n["outputs"]) (p["name"] == "reading" ? reading : opaque) = p;
  ASSERT_TRUE(reading.is_object()) << graph.dump();
  EXPECT_EQ(reading["type"], "LiveTestReading");
  EXPECT_EQ(reading.value("topic", ""), "/src/reading") << reading.dump();
  EXPECT_TRUE(reading.contains("channel"));
  EXPECT_EQ(opaque["type"], "LiveTestOpaque");
  EXPECT_FALSE(opaque.contains("topic")) << opaque.dump();
}
