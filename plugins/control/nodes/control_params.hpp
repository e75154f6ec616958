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
inline std::array<double, 2> interval(const Params& p, const std::string& name) {
  const auto v = p.get<std::vector<double>>(name);
  if (v.size() != 2 || !(v[0] <= v[1]))
    throw std::invalid_argument("param '" + name + "' must be [min, max] with min <= max");
  return {v[0], v[1]};
}

/// PI gains of a base controller: the `kp`/`ki` params, or the `section` of `gains_file` when
/// one is given (the file then must have that section).
inline GainsFile::Pi pi_gains(const Params& p, GainsFile::Pi GainsFile::*section,
                              const std::string& section_name, const std::string& plugin) {
  GainsFile::Pi g{p.get<double>("kp"), p.get<double>("ki"), true};
  if (const std::string f = p.get<std::string>("gains_file"); !f.empty()) {
    g = GainsFile::load_yaml(f).*section;
    if (!g.present)
      throw std::runtime_error(f + ": " + plugin + " needs the '" + section_name +
                               ": {kp, ki}' section");
  }
  return g;
}

}  // namespace tether::control
