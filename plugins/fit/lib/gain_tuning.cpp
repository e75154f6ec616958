#include "gain_tuning.hpp"

#include <cmath>

namespace tether::fit {

GainTuning tune_gains(const Plant& plant, const LoopSpec& loop, double kp_lo, double kp_hi,
                      double k2_lo, double k2_hi) {
  GainTuning best;
  best.step.cost = INFINITY;
  auto consider = [&](const Gains& g) {
    ++best.evaluations;
    StepResponse s = simulate_step(plant, loop, g);
    if (s.cost < best.step.cost) best.gains = g, best.step = std::move(s);
  };
  const int nkp = 28, nk2 = 20;
  for (int i = 0; i < nkp; ++i) {
    const double kp = kp_lo * std::pow(kp_hi / kp_lo, i / (nkp - 1.0));
    consider({kp, 0.0});
    for (int j = 0; j < nk2; ++j) consider({kp, k2_lo * std::pow(k2_hi / k2_lo, j / (nk2 - 1.0))});
  }
  // Pattern search in log space (k2 may stay at exactly zero).
  double step = std::log(kp_hi / kp_lo) / (nkp - 1);
  while (step > 1e-3) {
    bool improved = false;
    const Gains c = best.gains;
    for (int dim = 0; dim < 2; ++dim)
      for (double dir : {-1.0, 1.0}) {
        Gains g = c;
        double& v = dim == 0 ? g.kp : g.k2;
        if (v == 0) continue;
        v *= std::exp(dir * step);
        const double before = best.step.cost;
        consider(g);
        improved = improved || best.step.cost < before;
      }
    if (!improved) step /= 2;
  }
  return best;
}

}  // namespace tether::fit
