// Identification of a plant model from a command/response log by least squares with Ceres:
// minimise sum_i (y_model(t_i) - y_i)^2 over K, tau, the delay and the initial state, from
// several starting delays and time constants (the delay makes the problem non-convex).
#pragma once

#include "plant_model.hpp"
#include "response_log.hpp"

namespace tether::fit {

struct PlantFit {
  Plant plant;
  double y0 = 0, w0 = 0;  ///< initial state
  double K_stderr = NAN, tau_stderr = NAN, delay_stderr = NAN;
  double rms_residual = 0;  ///< response units
  double r_squared = 0;     ///< share of the response variance explained
  std::vector<double> model;  ///< y_model at the log's times
};

/// The plant kind of a channel: the head angle integrates its rate command; the base's
/// measured speeds follow their commands with a lag.
PlantKind plant_kind_for(Channel c);

/// Throws InputError naming the log's file when no start converges to a usable model.
PlantFit identify_plant(const ResponseLog& log, PlantKind kind, double max_delay_s = 1.0);

}  // namespace tether::fit
