#include "plant_identification.hpp"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "solver_logging.hpp"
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

  const std::string channel = std::string("channel '") + channel_name(log.channel) + "'" +
                              (log.source.empty() ? "" : " (" + log.source + ")");
  auto refuse = [&](const std::string& why) {
    throw InputError(log.file, 0,
                     channel + ": degenerate identification, no gains written: " + why);
  };
  if (!(var > 0)) {
    char v[32];
    std::snprintf(v, sizeof v, "%.9g", mean);
    refuse(std::string("the response never changes (it is ") + v +
           " throughout) while the command does, so it says nothing about the plant; is it the "
           "measured response of this actuator?");
  }
  quiet_solver_logging();

  PlantFit best;
  double best_cost = INFINITY;
  const double max_delay = std::min(max_delay_s, 0.5 * span);
  const double tau_min = 1e-3, tau_max = std::max(1.0, 2 * span);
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
      problem.SetParameterLowerBound(p, 1, std::log(tau_min));
      problem.SetParameterUpperBound(p, 1, std::log(tau_max));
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

  // An optimum on a bound, without a covariance, or with K indistinguishable from 0 is set by
  // the search, not by the log: refused, so no gains are tuned on it.
  const Plant& pl = best.plant;
  char text[256];
  if (!std::isfinite(pl.K) || !std::isfinite(pl.tau) || !std::isfinite(pl.delay)) {
    std::snprintf(text, sizeof text, "a non-finite estimate (K = %g, tau = %g, delay = %g)", pl.K,
                  pl.tau, pl.delay);
    refuse(text);
  }
  if (std::isnan(best.K_stderr) || std::isnan(best.tau_stderr) || std::isnan(best.delay_stderr))
    refuse("the log does not determine K, tau and delay apart (their covariance is singular: "
           "the response does not follow the command's changes); log a run with steps or "
           "turns, and check that the response is this actuator's");
  if (!(std::abs(pl.K) > 3 * best.K_stderr)) {
    std::snprintf(text, sizeof text,
                  "the response does not follow the command: K = %.3g +- %.2g is not "
                  "distinguishable from 0 (R2 %.3f)",
                  pl.K, best.K_stderr, best.r_squared);
    refuse(text);
  }
  if (pl.tau <= tau_min * 1.0001) {
    std::snprintf(text, sizeof text,
                  "tau is at its lower bound %g s: the response follows the command faster "
                  "than the log resolves, so tau is set by the bound, not the data",
                  tau_min);
    refuse(text);
  }
  if (pl.tau >= tau_max * 0.9999) {
    std::snprintf(text, sizeof text,
                  "tau is at its upper bound %g s (twice the log's %.3g s): the response is "
                  "too slow for this log to show its time constant; log a longer run",
                  tau_max, span);
    refuse(text);
  }
  if (max_delay > 0 && pl.delay >= max_delay * 0.9999) {
    std::snprintf(text, sizeof text,
                  "the delay is at its upper bound %g s (%s): the response lags the command by "
                  "more, or does not follow it like this model; raise --max-delay or check the "
                  "topics",
                  max_delay, max_delay < max_delay_s ? "half the log's span" : "--max-delay");
    refuse(text);
  }
  return best;
}

}  // namespace tether::fit
