// Log-likelihood of position tracks under the constant-velocity Kalman model of kalman_cv
// (colour paper eq. 5-8), by the prediction error decomposition
//   -log L = 1/2 sum_k [ log det S_k + nu_k^T S_k^-1 nu_k + 2 log 2 pi ],
// nu_k = z_k - C xi_{k/k-1}, S_k = C P_{k/k-1} C^T + R.
// The initial state is diffuse (unknown position and velocity): the exact limit after a track's
// first two detections is used, so each track contributes from its third detection on.
// Templated on the scalar so that Ceres can differentiate it (ceres::Jet).
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <vector>

#include "track_data.hpp"

namespace tether::fit {

/// Noise of the model: white-acceleration spectral density per axis q and measurement
/// covariance R.
template <typename T>
struct CvNoise {
  Eigen::Matrix<T, 2, 1> q;
  Eigen::Matrix<T, 2, 2> R;
};

/// The state of the filter with [X, Y, Xdot, Ydot] split into position p and velocity v, and P
/// into 2x2 blocks. A = [[I, T I], [0, I]] acts on whole blocks, so a step is a few 2x2
/// products (the same filter as kalman_cv's 4x4 form, just reordered).
template <typename T>
struct CvBlockFilter {
  Eigen::Matrix<T, 2, 1> p, v;
  Eigen::Matrix<T, 2, 2> Ppp, Ppv, Pvv;  // Pvp = Ppv^T

  /// Exact diffuse start after detections z1 and z2, dt seconds apart: p = z2,
  /// v = (z2 - z1)/dt, Ppp = R, Ppv = R/dt, Pvv = 2R/dt^2 + diag(q) dt/3.
  void start(const Eigen::Vector2d& z1, const Eigen::Vector2d& z2, double dt,
             const CvNoise<T>& n) {
    p = z2.cast<T>();
    v = ((z2 - z1) / dt).cast<T>();
    Ppp = n.R;
    Ppv = n.R / T(dt);
    Pvv = n.R * T(2.0 / (dt * dt));
    Pvv(0, 0) += n.q(0) * T(dt / 3);
    Pvv(1, 1) += n.q(1) * T(dt / 3);
  }

  /// xi = A xi, P = A P A^T + Q(dt) (eq. 7), Q per axis q [[dt^3/3, dt^2/2], [dt^2/2, dt]].
  void predict(double dt, const CvNoise<T>& n) {
    const T h(dt);
    p += h * v;
    const Eigen::Matrix<T, 2, 2> Ppv_old = Ppv;
    Ppp += h * (Ppv_old + Ppv_old.transpose()) + (h * h) * Pvv;
    Ppv += h * Pvv;
    const double t3 = dt * dt * dt / 3, t2 = dt * dt / 2;
    for (int i = 0; i < 2; ++i) {
      Ppp(i, i) += n.q(i) * T(t3);
      Ppv(i, i) += n.q(i) * T(t2);
      Pvv(i, i) += n.q(i) * h;
    }
  }

  /// Measurement update (eq. 8) with z; returns this step's -log likelihood term.
  T update(const Eigen::Vector2d& z, const CvNoise<T>& n) {
    const Eigen::Matrix<T, 2, 1> nu = z.cast<T>() - p;
    const Eigen::Matrix<T, 2, 2> S = Ppp + n.R;
    const T det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
    Eigen::Matrix<T, 2, 2> Si;
    Si << S(1, 1) / det, -S(0, 1) / det, -S(1, 0) / det, S(0, 0) / det;
    // K = P C^T S^-1, split into the position and velocity rows.
    const Eigen::Matrix<T, 2, 2> Kp = Ppp * Si, Kv = Ppv.transpose() * Si;
    p += Kp * nu;
    v += Kv * nu;
    const Eigen::Matrix<T, 2, 2> Ppp_old = Ppp, Ppv_old = Ppv;
    Ppp -= Kp * Ppp_old;
    Ppv -= Kp * Ppv_old;
    Pvv -= Kv * Ppv_old;
    // P - K C P loses symmetry by rounding, and the recursion amplifies it: restore it.
    Ppp = (T(0.5) * (Ppp + Ppp.transpose())).eval();
    Pvv = (T(0.5) * (Pvv + Pvv.transpose())).eval();
    using std::log;
    return T(0.5) * (log(det) + nu.dot(Si * nu)) + T(std::log(2 * M_PI));
  }
};

/// One axis of the filter when R is diagonal: Q and R are then diagonal per axis, P stays
/// block diagonal, and -log L splits exactly into an x and a y part. Scalar [p, v] filter.
template <typename T>
struct CvAxisFilter {
  T p = T(0.0), v = T(0.0), Ppp = T(0.0), Ppv = T(0.0), Pvv = T(0.0);

