// Targets for feeding tracking and control nodes from a test (tether/testing.hpp's Harness):
// a detected face with its person box, a missed detection, and a stamped sequence of them.
#pragma once

#include <tether/testing.hpp>
#include <tether/types.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace tether_test {

/// A present target centred at (x, y) with a w x h person box around it.
inline tether::Target target_at(double x, double y, double w = 40, double h = 100) {
  tether::Target t;
  t.present = true;
  t.center = {x, y};
  t.area = 400;
  t.box = {x - w / 2, y - 10, w, h};
  t.confidence = 1;
  return t;
}

inline tether::Target missed() { return tether::Target{}; }

/// One message to feed, with its stamp.
template <class T>
struct Stamped {
  int64_t stamp_ns;
  T value;
};

using TargetScript = std::vector<Stamped<tether::Target>>;

/// Feeds `messages` into `input` one at a time, running the harness after each (as a source
/// playing them would, one per round). False, and the rest left unfed, once a node failed.
template <class T>
bool play(tether::testing::Harness& h, const std::string& input,
          const std::vector<Stamped<T>>& messages) {
  for (const auto& m : messages) {
    h.feed(input, m.value, m.stamp_ns);
    if (!h.run()) return false;
  }
  return true;
}

}  // namespace tether_test
