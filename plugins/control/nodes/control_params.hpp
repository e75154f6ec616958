// Small pieces the control nodes share: the sample period from stamps and [min, max] params.
#pragma once

#include <tether/params.hpp>

#include "control_laws.hpp"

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
inline std::array<double, 2> interval(const std::vector<double>& v, const std::string& name) {
  if (v.size() != 2 || !(v[0] <= v[1]))
    throw std::invalid_argument("param '" + name + "' must be [min, max] with min <= max");
  return {v[0], v[1]};
}

/// The PI gains `section` of the gains file `f`; throws when the file lacks the section.
inline GainsFile::Pi pi_gains(const std::string& f, GainsFile::Pi GainsFile::*section,
                              const std::string& section_name, const std::string& plugin) {
  GainsFile::Pi g = GainsFile::load_yaml(f).*section;
  if (!g.present)
    throw std::runtime_error(f + ": " + plugin + " needs the '" + section_name +
                             ": {kp, ki}' section");
  return g;
}

}  // namespace tether::control
