// mcap_recorder's inputs follow its `topics`: one input per listed topic (in0..inN-1), so an
// edge to an input past the list is a graph error at the edge's FILE:LINE:COL; with no topics
// it keeps its eight inputs, as `tether inspect` shows them.
#include <gtest/gtest.h>

#include <regex>

#include <tether/graph.hpp>
#include <tether/registry.hpp>
#include <tether/spec.hpp>

#include "mcap_reader.hpp"
#include "record_test_nodes.hpp"
#include "test_files.hpp"

using namespace tether::record;

namespace {

tether::PluginRegistry& plugins() {
  auto& reg = tether::PluginRegistry::global();
  reg.load_default();
  if (!reg.find("mcap_recorder")) reg.load_directory(TETHER_PLUGIN_DIR);
  return reg;
}

/// Input names the recorder declares for `topics` (null: no `topics` configured).
std::vector<std::string> inputs(const char* topics) {
  std::map<std::string, tether::ConfigValue> config;
  if (topics) config["topics"] = tether::ConfigValue(topics);
  auto node = plugins().create("mcap_recorder");
  EXPECT_TRUE(node);
  tether::Spec s(topics ? &config : nullptr);
  node->declare(s);
  std::vector<std::string> names;
  for (const auto& p : s.inputs()) names.push_back(p.name);
  return names;
}

std::vector<std::string> numbered(int n) {
  std::vector<std::string> v;
  for (int i = 0; i < n; ++i) v.push_back("in" + std::to_string(i));
  return v;
}

/// `tether check` on a recorder with `topics` and edges from the script source.
tether::Diagnostics check(const std::string& topics, const std::vector<std::string>& inputs) {
  std::string yaml = "nodes:\n"
                     "  src: {plugin: rt_script_source}\n"
                     "  rec: {plugin: mcap_recorder, params: {path: x.mcap, topics: '" + topics +
                     "'}}\n"
                     "edges:\n";
  for (const auto& in : inputs) yaml += "  - src.target -> rec." + in + "\n";
  tether::Diagnostics d;
  tether::GraphDesc g = tether::load_graph_string(yaml, "rec.yaml", d);
  if (d.ok()) tether::build_graph(g, plugins(), d);
  return d;
}

}  // namespace

TEST(RecorderInputs, OneInputPerListedTopic) {
  EXPECT_EQ(inputs("/a,/b,/c"), numbered(3));
  EXPECT_EQ(inputs("/camera"), numbered(1));
  EXPECT_EQ(inputs("/a,,/c"), numbered(3));  // an empty entry keeps its input (/in1)
  EXPECT_EQ(inputs("/a, /b ,/c,/d,/e,/f,/g,/h,/i,/j"), numbered(10));  // past the old eight
}

TEST(RecorderInputs, NoTopicsKeepsTheEightInputs) {
  EXPECT_EQ(inputs(nullptr), numbered(8));  // tether inspect, tether plugins
  EXPECT_EQ(inputs(""), numbered(8));
}

TEST(RecorderInputs, AnEdgePastTheTopicsIsAnErrorAtTheEdge) {
  tether::Diagnostics d = check("/a,/b,/c", {"in0", "in5"});
  ASSERT_EQ(d.items().size(), 1u) << d.format();
  // The edge `src.target -> rec.in5` is line 6 of the file.
  EXPECT_TRUE(std::regex_search(d.format(), std::regex(R"(rec\.yaml:6:\d+: )"))) << d.format();
  EXPECT_NE(d.items()[0].message.find("has no input 'in5'"), std::string::npos) << d.format();
  EXPECT_NE(d.items()[0].message.find("inputs: in0 (*), in1 (*), in2 (*)"), std::string::npos)
      << d.format();
  EXPECT_TRUE(check("/a,/b,/c", {"in0", "in2"}).ok());
  EXPECT_TRUE(check("", {"in7"}).ok());  // no topics: the eight inputs of before
}

TEST(RecorderInputs, DuplicateTopicsAreAGraphError) {
  const tether::Diagnostics d = check("/a,/b,/a", {"in0"});
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.format().find("rec.yaml:3:"), std::string::npos) << d.format();
  EXPECT_NE(d.format().find("topic '/a' is named twice"), std::string::npos) << d.format();
}

TEST(RecorderInputs, TenTopicsRecordTenChannels) {
  const std::string path = rtest::temp_path("ten.mcap");
  std::vector<rtest::Scripted> s;
  for (const auto& m : rtest::make_script(2))
    if (m.port == rtest::kTarget) s.push_back(m);
  rtest::script() = s;
  rtest::fail_after() = -1;
  std::string topics, edges;
  for (int i = 0; i < 10; ++i) {
    topics += (i ? "," : "") + std::string("/t") + std::to_string(i);
    edges += "  - src.target -> rec.in" + std::to_string(i) + "\n";
  }
  std::string err;
  ASSERT_TRUE(rtest::run_graph_yaml("nodes:\n  src: {plugin: rt_script_source}\n"
                                    "  rec: {plugin: mcap_recorder, params: {path: '" + path +
                                        "', topics: '" + topics + "'}}\nedges:\n" + edges,
                                    true, &err))
      << err;
  McapReader log(path);
  ASSERT_TRUE(log.status().complete) << log.status().problem;
  EXPECT_EQ(log.channels().size(), 10u);
  EXPECT_EQ(log.messages().size(), 20u);
  EXPECT_TRUE(log.find_topic("/t9"));
}
