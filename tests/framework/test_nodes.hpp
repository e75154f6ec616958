// Nodes used by the framework tests, linked into the test executables (built-in plugins).
#pragma once

#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <atomic>
#include <map>
#include <mutex>
#include <string>
#include <vector>

namespace tt {

struct Value {
  int64_t v = 0;
};

struct Seen {
  int64_t v, stamp;
  uint64_t seq;
  int64_t hint;  // latest value of the hint input, -1 when none
};

/// What sinks recorded, by node name, and which nodes were stopped.
struct Journal {
  std::mutex m;
  std::map<std::string, std::vector<Seen>> seen;
  std::map<std::string, int> stops;
  void clear() {
    std::lock_guard<std::mutex> l(m);
    seen.clear();
    stops.clear();
  }
};
Journal& journal();

}  // namespace tt

TETHER_MESSAGE_TYPE(tt::Value, "test.Value")
