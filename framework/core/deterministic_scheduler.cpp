#include "schedulers.hpp"

namespace tether::detail {

void run_deterministic(Runners& runners, const std::vector<int>& topo_order, RunShared& shared) {
  for (auto& r : runners) r->thread = 0;
  std::vector<NodeRunner*> sources, others;
  for (auto& r : runners)  // sources in the graph file's order
    if (r->is_source) sources.push_back(r.get());
  for (int i : topo_order)
    if (!runners[i]->is_source) others.push_back(runners[i].get());

  for (;;) {
    if (shared.abort.load()) return;
    bool progressed = false;
    for (NodeRunner* s : sources) {
      if (s->done) continue;
      s->fire_source();
      progressed = true;
      if (shared.abort.load()) return;
    }
    for (NodeRunner* n : others) {
      while (n->try_fire()) {
        progressed = true;
        if (shared.abort.load()) return;
      }
    }
    // A sweep where nothing ran has also closed every node whose inputs all ended (upstream
    // first), so the graph is done.
    if (!progressed) return;
  }
}

}  // namespace tether::detail
