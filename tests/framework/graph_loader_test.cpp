#include <gtest/gtest.h>

#include "test_nodes.hpp"
#include "tether/graph.hpp"

using namespace tether;

TEST(GraphLoader, ReadsNodesParamsAndBothEdgeForms) {
  Diagnostics d;
  GraphDesc g = load_graph_string(R"(
nodes:
  count: {plugin: t_counter, params: {count: 3, step_ms: 2.5}}
  rec: {plugin: t_recorder, thread: sinks}
edges:
  - count.value -> rec.value
  - {from: count.value, to: rec.hint, policy: drop-oldest, depth: 3, delayed: true}
)", "inline.yaml", d);
  ASSERT_TRUE(d.ok()) << d.format();
  ASSERT_EQ(g.nodes.size(), 2u);
  EXPECT_EQ(g.nodes[0].name, "count");
  EXPECT_EQ(g.nodes[0].params.at("count").text(), "3");
  EXPECT_EQ(g.nodes[0].param_locations.at("step_ms").line, 3);
  EXPECT_EQ(g.nodes[1].thread, "sinks");
  ASSERT_EQ(g.edges.size(), 2u);
  EXPECT_EQ(g.edges[0].to_port, "value");
  EXPECT_EQ(g.edges[0].policy, QueuePolicy::Block);
  EXPECT_EQ(g.edges[1].policy, QueuePolicy::DropOldest);
  EXPECT_EQ(g.edges[1].depth, 3u);
  EXPECT_TRUE(g.edges[1].delayed);
  EXPECT_EQ(g.edges[1].where.line, 7);
  EXPECT_EQ(g.edges[1].where.column, 5);
}

TEST(GraphLoader, DefaultsApplyToTheFilesEdges) {
  Diagnostics d;
  GraphDesc g = load_graph_string(R"(
defaults: {policy: keep-latest}
nodes:
  count: {plugin: t_counter}
  rec: {plugin: t_recorder}
edges: [count.value -> rec.value]
)", "inline.yaml", d);
  ASSERT_TRUE(d.ok()) << d.format();
  EXPECT_EQ(g.edges[0].policy, QueuePolicy::KeepLatest);
  EXPECT_EQ(g.edges[0].depth, 1u);
}

TEST(GraphLoader, IncludesAreRelativeToTheIncludingFile) {
  Diagnostics d;
  GraphDesc g = load_graph_file(std::string(TETHER_SOURCE_DIR) + "/tests/framework/graphs/with_include.yaml", d);
  ASSERT_TRUE(d.ok()) << d.format();
  ASSERT_EQ(g.nodes.size(), 3u);
  EXPECT_EQ(g.nodes[0].name, "count");  // from the included file, first
  EXPECT_NE(g.nodes[0].where.file.find("common/counter.yaml"), std::string::npos);
  auto graph = build_graph(g, PluginRegistry::global(), d);
  ASSERT_NE(graph, nullptr) << d.format();
}

TEST(GraphLoader, OverridesSetTypedValuesAndNameUnknownNodes) {
  Diagnostics d;
  GraphDesc g = load_graph_string("nodes: {count: {plugin: t_counter}, rec: {plugin: t_recorder}}\n"
                                  "edges: [count.value -> rec.value]\n", "x.yaml", d);
  apply_override(g, "count.count=7", d);
  apply_override(g, "count.step_ms=0.5", d);
  ASSERT_TRUE(d.ok()) << d.format();
  auto graph = build_graph(g, PluginRegistry::global(), d);
  ASSERT_NE(graph, nullptr) << d.format();
  EXPECT_EQ(graph->nodes[0].params.get<int>("count"), 7);
  EXPECT_DOUBLE_EQ(graph->nodes[0].params.get<double>("step_ms"), 0.5);

  apply_override(g, "cuont.count=1", d);
  apply_override(g, "nonsense", d);
  ASSERT_EQ(d.items().size(), 2u);
  EXPECT_NE(d.items()[0].message.find("did you mean 'count'"), std::string::npos);
  EXPECT_NE(d.items()[1].message.find("node.param=value"), std::string::npos);

  apply_override(g, "count.count=abc", d);  // wrong type is a validation error with its source
  Diagnostics d2;
  EXPECT_EQ(build_graph(g, PluginRegistry::global(), d2), nullptr);
  EXPECT_NE(d2.format().find("--set count.count=abc: error: node 'count': parameter 'count' expects int"),
            std::string::npos) << d2.format();
}

// Found by the graph loader's fuzz target (tests/fuzz/regressions/graph_loader/): each of
// these crashed or hung `tether check` before.
TEST(GraphLoaderFuzzFindings, AnAliasInsideItsOwnAnchorIsAnErrorNotAStackOverflow) {
  Diagnostics d;
  GraphDesc g = load_graph_string("nodes:\n  a: {plugin: null_sink, params: {x: &a [*a]}}\n",
                                  "alias.yaml", d);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.format().find("alias.yaml:2:38: error: parameter 'x' of node 'a' is nested more "
                            "than 256 levels deep"),
            std::string::npos)
      << d.format();
}

