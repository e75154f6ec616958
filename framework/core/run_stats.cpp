#include <fmt/format.h>

#include <algorithm>

#include "tether/runtime.hpp"

namespace tether {

std::string RunResult::stats_table() const {
  std::string s = fmt::format("{:<24} {:>10} {:>10} {:>10} {:>10} {:>10}\n", "node", "messages",
                              "mean_us", "p50_us", "p99_us", "max_us");
  for (const auto& n : nodes)
    s += fmt::format("{:<24} {:>10} {:>10.2f} {:>10.2f} {:>10.2f} {:>10.2f}\n", n.name,
                     n.messages, n.mean_us, n.p50_us, n.p99_us, n.max_us);
  s += fmt::format("\n{:<44} {:>10} {:>10} {:>10}\n", "edge", "delivered", "dropped", "max_depth");
  for (const auto& e : edges)
    s += fmt::format("{:<44} {:>10} {:>10} {:>10}\n", e.from + " -> " + e.to, e.delivered,
                     e.dropped, e.max_depth);
  bool any_latency = false;
  for (const auto& n : nodes) any_latency |= n.latency_samples > 0;
  if (any_latency) {
    s += fmt::format("\n{:<24} {:>10} {:>14} {:>14} {:>14}\n", "end-to-end latency", "samples",
                     "p50_us", "p99_us", "max_us");
    for (const auto& n : nodes)
      if (n.latency_samples > 0)
        s += fmt::format("{:<24} {:>10} {:>14.1f} {:>14.1f} {:>14.1f}\n", n.name,
                         n.latency_samples, n.latency_p50_us, n.latency_p99_us, n.latency_max_us);
    // Said plainly, since a simulated or replayed run's stamps are on another clock.
    s += "(steady clock, from the source's send of each message to the sink's process(); "
         "message stamps play no part)\n";
  }
  bool any_counter = false;
  for (const auto& n : nodes) any_counter |= !n.counters.empty();
  if (any_counter) {
    s += fmt::format("\n{:<24} {:<32} {:>10}\n", "node", "counter", "count");
    for (const auto& n : nodes)
      for (const auto& [what, count] : n.counters)
        s += fmt::format("{:<24} {:<32} {:>10}\n", n.name, what, count);
  }
  s += fmt::format("\nwall time {:.3f} s\n", wall_s);
  return s;
}

}  // namespace tether
