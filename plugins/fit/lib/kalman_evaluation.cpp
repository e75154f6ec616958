#include "kalman_evaluation.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>

#include "chi_square.hpp"

namespace tether::fit {

KalmanEvaluation evaluate_kalman(const TrackSet& data, const filters::KalmanCvModel& model) {
  KalmanEvaluation e;
  e.samples = data.detections();
  e.innovations.reserve(static_cast<size_t>(e.samples));  // one allocation: no regrowth
  double sq = 0, nis_sum = 0;
  for (size_t ti = 0; ti < data.tracks.size(); ++ti) {
    filters::KalmanCv kf(model);
    const Detection* first = nullptr;
    double last_t = 0;
    int seen = 0;
    for (const Detection& d : data.tracks[ti].steps) {
      if (!d.present) continue;
      if (seen == 0) {
        first = &d;
      } else if (seen == 1) {
        // Diffuse start: a million times the velocity variance two detections leave.
        const double T = d.t - first->t;
        const double v_var = 2 * model.R.diagonal().maxCoeff() / (T * T) + model.q.maxCoeff() * T;
        kf.initialize(first->z, 1e6 * v_var);
        kf.predict(T);
        kf.update(d.z);
      } else {
        kf.predict(d.t - last_t);
        const filters::Innovation inn = kf.update(d.z);
        ScoredInnovation s;
        s.track = static_cast<int>(ti);
        s.t = d.t;
        s.nu = inn.nu;
        s.S = inn.S;
        s.nis = inn.nis();
        e.innovations.push_back(s);
        sq += inn.nu.squaredNorm();
        nis_sum += s.nis;
        e.negative_log_likelihood +=
            0.5 * (std::log(inn.S.determinant()) + s.nis) + std::log(2 * M_PI);
      }
      last_t = d.t;
      ++seen;
    }
  }
  const double n = static_cast<double>(e.innovations.size());
  if (n > 0) {
    e.rmse = std::sqrt(sq / n);
    e.nis_mean = nis_sum / n;
    // n * mean NIS ~ chi-square(2n) when the model is right (two-sided 95%).
    e.nis_lower = chi_square_quantile(0.025, 2 * n) / n;
    e.nis_upper = chi_square_quantile(0.975, 2 * n) / n;
    e.nis_consistent = e.nis_mean >= e.nis_lower && e.nis_mean <= e.nis_upper;
  }
  return e;
}

}  // namespace tether::fit