  void start(double z1, double z2, double dt, const T& q, const T& r) {
    p = T(z2);
    v = T((z2 - z1) / dt);
    Ppp = r;
    Ppv = r / T(dt);
    Pvv = r * T(2.0 / (dt * dt)) + q * T(dt / 3);
  }
  void predict(double dt, const T& q) {
    const T h(dt);
    p += h * v;
    Ppp += T(2.0) * h * Ppv + h * h * Pvv + q * T(dt * dt * dt / 3);
    Ppv += h * Pvv + q * T(dt * dt / 2);
    Pvv += q * h;
  }
  /// Returns this step's -log likelihood term, 1/2 (log S + nu^2/S + log 2 pi).
  T update(double z, const T& r) {
    using std::log;
    const T nu = T(z) - p, S = Ppp + r;
    const T Kp = Ppp / S, Kv = Ppv / S;
    p += Kp * nu;
    v += Kv * nu;
    Pvv -= Kv * Ppv;
    Ppv -= Kp * Ppv;
    Ppp -= Kp * Ppp;
    return T(0.5) * (log(S) + nu * nu / S) + T(0.5 * std::log(2 * M_PI));
  }
};

/// One axis of the detections, packed for the likelihood's inner loop (misses dropped: they
/// only lengthen the next step). A track starts where `dt` is NaN.
struct AxisSeries {
  struct Step {
    double dt, z;
  };
  std::vector<Step> steps;
};

inline AxisSeries axis_series(const TrackSet& data, int axis) {
  AxisSeries s;
  s.steps.reserve(static_cast<size_t>(data.detections()));
  for (const Track& track : data.tracks) {
    double last_t = NAN;
    for (const Detection& d : track.steps) {
      if (!d.present) continue;
      s.steps.push_back({d.t - last_t, d.z(axis)});
      last_t = d.t;
    }
  }
  return s;
}

/// -log L of one axis under diagonal R, from its packed series.
template <typename T>
T axis_negative_log_likelihood(const AxisSeries& series, const T& q, const T& r) {
  T nll(0.0);
  CvAxisFilter<T> f;
  int seen = 0;
  double first = 0;
  for (const AxisSeries::Step& s : series.steps) {
    if (std::isnan(s.dt)) seen = 0;
    if (seen == 0) first = s.z;
    else if (seen == 1) f.start(first, s.z, s.dt, q, r);
    else {
      f.predict(s.dt, q);
      nll += f.update(s.z, r);
    }
    ++seen;
  }
  return nll;
}

/// -log L of one axis (0: x, 1: y) of all tracks under diagonal R.
template <typename T>
T axis_negative_log_likelihood(const TrackSet& data, int axis, const T& q, const T& r) {
  return axis_negative_log_likelihood(axis_series(data, axis), q, r);
}

/// -log L of one track and the number of terms (detections from the third on).
template <typename T>
T track_negative_log_likelihood(const Track& track, const CvNoise<T>& n, int* terms) {
  T nll(0.0);
  CvBlockFilter<T> f;
  int seen = 0;
  double last_t = 0;
  Eigen::Vector2d first = Eigen::Vector2d::Zero();
  for (const Detection& d : track.steps) {
    if (!d.present) continue;  // A(T1) A(T2) = A(T1 + T2) and Q adds up likewise: skip misses
    if (seen == 0) {
      first = d.z;
    } else if (seen == 1) {
      f.start(first, d.z, d.t - last_t, n);
    } else {
      f.predict(d.t - last_t, n);
      nll += f.update(d.z, n);
      ++*terms;
    }
    last_t = d.t;
    ++seen;
  }
  return nll;
}

/// -log L of all tracks; `terms` (if given) receives the number of detections scored.
template <typename T>
T negative_log_likelihood(const TrackSet& data, const CvNoise<T>& n, int* terms = nullptr) {
  T nll(0.0);
  int count = 0;
  for (const Track& t : data.tracks) nll += track_negative_log_likelihood(t, n, &count);
  if (terms) *terms = count;
  return nll;
}

}  // namespace tether::fit
