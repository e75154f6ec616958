#include "schedulers.hpp"

namespace tether::detail {

bool deterministic_round(const std::vector<NodeRunner*>& sources,
                         const std::vector<NodeRunner*>& others, RunShared& shared) {
  bool progressed = false;
  for (NodeRunner* s : sources) {
    if (s->done) continue;
    s->fire_source();
    progressed = true;
    if (shared.abort.load()) return false;
  }
  for (NodeRunner* n : others) {
    while (n->try_fire()) {
      progressed = true;
      if (shared.abort.load()) return false;
    }
  }
  // A sweep where nothing ran has also closed every node whose inputs all ended (upstream
  // first), so the graph is done.
  return progressed;
}

}  // namespace tether::detail
