// Graph building is linear in the graph's size, and `${graph_dir}` names the graph's folder.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>

#include "scratch.hpp"
#include "tether/graph.hpp"

using namespace tether;

// 100,000 nodes in a chain. A lookup per edge that scans the nodes took 87 s here; CTest's
// timeout for this case (60 s) catches a return to quadratic building.
TEST(GraphScale, HundredThousandNodeChainBuilds) {
  PluginRegistry::global().load_default();
  const int n = 100000;
  std::string yaml = "nodes:\n  n0: {plugin: tick_source, params: {count: 1}}\n";
  yaml.reserve(n * 64);
  for (int i = 1; i < n; ++i) yaml += "  n" + std::to_string(i) + ": {plugin: pass_through}\n";
  yaml += "edges:\n";
  for (int i = 1; i < n; ++i)
    yaml += "  - n" + std::to_string(i - 1) + (i == 1 ? ".tick" : ".out") + " -> n" +
            std::to_string(i) + ".in\n";
  auto t0 = std::chrono::steady_clock::now();
  Diagnostics d;
  GraphDesc desc = load_graph_string(yaml, "big.yaml", d);
  auto g = build_graph(desc, PluginRegistry::global(), d);
  double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_TRUE(g) << d.format().substr(0, 500);
  EXPECT_EQ(g->nodes.size(), static_cast<size_t>(n));
  EXPECT_EQ(g->edges.size(), static_cast<size_t>(n - 1));
  EXPECT_EQ(g->find("n99999"), n - 1);
  EXPECT_EQ(g->topo_order.back(), n - 1);
  std::cout << "100000-node graph read and built in " << s << " s\n";
}

TEST(GraphDir, ParametersNameFilesBesideTheGraph) {
  const std::string dir = tether_test::scratch_path("graphs");
  std::filesystem::create_directories(dir);
  const std::string file = dir + "/g.yaml";
  std::ofstream(file) << "nodes:\n  s: {plugin: null_sink, params: {label: '${graph_dir}/x.csv'}}\n";
  Diagnostics d;
  GraphDesc g = load_graph_file(file, d);
  ASSERT_TRUE(d.ok()) << d.format();
  EXPECT_EQ(g.nodes[0].params.at("label").text(),
            std::filesystem::weakly_canonical(dir).string() + "/x.csv");
  apply_override(g, "s.label=${graph_dir}/y.csv", d);
  EXPECT_EQ(g.nodes[0].params.at("label").text(),
            std::filesystem::weakly_canonical(dir).string() + "/y.csv");
}
