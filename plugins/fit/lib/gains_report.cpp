#include "gains_report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <vector>

#include "plot.hpp"

namespace tether::fit {

std::vector<std::string> save_gain_plots(const ResponseLog& log, const PlantFit& fit,
                                         const StepResponse& before, const StepResponse& after,
                                         const std::string& prefix) {
  const std::string ch = channel_name(log.channel);
  plot::Figure id;
  id.title = fmt::format("{}: measured vs {} (K={:.3g}, tau={:.3g} s, delay={:.3g} s, R2={:.3f})",
                         ch, plant_kind_name(fit.plant.kind), fit.plant.K, fit.plant.tau,
                         fit.plant.delay, fit.r_squared);
  id.xlabel = "t (s)";
  id.ylabel = log.channel == Channel::Pan || log.channel == Channel::Tilt ? "angle (rad)"
              : log.channel == Channel::Rotation                           ? "turn rate (rad/s)"
                                                                           : "speed (m/s)";
  std::vector<double> mt, my;  // the samples with a response
  for (size_t i = 0; i < log.t.size(); ++i)
    if (!std::isnan(log.y[i])) mt.push_back(log.t[i]), my.push_back(log.y[i]);
  id.series = {{"measured", mt, my, true}, {"model", log.t, fit.model, false},
               {"command", log.t, log.u, false}};

  plot::Figure st;
  st.title = fmt::format("{}: closed-loop step on the identified plant, ITAE {:.3g} -> {:.3g}", ch,
                         before.itae, after.itae);
  st.xlabel = "t (s)";
  st.ylabel = "error / step";
  st.series = {{"default gains", before.t, before.e, false},
               {"fitted gains", after.t, after.e, false}};
  st.hlines = {0.0};
  const std::vector<std::string> paths = {prefix + "_" + ch + "_identification.png",
                                          prefix + "_" + ch + "_step.png"};
  plot::save_png(id, paths[0]);
  plot::save_png(st, paths[1]);
  return paths;
}

}  // namespace tether::fit