TEST(GraphLoaderFuzzFindings, AliasesExpandingBeyondTheLimitAreAnError) {
  std::string yaml = "nodes:\n  n:\n    plugin: null_sink\n    params:\n      a: &a [x, x, x, x, x, x, x, x, x, x]\n";
  for (char c = 'b'; c <= 'f'; ++c) {
    yaml += std::string("      ") + c + ": &" + c + " [";
    for (int i = 0; i < 10; ++i) yaml += std::string(i ? ", *" : "*") + char(c - 1);
    yaml += "]\n";
  }
  Diagnostics d;
  load_graph_string(yaml, "laughs.yaml", d);
  // d holds 11111 values once expanded (e and f more): refused; c (1111) loads.
  EXPECT_NE(d.format().find("parameter 'd' of node 'n' is more than 10000 values once its "
                            "aliases are expanded"),
            std::string::npos)
      << d.format();
  EXPECT_NE(d.format().find("parameter 'f'"), std::string::npos) << d.format();
  EXPECT_EQ(d.format().find("parameter 'c'"), std::string::npos) << d.format();
}

TEST(GraphLoaderFuzzFindings, KeysThatAreListsOrMapsAreErrorsNotExceptions) {
  Diagnostics d;
  load_graph_string("? [k]\n: 1\nnodes:\n  ? [a]\n  : {plugin: null_sink}\n"
                    "  b: {plugin: null_sink, params: {? {m: 1} : 2}}\n",
                    "keys.yaml", d);
  const std::string e = d.format();
  EXPECT_NE(e.find("keys.yaml:1:3: error: a key at the top level is a list; keys are names"),
            std::string::npos)
      << e;
  EXPECT_NE(e.find("keys.yaml:4:5: error: a key in 'nodes' is a list"), std::string::npos) << e;
  EXPECT_NE(e.find("keys.yaml:6:37: error: a key in the params of node 'b' is a map"),
            std::string::npos)
      << e;
}

TEST(GraphLoaderFuzzFindings, ALoneCommaIsASyntaxErrorNotAnEndlessLoop) {
  // yaml-cpp 0.7's LoadAll loops for ever on these, allocating (jbeder/yaml-cpp#1040).
  for (const char* text : {",", "[a, b], c\n"}) {
    Diagnostics d;
    load_graph_string(text, "comma.yaml", d);
    EXPECT_NE(d.format().find("comma.yaml:1:"), std::string::npos) << d.format();
    EXPECT_NE(d.format().find("YAML syntax: unexpected ','"), std::string::npos) << d.format();
  }
}

TEST(GraphBuilder, ResolvesForwardedTypesAndTopologicalOrder) {
  Diagnostics d;
  GraphDesc g = load_graph_string(R"(
nodes:
  rec: {plugin: t_recorder}
  relay: {plugin: pass_through}
  count: {plugin: t_counter}
  sink: {plugin: t_target_sink, params: {device: x}}
  relay2: {plugin: pass_through}
edges:
  - count.value -> relay.in
  - relay.out -> rec.value
  - relay.out -> relay2.in
  - relay2.out -> sink.target
)", "types.yaml", d);
  auto graph = build_graph(g, PluginRegistry::global(), d);
  // pass_through forwards test.Value, so relay2 cannot feed a Target input.
  ASSERT_EQ(graph, nullptr);
  ASSERT_EQ(d.items().size(), 1u) << d.format();
  EXPECT_NE(d.items()[0].message.find("expects Target, got test.Value from output 'out' of node 'relay2'"),
            std::string::npos) << d.format();

  Diagnostics ok;
  GraphDesc good = load_graph_string(R"(
nodes:
  rec: {plugin: t_recorder}
  relay: {plugin: pass_through}
  count: {plugin: t_counter}
edges:
  - relay.out -> rec.value
  - count.value -> relay.in
)", "order.yaml", ok);
  auto gr = build_graph(good, PluginRegistry::global(), ok);
  ASSERT_NE(gr, nullptr) << ok.format();
  std::vector<std::string> order;
  for (int i : gr->topo_order) order.push_back(gr->nodes[i].desc.name);
  EXPECT_EQ(order, (std::vector<std::string>{"count", "relay", "rec"}));
  EXPECT_EQ(gr->edges[0].type, "test.Value");
  EXPECT_NE(gr->to_dot().find("\"count\":o_value -> \"relay\":i_in"), std::string::npos);
}

TEST(Diagnostics, SuggestCloseNamesOnly) {
  EXPECT_EQ(closest_names("kalman", {"kalman_cv", "video_source", "kcf"})[0], "kalman_cv");
  EXPECT_TRUE(closest_names("zzzzzz", {"kalman_cv", "video_source"}).empty());
  EXPECT_EQ(did_you_mean("valeu", {"value", "hint"}), "; did you mean 'value'?");
}
