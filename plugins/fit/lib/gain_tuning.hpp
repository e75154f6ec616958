// Choice of controller gains that minimise the closed-loop step cost on an identified plant:
// a log-spaced grid, then a pattern search around the best point.
#pragma once

#include "closed_loop.hpp"

namespace tether::fit {

struct GainTuning {
  Gains gains;
  StepResponse step;
  int evaluations = 0;
};

/// kp in [kp_range], k2 in {0} and [k2_range] (log grids), refined by halving pattern steps.
GainTuning tune_gains(const Plant& plant, const LoopSpec& loop, double kp_lo = 0.02,
                      double kp_hi = 50, double k2_lo = 1e-3, double k2_hi = 20);

}  // namespace tether::fit
