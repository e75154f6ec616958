// Scores a Kalman model on tracks by running kalman_cv's own filter (tether_kalman_model):
// one-step-ahead innovations, their normalised squares (NIS) with the 95% chi-square
// consistency test, and the prediction RMSE.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "kalman_cv_model.hpp"
#include "track_data.hpp"

namespace tether::fit {

/// Innovation of one scored detection.
struct ScoredInnovation {
  int track = 0;
  double t = 0;
  Eigen::Vector2d nu = Eigen::Vector2d::Zero();  ///< z - C xi_{k/k-1}
  Eigen::Matrix2d S = Eigen::Matrix2d::Identity();
  double nis = 0;  ///< nu^T S^-1 nu, chi-square with 2 dof for a consistent filter
};

struct KalmanEvaluation {
  std::vector<ScoredInnovation> innovations;
  int samples = 0;           ///< detections in the data
  double nis_mean = NAN;
  double nis_lower = NAN;    ///< 95% two-sided acceptance region of the mean NIS
  double nis_upper = NAN;
  bool nis_consistent = false;
  double rmse = NAN;  ///< sqrt(mean |nu|^2): one-step-ahead prediction error, data units
  double negative_log_likelihood = 0;
};

/// Runs KalmanCv per track: started at the first detection with a velocity variance so large
/// that it is diffuse, updated with the second, scored from the third on (as the likelihood).
KalmanEvaluation evaluate_kalman(const TrackSet& data, const filters::KalmanCvModel& model);

}  // namespace tether::fit
