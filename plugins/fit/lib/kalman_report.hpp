// What `tether fit kalman` shows: the text report, the PNG plots of innovations and NIS, and
// the one-line JSON summary of the contract.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "kalman_evaluation.hpp"
#include "kalman_fit.hpp"

namespace tether::fit {

struct KalmanReport {
  filters::KalmanCvModel before_model;  ///< kalman_cv's defaults
  filters::KalmanCvModel model;         ///< fitted, or the one evaluated
  std::optional<KalmanFitResult> fit;   ///< absent for --evaluate
  KalmanEvaluation before, after;
  int files = 0, tracks = 0;
  double seconds = 0;
  /// What was not read of the input (truncated or damaged logs): in the report, and as
  /// "notes" at the end of the JSON when there are any.
  std::vector<std::string> notes;
};

/// Human-readable report (several lines, units named).
std::string format_report(const KalmanReport& r, const std::string& units);
/// The contract's JSON object, keys in the order (no stderr fields without a fit).
nlohmann::ordered_json summary_json(const KalmanReport& r);
/// Writes PREFIX_innovations.png and PREFIX_nis.png; returns their paths.
std::vector<std::string> save_kalman_plots(const KalmanReport& r, const std::string& prefix);

}  // namespace tether::fit
