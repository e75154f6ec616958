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
  /// The observed information is positive definite (else the standard errors are NaN);
  /// otherwise `flat` names the parameter the likelihood is flattest along (e.g. "qx").
  bool information_ok = false;
  std::string flat;
};

/// Throws InputError (naming the first file) when no track has three detections, and when the
/// fit is degenerate, saying what and why, so that no such model is written: an axis whose
/// positions never change within a track, or lie on straight lines at constant speed (no noise
/// to fit); a variance below the floor (kVarianceFloor times the square of the axis's largest
/// |position|, or for q times T^3 at the median step T) or not finite; R's correlation beyond
/// +-kMaxCorrelation;
/// an information matrix that is not positive definite (the optimum is not identified).
KalmanFitResult fit_kalman(const TrackSet& data, const KalmanFitOptions& options = {});

/// Relative floor of the fitted variances (see fit_kalman): (1e-12 of the positions' scale)^2,
/// far below any sensor's noise (even on UTM coordinates) and far above the rounding of
/// doubles (1e-16 of the scale).
constexpr double kVarianceFloor = 1e-24;
/// Largest |x-y correlation| of a fitted R (--full-r): beyond it R is singular in practice
/// (1 - rho^2 < 2e-4) and the optimum sits where the likelihood is flat in atanh(rho).
constexpr double kMaxCorrelation = 0.9999;

/// Start of the search from moments of second divided differences of the positions, per axis:
/// E[D_k^2] = q (h1+h2)/3 + r (1/h1^2 + (1/h1+1/h2)^2 + 1/h2^2) and the lag-one covariance.
filters::KalmanCvModel moment_estimate(const TrackSet& data);

/// -log L of the data under a model (exact diffuse start per track), and the terms scored.
double negative_log_likelihood(const TrackSet& data, const filters::KalmanCvModel& model,
                               int* terms = nullptr);

}  // namespace tether::fit
