// Maximum-likelihood fit of kalman_cv's noise (q per axis, R diagonal or full) to position
// tracks, with Ceres, and the standard errors from the inverse Hessian of -log L.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>

#include "kalman_cv_model.hpp"
#include "track_data.hpp"

namespace tether::fit {

struct KalmanFitOptions {
  bool full_R = false;      ///< fit the x-y covariance of R as well
  int max_iterations = 200;
  /// Called once per solver iteration: iteration number and current -log L per sample.
  std::function<void(int, double)> progress;
};

struct KalmanFitResult {
  filters::KalmanCvModel model;
  Eigen::Vector2d q_stderr = Eigen::Vector2d::Constant(NAN);
  Eigen::Vector2d r_stderr = Eigen::Vector2d::Constant(NAN);  ///< of R_xx, R_yy
  double rxy_stderr = NAN;                                    ///< full R only
  double negative_log_likelihood = 0;  ///< at the optimum, all tracks
  double initial_negative_log_likelihood = 0;
  filters::KalmanCvModel initial_guess;  ///< start: moments for R, a likelihood scan for q
  int terms = 0;                       ///< detections scored by the likelihood
  int iterations = 0;
  bool converged = false;
  std::string solver_report;  ///< Ceres' one-line summary
};

/// Throws InputError (naming the first file) when no track has three detections.
KalmanFitResult fit_kalman(const TrackSet& data, const KalmanFitOptions& options = {});

/// Start of the search from moments of second divided differences of the positions, per axis:
/// E[D_k^2] = q (h1+h2)/3 + r (1/h1^2 + (1/h1+1/h2)^2 + 1/h2^2) and the lag-one covariance.
filters::KalmanCvModel moment_estimate(const TrackSet& data);

/// -log L of the data under a model (exact diffuse start per track), and the terms scored.
double negative_log_likelihood(const TrackSet& data, const filters::KalmanCvModel& model,
                               int* terms = nullptr);

}  // namespace tether::fit
