// Plots of `tether fit gains`: measured vs identified response, and the closed-loop step with
// the default and the fitted gains.
#pragma once

#include <string>
#include <vector>

#include "closed_loop.hpp"
#include "plant_identification.hpp"

namespace tether::fit {

/// Writes PREFIX_CHANNEL_identification.png and PREFIX_CHANNEL_step.png; returns the paths.
std::vector<std::string> save_gain_plots(const ResponseLog& log, const PlantFit& fit,
                                         const StepResponse& before, const StepResponse& after,
                                         const std::string& prefix);

}  // namespace tether::fit
