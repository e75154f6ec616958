#include "plant_identification.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>

#include "track_data.hpp"

namespace tether::fit {
namespace {

// Residuals y_model(t_i) - y_i; p = [K, log tau, delay], s = [y0, w0].
struct ResponseResiduals {
  const ResponseLog* log;
  PlantKind kind;
  template <typename T>
  bool operator()(const T* p, const T* s, T* r) const {
    using std::exp;
    simulate_response<T>(kind, p[0], exp(p[1]), p[2], PlantState<T>{s[0], s[1]}, log->t, log->u, r);
    // A sample without a response (NaN: a command change between two responses) only
    // shapes the simulated input.
    for (size_t i = 0; i < log->y.size(); ++i)
      r[i] = std::isnan(log->y[i]) ? T(0.0) : r[i] - T(log->y[i]);
    return true;
  }
};

}  // namespace

PlantKind plant_kind_for(Channel c) {
  return c == Channel::Pan || c == Channel::Tilt ? PlantKind::IntegratorDeadTime
                                                 : PlantKind::FirstOrderDeadTime;
}

PlantFit identify_plant(const ResponseLog& log, PlantKind kind, double max_delay_s) {
  const int n = static_cast<int>(log.t.size());
  const double span = log.t.back() - log.t.front();
  int measured = 0;  // samples with a response
  double mean = 0, var = 0, y0 = NAN;
  for (double v : log.y)
    if (!std::isnan(v)) {
      mean += v;
      ++measured;
      if (std::isnan(y0)) y0 = v;
    }
  mean /= std::max(1, measured);
  for (double v : log.y)
    if (!std::isnan(v)) var += (v - mean) * (v - mean);
  var /= std::max(1, measured);

  PlantFit best;
  double best_cost = INFINITY;
  const double max_delay = std::min(max_delay_s, 0.5 * span);
  for (double delay0 : {0.02, 0.08, 0.2, 0.4}) {
    if (delay0 > max_delay) continue;
    for (double tau0 : {0.05, 0.2, 0.8}) {
      double p[3] = {1.0, std::log(tau0), delay0};
      double s[2] = {y0, 0.0};
      ceres::Problem problem;
      // The problem owns the cost function (Ceres' API).
      auto* cost = new ceres::AutoDiffCostFunction<ResponseResiduals, ceres::DYNAMIC, 3, 2>(
          new ResponseResiduals{&log, kind}, n);
      problem.AddResidualBlock(cost, nullptr, p, s);
      problem.SetParameterLowerBound(p, 1, std::log(1e-3));
      problem.SetParameterUpperBound(p, 1, std::log(std::max(1.0, 2 * span)));
      problem.SetParameterLowerBound(p, 2, 0.0);
      problem.SetParameterUpperBound(p, 2, max_delay);
      if (kind == PlantKind::FirstOrderDeadTime) problem.SetManifold(s, new ceres::SubsetManifold(2, {1}));
      ceres::Solver::Options o;
      o.linear_solver_type = ceres::DENSE_QR;
      o.max_num_iterations = 100;
      o.function_tolerance = 1e-12;
      ceres::Solver::Summary sum;
      ceres::Solve(o, &problem, &sum);
      if (!std::isfinite(sum.final_cost) || sum.final_cost >= best_cost) continue;
      best_cost = sum.final_cost;
      best.plant = {kind, p[0], std::exp(p[1]), p[2]};
      best.y0 = s[0];
      best.w0 = kind == PlantKind::FirstOrderDeadTime ? 0 : s[1];

      // Covariance of the estimates: sigma^2 (J^T J)^-1, sigma^2 from the residuals.
      ceres::Covariance::Options co;
      ceres::Covariance cov(co);
      std::vector<std::pair<const double*, const double*>> blocks = {{p, p}};
      best.K_stderr = best.tau_stderr = best.delay_stderr = NAN;
      if (cov.Compute(blocks, &problem)) {
        double c[9];
        cov.GetCovarianceBlock(p, p, c);
        const double sigma2 = 2 * sum.final_cost / std::max(1, measured - 5);
        best.K_stderr = std::sqrt(sigma2 * c[0]);
        best.tau_stderr = best.plant.tau * std::sqrt(sigma2 * c[4]);  // delta method, log tau
        best.delay_stderr = std::sqrt(sigma2 * c[8]);
      }
    }
  }
  if (!std::isfinite(best_cost))
    throw InputError(log.file, 0, std::string("channel '") + channel_name(log.channel) +
                                      "': no plant model fits the log");
  best.model = plant_response(best.plant, best.y0, best.w0, log.t, log.u);
  best.rms_residual = std::sqrt(2 * best_cost / std::max(1, measured));
  best.r_squared = var > 0 ? 1 - 2 * best_cost / std::max(1, measured) / var : 0;
  return best;
}

}  // namespace tether::fit
