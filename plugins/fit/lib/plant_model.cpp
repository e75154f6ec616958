#include "plant_model.hpp"

namespace tether::fit {

const char* plant_kind_name(PlantKind k) {
  return k == PlantKind::FirstOrderDeadTime ? "first_order_dead_time" : "integrator_dead_time";
}

std::vector<double> plant_response(const Plant& p, double y0, double w0,
                                   const std::vector<double>& t, const std::vector<double>& u) {
  std::vector<double> y(t.size());
  if (!t.empty())
    simulate_response<double>(p.kind, p.K, p.tau, p.delay, {y0, w0}, t, u, y.data());
  return y;
}

}  // namespace tether::fit
