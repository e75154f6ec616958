#include "closed_loop.hpp"

#include <algorithm>
#include <cmath>

#include "control_laws.hpp"

namespace tether::fit {

bool is_pd(Channel c) { return c == Channel::Pan || c == Channel::Tilt; }

StepResponse simulate_step(const Plant& plant, const LoopSpec& L, const Gains& g) {
  StepResponse r;
  control::PdController pd(g.kp, g.k2);
  control::PiController pi(g.kp, g.k2, L.max_command);
  control::SlewLimiter limiter({L.max_command, L.min_command, L.max_accel});
  const int sub = 10;
  const double dt = L.period_s / sub;
  const int steps = static_cast<int>(std::ceil(L.horizon_s / L.period_s));
  // Commands by controller tick; the plant sees them `delay` later (zero-order hold).
  std::vector<double> sent;
  sent.reserve(steps + 1);
  PlantState<double> s{0, 0};
  double z = 0;  // angle (pan: plant output; rotation: integral of it) or distance travelled
  const double gain = L.channel == Channel::Speed ? 1 / L.ref_distance_m : 1.0;
  int saturated = 0;
  for (int k = 0; k < steps; ++k) {
    const double t = k * L.period_s;
    const double y = plant.kind == PlantKind::IntegratorDeadTime ? s.y : z;
    const double e = L.step - gain * y;
    const double raw = is_pd(L.channel) ? pd.update(e, L.period_s) : pi.update(e, L.period_s);
    const double u = limiter.apply(raw, L.period_s);
    if (std::abs(u - raw) > 1e-9) ++saturated;  // clamped by the speed or slew limit
    sent.push_back(u);
    r.t.push_back(t);
    r.e.push_back(e / L.step);
    r.u.push_back(u);
    r.itae += t * std::abs(e / L.step) * L.period_s;
    r.overshoot = std::max(r.overshoot, -e / L.step);
    for (int i = 0; i < sub; ++i) {
      const double ts = t + i * dt;
      const long tick = static_cast<long>(std::floor((ts - plant.delay) / L.period_s + 1e-9));
      const double ud = tick < 0 ? 0.0 : sent[std::min<long>(tick, k)];
      const double before = s.y;
      advance<double>(plant.kind, plant.K, plant.tau, ud, dt, &s);
      if (plant.kind == PlantKind::FirstOrderDeadTime) z += 0.5 * (before + s.y) * dt;
    }
    if (!std::isfinite(s.y) || std::abs(e) > 1e3 * std::abs(L.step)) {
      r.itae = 1e9;  // diverged
      break;
    }
  }
  r.saturated = static_cast<double>(saturated) / steps;
  r.cost = r.itae * (1 + 100 * std::max(0.0, r.overshoot - L.max_overshoot) +
                     10 * std::max(0.0, r.saturated - L.max_saturated));
  return r;
}

}  // namespace tether::fit
