// Running a graph in a test the way `tether run --deterministic` does: every default plugin
// loaded, the graph built and run on one thread. A graph that does not build is a failed run
// whose error is the diagnostics, so tests check both the same way.
#pragma once

#include <string>
#include <vector>

#include "tether/graph.hpp"
#include "tether/registry.hpp"
#include "tether/runtime.hpp"

namespace tether_test {

inline tether::RunResult run_deterministic(const tether::GraphDesc& g) {
  auto& reg = tether::PluginRegistry::global();
  reg.load_default();
  tether::Diagnostics d;
  auto graph = tether::build_graph(g, reg, d);
  if (!graph) {
    tether::RunResult r;
    r.ok = false;
    r.error = d.format();
    return r;
  }
  tether::Runtime rt(*graph);
  tether::RunOptions o;
  o.deterministic = true;
  return rt.run(o);
}

/// A graph file with `--set`-style overrides (node.param=value), run as above.
inline tether::RunResult run_graph_file(const std::string& path,
                                        const std::vector<std::string>& overrides = {}) {
  tether::Diagnostics d;
  tether::GraphDesc g = tether::load_graph_file(path, d);
  for (const std::string& s : overrides) tether::apply_override(g, s, d);
  if (!d.ok()) {
    tether::RunResult r;
    r.ok = false;
    r.error = d.format();
    return r;
  }
  return run_deterministic(g);
}

}  // namespace tether_test
