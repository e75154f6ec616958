// Single-Gaussian colour model M = (mu_r, mu_g, Sigma) of one class in rg chromaticity
// (paper eq. 2-3), and the face/shirt model pairs the detector loads from YAML.
#pragma once

#include <Eigen/Core>
#include <functional>
#include <string>
#include <vector>

namespace tether::colour {

struct GaussianColourModel {
  Eigen::Vector2d mu = Eigen::Vector2d::Zero();      ///< (mu_r, mu_g)
  Eigen::Matrix2d Sigma = Eigen::Matrix2d::Zero();  ///< [[v_rr, v_rg], [v_gr, v_gg]]

  /// d^2 = (zeta - mu)^T Sigma^-1 (zeta - mu), the squared Mahalanobis distance (eq. 3).
  double mahalanobis2(const Eigen::Vector2d& zeta) const;
  /// p(zeta | omega) of eq. 3.
  double density(const Eigen::Vector2d& zeta) const;
  /// Finite, mean inside the chromaticity triangle, Sigma symmetric positive definite.
  bool valid() const;
  /// Throws std::invalid_argument, naming `what`, when !valid().
  void validate(const std::string& what) const;
};

/// Running sums for eq. 2 (means and 1/N covariances).
struct RgStatistics {
  double n = 0, sr = 0, sg = 0, srr = 0, srg = 0, sgg = 0;
  void add(double r, double g) {
    n += 1;
    sr += r;
    sg += g;
    srr += r * r;
    srg += r * g;
    sgg += g * g;
  }
  /// The model of eq. 2; a variance floor keeps Sigma invertible for near-uniform samples.
  GaussianColourModel model(double variance_floor = 1e-5) const;
};

/// Face and shirt models for one lighting condition (paper Sec. I-B: interior, daylight).
struct ColourModelPair {
  std::string name = "default";
  GaussianColourModel face, shirt;
  double reference_face_area = 0;   ///< px, measured when the model was built (0: unknown)
  double reference_shirt_area = 0;  ///< px
  double scene_intensity = -1;      ///< mean 1..100 intensity of the training images (-1: unknown)
  /// Thresholds (relative probability, as DetectorConfig) calibrated with the model; 0: use
  /// the detector's.
  double face_threshold = 0, shirt_threshold = 0;
};

/// The pairs a detector can choose from. YAML:
///   pairs:
///     - name: interior
///       face:  {mu: [r, g], sigma: [[vrr, vrg], [vrg, vgg]]}
///       shirt: {mu: [r, g], sigma: [[vrr, vrg], [vrg, vgg]]}
///       reference_face_area: 900
///       reference_shirt_area: 4000
///       scene_intensity: 42
///       face_threshold: 0.1     # optional
///       shirt_threshold: 0.1    # optional
struct ColourModelSet {
  std::vector<ColourModelPair> pairs;

  /// Checks a threshold a pair sets ("face_threshold" or "shirt_threshold"): "" when
  /// acceptable, else what is wrong with it (the node checks them as its parameters).
  using ThresholdCheck = std::function<std::string(const std::string& key, double value)>;

  /// Throws std::runtime_error naming the file, the line and the key on any problem,
  /// including a threshold `check` refuses.
  static ColourModelSet load_yaml(const std::string& path, const ThresholdCheck& check = {});
  void save_yaml(const std::string& path) const;
  /// Index of the pair called `name`, or -1.
  int find(const std::string& name) const;
};

}  // namespace tether::colour
