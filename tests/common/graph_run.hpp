// Running a graph in a test the way `tether run --deterministic` does: every default plugin
// loaded, the graph built and run on one thread. A graph that does not build is a failed run
// whose error is the diagnostics, so tests check both the same way.
#pragma once

#include <cstdio>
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

/// For child processes of crash and fault tests: the graph run in real time as `tether run`
/// runs it (SIGINT/SIGTERM handled), plugins from the default places or else `plugin_dir`.
/// Errors go to stderr ("run failed: ..."); returns the run's exit code (2: did not build).
inline int run_interruptible(const tether::GraphDesc& g, const tether::RunOptions& options,
                             const std::string& plugin_dir) {
  auto& reg = tether::PluginRegistry::global();
  reg.load_default();
  if (!reg.find("mcap_recorder")) reg.load_directory(plugin_dir);
  tether::Diagnostics d;
  auto graph = tether::build_graph(g, reg, d);
  if (!graph) {
    std::fprintf(stderr, "%s\n", d.format().c_str());
    return 2;
  }
  tether::Runtime rt(*graph);
  tether::install_signal_handlers(&rt);
  const tether::RunResult r = rt.run(options);
  tether::install_signal_handlers(nullptr);
  if (!r.ok) std::fprintf(stderr, "run failed: %s\n", r.error.c_str());
  return r.exit_code();
}

}  // namespace tether_test
