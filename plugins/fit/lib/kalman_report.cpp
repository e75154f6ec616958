#include "kalman_report.hpp"

#include <fmt/format.h>

#include <cmath>

#include "chi_square.hpp"
#include "plot.hpp"

namespace tether::fit {
namespace {

std::string model_text(const filters::KalmanCvModel& m) {
  std::string s = fmt::format("q=[{:.6g}, {:.6g}], r=[{:.6g}, {:.6g}]", m.q(0), m.q(1),
                              m.R(0, 0), m.R(1, 1));
  if (m.R(0, 1) != 0) s += fmt::format(", rxy={:.6g}", m.R(0, 1));
  return s;
}

std::string evaluation_text(const KalmanEvaluation& e) {
  return fmt::format("NIS mean {:.4f} over {} innovations (95% region [{:.4f}, {:.4f}]): {}",
                     e.nis_mean, e.innovations.size(), e.nis_lower, e.nis_upper,
                     e.nis_consistent ? "consistent" : "NOT consistent");
}

}  // namespace

std::string format_report(const KalmanReport& r, const std::string& u) {
  std::string s;
  s += fmt::format("data: {} detections in {} track(s) from {} file(s)\n", r.after.samples,
                   r.tracks, r.files);
  for (const std::string& n : r.notes) s += "note: " + n + "\n";
  if (r.fit) {
    const KalmanFitResult& f = *r.fit;
    s += fmt::format("fit: maximum likelihood, {} innovations, {} iterations, {} ({})\n",
                     f.terms, f.iterations, f.converged ? "converged" : "NOT converged",
                     f.solver_report);
    s += fmt::format("  start (moments, q scanned): {}\n", model_text(f.initial_guess));
    s += fmt::format("estimates (+- 1 standard error):\n");
    s += fmt::format("  qx  = {:.6g} +- {:.3g}  ({}/s^2)^2*s\n", f.model.q(0), f.q_stderr(0), u);
    s += fmt::format("  qy  = {:.6g} +- {:.3g}  ({}/s^2)^2*s\n", f.model.q(1), f.q_stderr(1), u);
    s += fmt::format("  rx  = {:.6g} +- {:.3g}  {}^2\n", f.model.R(0, 0), f.r_stderr(0), u);
    s += fmt::format("  ry  = {:.6g} +- {:.3g}  {}^2\n", f.model.R(1, 1), f.r_stderr(1), u);
    if (!std::isnan(f.rxy_stderr))
      s += fmt::format("  rxy = {:.6g} +- {:.3g}  {}^2\n", f.model.R(0, 1), f.rxy_stderr, u);
    s += fmt::format("  -log L: start {:.6g}, optimum {:.6g}\n", f.initial_negative_log_likelihood,
                     f.negative_log_likelihood);
  } else {
    s += fmt::format("model evaluated: {}\n", model_text(r.model));
  }
  s += fmt::format("before (kalman_cv defaults {}):\n  {}\n  one-step-ahead RMSE {:.6g} {}, "
                   "-log L {:.6g}\n",
                   model_text(r.before_model), evaluation_text(r.before), r.before.rmse, u,
                   r.before.negative_log_likelihood);
  s += fmt::format("after ({}):\n  {}\n  one-step-ahead RMSE {:.6g} {}, -log L {:.6g}\n",
                   model_text(r.model), evaluation_text(r.after), r.after.rmse, u,
                   r.after.negative_log_likelihood);
  return s;
}

nlohmann::ordered_json summary_json(const KalmanReport& r) {
  nlohmann::ordered_json j;
  j["q"] = {r.model.q(0), r.model.q(1)};
  j["r"] = {r.model.R(0, 0), r.model.R(1, 1)};
  if (r.fit) {
    j["q_stderr"] = {r.fit->q_stderr(0), r.fit->q_stderr(1)};
    j["r_stderr"] = {r.fit->r_stderr(0), r.fit->r_stderr(1)};
  }
  j["nis_mean"] = r.after.nis_mean;
  j["nis_consistent"] = r.after.nis_consistent;
  j["rmse_before"] = r.before.rmse;
  j["rmse_after"] = r.after.rmse;
  j["samples"] = r.after.samples;
  j["seconds"] = r.seconds;
  if (!r.notes.empty()) j["notes"] = r.notes;
  return j;
}

std::vector<std::string> save_kalman_plots(const KalmanReport& r, const std::string& prefix) {
  const KalmanEvaluation& e = r.after;
  plot::Figure inn;
  inn.title = "one-step-ahead innovations, fitted model (" + std::to_string(e.innovations.size()) +
              " detections)";
  inn.xlabel = "innovation number (tracks one after another)";
  inn.ylabel = "innovation nu = z - C xi(k|k-1)";
  plot::Series nx{"nu_x", {}, {}, true}, ny{"nu_y", {}, {}, true};
  plot::Series sx{"+2 sqrt(S_xx)", {}, {}, false}, sxm{"-2 sqrt(S_xx)", {}, {}, false};
  for (size_t i = 0; i < e.innovations.size(); ++i) {
    const ScoredInnovation& s = e.innovations[i];
    nx.x.push_back(i), nx.y.push_back(s.nu(0));
    ny.x.push_back(i), ny.y.push_back(s.nu(1));
    sx.x.push_back(i), sx.y.push_back(2 * std::sqrt(s.S(0, 0)));
    sxm.x.push_back(i), sxm.y.push_back(-2 * std::sqrt(s.S(0, 0)));
  }
  inn.series = {nx, ny, sx, sxm};
  inn.hlines = {0.0};

  // NIS per detection and its running mean over W detections, against the chi-square(2W)/W
  // 95% region of such a mean.
  const int W = std::max(1, std::min<int>(50, static_cast<int>(e.innovations.size())));
  plot::Figure nis;
  nis.title = fmt::format("NIS, fitted model: mean {:.3f} ({})", e.nis_mean,
                          e.nis_consistent ? "consistent at 95%" : "not consistent at 95%");
  nis.xlabel = "innovation number";
  nis.ylabel = "NIS (chi-square, 2 dof)";
  plot::Series pts{"NIS", {}, {}, true}, avg{fmt::format("mean of {}", W), {}, {}, false};
  plot::Series before{fmt::format("mean of {}, defaults", W), {}, {}, false};
  double sum = 0, sum_b = 0;
  for (size_t i = 0; i < e.innovations.size(); ++i) {
    pts.x.push_back(i);
    pts.y.push_back(e.innovations[i].nis);
    sum += e.innovations[i].nis;
    if (i < r.before.innovations.size()) sum_b += r.before.innovations[i].nis;
    if (i >= static_cast<size_t>(W)) {
      sum -= e.innovations[i - W].nis;
      if (i - W < r.before.innovations.size()) sum_b -= r.before.innovations[i - W].nis;
    }
    if (i + 1 >= static_cast<size_t>(W)) {
      avg.x.push_back(i), avg.y.push_back(sum / W);
      if (i < r.before.innovations.size())
        before.x.push_back(i), before.y.push_back(sum_b / W);
    }
  }
  nis.series = {pts, avg, before};
  nis.hlines = {2.0, chi_square_quantile(0.025, 2 * W) / W, chi_square_quantile(0.975, 2 * W) / W};

  const std::vector<std::string> paths = {prefix + "_innovations.png", prefix + "_nis.png"};
  plot::save_png(inn, paths[0]);
  plot::save_png(nis, paths[1]);
  return paths;
}

}  // namespace tether::fit
