// Small pieces the control nodes share: the sample period from stamps and [min, max] params.
#pragma once

#include <tether/params.hpp>

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace tether::control {

/// Sample period T from consecutive message stamps; `fallback` when they do not advance.
struct StampClock {
  int64_t last = 0;
  bool primed = false;
  double period(int64_t stamp_ns, double fallback) {
    double T = fallback;
    if (primed && stamp_ns > last) T = (stamp_ns - last) * 1e-9;
    last = stamp_ns;
    primed = true;
    return T;
  }
};

/// A `[min, max]` list parameter, checked.
inline std::array<double, 2> interval(const Params& p, const std::string& name) {
  const auto v = p.get<std::vector<double>>(name);
  if (v.size() != 2 || !(v[0] <= v[1]))
    throw std::invalid_argument("param '" + name + "' must be [min, max] with min <= max");
  return {v[0], v[1]};
}

}  // namespace tether::control
