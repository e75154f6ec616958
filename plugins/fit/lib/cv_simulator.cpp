#include "cv_simulator.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <fstream>
#include <random>
#include <stdexcept>

namespace tether::fit {

TrackSet simulate_cv(const CvSimulation& s) {
  if (s.samples < 1 || s.tracks < 1 || s.tracks > s.samples)
    throw std::invalid_argument("simulate: need samples >= tracks >= 1");
  if (!(s.period_s > 0) || s.jitter < 0 || s.jitter >= 1 || s.miss < 0 || s.miss >= 1)
    throw std::invalid_argument("simulate: need period > 0, 0 <= jitter < 1, 0 <= miss < 1");
  if ((s.q.array() < 0).any()) throw std::invalid_argument("simulate: q must be >= 0");
  Eigen::LLT<Eigen::Matrix2d> Rllt(s.R);
  if (Rllt.info() != Eigen::Success)
    throw std::invalid_argument("simulate: R must be positive definite");
  const Eigen::Matrix2d LR = Rllt.matrixL();

  std::mt19937_64 rng(s.seed);
  std::normal_distribution<double> N01;
  std::uniform_real_distribution<double> U(-1, 1), U01(0, 1);
  TrackSet set;
  for (int k = 0; k < s.tracks; ++k) {
    Track tr;
    tr.file = "sim";
    tr.name = "sim:" + std::to_string(k + 1);
    const int n = s.samples / s.tracks + (k < s.samples % s.tracks ? 1 : 0);
    // State per axis [position, velocity].
    Eigen::Vector2d pos(320, 240), vel(s.speed_std * N01(rng), s.speed_std * N01(rng));
    double t = 0;
    for (int i = 0; i < n; ++i) {
      if (i > 0) {
        const double T = s.period_s * (1 + s.jitter * U(rng));
        // Exact discretisation per axis: Cholesky of q [[T^3/3, T^2/2], [T^2/2, T]] is
        // sqrt(q) [[sqrt(T^3/3), 0], [sqrt(3T)/2, sqrt(T)/2]].
        for (int ax = 0; ax < 2; ++ax) {
          const double a = N01(rng), b = N01(rng), sq = std::sqrt(s.q(ax));
          pos(ax) += T * vel(ax) + sq * std::sqrt(T * T * T / 3) * a;
          vel(ax) += sq * (std::sqrt(3 * T) / 2 * a + std::sqrt(T) / 2 * b);
        }
        t += T;
      }
      Detection d;
      d.t = t;
      d.line = i + 2;
      d.present = !(s.miss > 0 && U01(rng) < s.miss);
      const Eigen::Vector2d e(N01(rng), N01(rng));
      d.z = pos + LR * e;
      tr.steps.push_back(d);
    }
    set.tracks.push_back(std::move(tr));
  }
  return set;
}

void write_track_csv(const TrackSet& data, const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write");
  out.precision(17);
  out << "track,t,x,y\n";
  for (size_t k = 0; k < data.tracks.size(); ++k)
    for (const Detection& d : data.tracks[k].steps) {
      out << k + 1 << "," << d.t << ",";
      if (d.present) out << d.z(0) << "," << d.z(1);
      else out << ",";
      out << "\n";
    }
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace tether::fit
