// Constant-velocity Kalman model of the colour paper (eq. 5-8): state xi = [X, Xdot, Y, Ydot],
// measurement eta = [X, Y]. Pure math, no tether types, so fitting and benchmarks share it.
#pragma once

#include <yaml-cpp/yaml.h>

#include <Eigen/Core>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace tether::filters {

/// Noise model: per-axis white-acceleration spectral density q ((px/s^2)^2 * s) and the
/// measurement covariance R (px^2).
struct KalmanCvModel {
  Eigen::Vector2d q{500.0, 500.0};
  Eigen::Matrix2d R = Eigen::Matrix2d::Identity() * 4.0;

  /// Checks the numbers a file gives for "q" or "r" (r_matrix: its diagonal [rxx, ryy]): ""
  /// when acceptable, else what is wrong (a node checks them as its q and r parameters).
  using ValueCheck =
      std::function<std::string(const std::string& key, const std::vector<double>& values)>;

  /// Reads `model: constant_velocity`, `q: [qx, qy]`, and `r: [rx, ry]` or
  /// `r_matrix: [[rxx, rxy], [rxy, ryy]]`. Throws std::runtime_error naming the file, line
  /// and key on a missing file or a malformed value, or one `check` refuses.
  static KalmanCvModel load_yaml(const std::string& path, const ValueCheck& check = {});
  /// Same, from a parsed node; `source` names it in errors.
  static KalmanCvModel from_yaml(const YAML::Node& node, const std::string& source,
                                 const ValueCheck& check = {});
  /// Writes the YAML read by load_yaml (`r` when R is diagonal, else `r_matrix`).
  void save_yaml(const std::string& path) const;
  /// Throws std::invalid_argument when q < 0, not finite, or R not symmetric positive definite.
  void validate() const;

  /// State transition over a period T seconds (eq. 6).
  Eigen::Matrix4d A(double T) const;
  /// Process noise over T: per axis q * [[T^3/3, T^2/2], [T^2/2, T]].
  Eigen::Matrix4d Q(double T) const;
  /// Measurement matrix (eq. 6): picks X and Y.
  Eigen::Matrix<double, 2, 4> C() const;
};

/// Innovation nu = eta - C xi_{k/k-1} and its covariance S = C P C^T + R.
struct Innovation {
  Eigen::Vector2d nu = Eigen::Vector2d::Zero();
  Eigen::Matrix2d S = Eigen::Matrix2d::Identity();
  /// Squared Mahalanobis distance nu^T S^-1 nu (chi-square, 2 dof, when the model is right).
  double nis() const;
};

/// The discrete Kalman filter on KalmanCvModel: prediction (eq. 7) and update (eq. 8), with the
/// gain either from the propagated covariance or the steady-state gain of the period T.
class KalmanCv {
 public:
  enum class Gain { Full, SteadyState };

  explicit KalmanCv(KalmanCvModel model, Gain gain = Gain::Full);

  /// Starts at position z with zero velocity; P0 = diag(R_xx, var_v, R_yy, var_v).
  void initialize(const Eigen::Vector2d& z, double velocity_variance);
  bool initialized() const { return initialized_; }
  void reset() { initialized_ = false; }

  /// xi_{k/k-1} = A xi_{k-1/k-1} (eq. 7); P = A P A^T + Q. T in seconds, > 0.
  void predict(double T);
  /// Innovation of z against the current prediction, without changing the state (gating).
  Innovation innovation(const Eigen::Vector2d& z) const;
  /// xi_{k/k} = xi_{k/k-1} + K (eta_k - C xi_{k/k-1}) (eq. 8), K = P C^T S^-1 (Full) or the
  /// steady-state gain of the last period (SteadyState); P by the Joseph form. Returns the
  /// innovation used.
  Innovation update(const Eigen::Vector2d& z);

  const Eigen::Vector4d& x() const { return x_; }
  const Eigen::Matrix4d& P() const { return P_; }
  Eigen::Vector2d position() const { return {x_(0), x_(2)}; }
  const KalmanCvModel& model() const { return model_; }
  /// A new noise model from the next step on (state and P kept; the steady-state gains are
  /// recomputed). Throws std::invalid_argument, keeping the old model, when it is invalid.
  void set_model(const KalmanCvModel& model);
  Gain gain_mode() const { return gain_; }

  /// Steady-state prior covariance and gain for period T (discrete Riccati iteration).
  struct SteadyState {
    Eigen::Matrix4d P_prior, P_post;
    Eigen::Matrix<double, 4, 2> K;
  };
  static SteadyState steady_state(const KalmanCvModel& model, double T);

 private:
  const SteadyState& steady_for(double T);

  KalmanCvModel model_;
  Gain gain_;
  Eigen::Vector4d x_ = Eigen::Vector4d::Zero();
  Eigen::Matrix4d P_ = Eigen::Matrix4d::Identity();
  bool initialized_ = false;
  double last_T_ = 0;
  std::map<long long, SteadyState> steady_cache_;  // keyed by T in microseconds
};

}  // namespace tether::filters
