// Plant models of the follower's actuators, identified by `tether fit gains`:
//   first order plus dead time   tau y' = -y + K u(t - delay)            (base turn, speed)
//   integrator plus dead time    y' = w, tau w' = -w + K u(t - delay)    (camera head angle)
// The command u is held between samples (zero-order hold). Responses are computed exactly,
// interval by interval, so they are smooth in tau and continuous in the delay; templated so
// Ceres can differentiate them.
#pragma once

#include <cmath>
#include <string>
#include <vector>

namespace tether::fit {

enum class PlantKind { FirstOrderDeadTime, IntegratorDeadTime };
const char* plant_kind_name(PlantKind k);  ///< "first_order_dead_time", "integrator_dead_time"

struct Plant {
  PlantKind kind = PlantKind::FirstOrderDeadTime;
  double K = 1, tau = 0.1, delay = 0;
};

/// State of the plant: y (output) and, for the integrator, the rate w.
template <typename T>
struct PlantState {
  T y, w;
};

/// Advances the state by h seconds with the (delayed) input u constant.
template <typename T>
void advance(PlantKind kind, const T& K, const T& tau, const T& u, const T& h, PlantState<T>* s) {
  using std::exp;
  const T e = exp(-h / tau), target = K * u;
  if (kind == PlantKind::FirstOrderDeadTime) {
    s->y = target + (s->y - target) * e;
  } else {
    s->y += target * h + (s->w - target) * tau * (T(1.0) - e);
    s->w = target + (s->w - target) * e;
  }
}

/// The response at times t[i] to the command u[i] held on [t[i], t[i+1]) and delayed by
/// `delay`, from state s0 at t[0]; before t[0] + delay the plant sees u[0].
template <typename T>
void simulate_response(PlantKind kind, const T& K, const T& tau, const T& delay,
                       PlantState<T> s, const std::vector<double>& t,
                       const std::vector<double>& u, T* y) {
  const size_t n = t.size();
  T now(t[0]);
  T held(u[0]);
  size_t j = 1;  // next command change, effective at t[j] + delay
  for (size_t i = 0; i < n; ++i) {
    const T target(t[i]);
    while (j < n && T(t[j]) + delay <= target) {
      const T at = T(t[j]) + delay;
      if (at > now) advance(kind, K, tau, held, T(at - now), &s), now = at;
      held = T(u[j]);
      ++j;
    }
    if (target > now) advance(kind, K, tau, held, T(target - now), &s), now = target;
    y[i] = s.y;
  }
}

/// Same, in doubles, as a vector.
std::vector<double> plant_response(const Plant& p, double y0, double w0,
                                   const std::vector<double>& t, const std::vector<double>& u);

}  // namespace tether::fit
