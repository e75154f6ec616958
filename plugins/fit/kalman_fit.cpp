#include "kalman_fit.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>

#include "cv_likelihood.hpp"

namespace tether::fit {
namespace {

// theta = [log qx, log qy, log Rxx, log Ryy (, atanh rho)]: positive variances and a
// correlation in (-1, 1) without bounds, and a scale-free search.
template <typename T>
CvNoise<T> noise_from(const T* theta, bool full_R) {
  using std::exp;
  using std::sqrt;
  using std::tanh;
  CvNoise<T> n;
  n.q << exp(theta[0]), exp(theta[1]);
  const T rx = exp(theta[2]), ry = exp(theta[3]);
  const T rxy = full_R ? tanh(theta[4]) * sqrt(rx * ry) : T(0.0);
  n.R << rx, rxy, rxy, ry;
  return n;
}

filters::KalmanCvModel model_from(const double* theta, bool full_R) {
  const CvNoise<double> n = noise_from(theta, full_R);
  filters::KalmanCvModel m;
  m.q = n.q;
  m.R = n.R;
  return m;
}

double value_of(double v) { return v; }
template <typename J>
double value_of(const J& v) {
  return v.a;
}

// -log L per scored detection: the scale of the objective does not grow with the data. A
// non-finite value (overflow far from the optimum) is refused, so the line search backs off.
// With R diagonal the axes separate (CvAxisFilter): scalar filters, half the parameters each,
// several times less work than the 2x2 blocks; the sum is the same -log L.
template <int N>
struct MeanNll {
  const TrackSet* data;
  double scale;
  template <typename T>
  bool operator()(const T* theta, T* cost) const {
    using std::exp;
    if (N == 4)
      *cost = (axis_negative_log_likelihood(*data, 0, exp(theta[0]), exp(theta[2])) +
               axis_negative_log_likelihood(*data, 1, exp(theta[1]), exp(theta[3]))) *
              T(scale);
    else
      *cost = negative_log_likelihood(*data, noise_from(theta, true)) * T(scale);
    return std::isfinite(value_of(*cost));
  }
};

// The moments give R well but q poorly when the noise dominates second differences (q T^3 <<
// r): scan q per axis on the likelihood itself, R held, and start from the best.
void scan_q(const TrackSet& data, double* theta) {
  for (int a = 0; a < 2; ++a) {
    const double centre = theta[a], r = std::exp(theta[2 + a]);
    double best = INFINITY;
    for (int k = -12; k <= 12; ++k) {
      const double t = centre + k * std::log(3.0);
      const double v = axis_negative_log_likelihood(data, a, std::exp(t), r);
      if (v < best) best = v, theta[a] = t;
    }
  }
}

class Progress : public ceres::IterationCallback {
 public:
  explicit Progress(const std::function<void(int, double)>& f) : f_(f) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (f_) f_(s.iteration, s.cost);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const std::function<void(int, double)>& f_;
};

template <int N>
KalmanFitResult solve(const TrackSet& data, const KalmanFitOptions& o, int terms) {
  KalmanFitResult r;
  r.terms = terms;
  r.initial_guess = moment_estimate(data);
  double theta[5] = {std::log(r.initial_guess.q(0)), std::log(r.initial_guess.q(1)),
                     std::log(r.initial_guess.R(0, 0)), std::log(r.initial_guess.R(1, 1)), 0};
  scan_q(data, theta);
  r.initial_guess = model_from(theta, false);
  const MeanNll<N> f{&data, 1.0 / terms};
  f(theta, &r.initial_negative_log_likelihood);
  r.initial_negative_log_likelihood *= terms;

  // -log L is a smooth scalar, not a sum of squares: Ceres' gradient solver (BFGS) with
  // automatic derivatives; the problem takes ownership of the function (Ceres' API).
  ceres::GradientProblem problem(new ceres::AutoDiffFirstOrderFunction<MeanNll<N>, N>(
      new MeanNll<N>(f)));
  ceres::GradientProblemSolver::Options options;
  options.line_search_direction_type = ceres::BFGS;
  options.max_num_iterations = o.max_iterations;
  options.function_tolerance = 1e-12;
  options.gradient_tolerance = 1e-9;
  options.parameter_tolerance = 1e-10;
  Progress progress(o.progress);
  options.callbacks.push_back(&progress);
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, problem, theta, &summary);
  r.iterations = static_cast<int>(summary.iterations.size());
  r.solver_report = summary.BriefReport();

  // Observed information: Hessian of -log L in theta, by central differences of the exact
  // gradient. Convergence is judged statistically: the Newton step H^-1 g left must be far
  // below the standard errors (Ceres stops on a stalled line search too). Up to a few Newton
  // steps polish the optimum when it is not.
  Eigen::Matrix<double, N, N> H, cov;
  Eigen::Matrix<double, N, 1> g;
  bool information_ok = false;
  for (int polish = 0; polish < 4; ++polish) {
    double c, gp[N], gm[N], g0[N];
    problem.Evaluate(theta, &c, g0);
    const double h = 1e-4;
    for (int j = 0; j < N; ++j) {
      double tp[5], tm[5];
      std::copy(theta, theta + 5, tp);
      std::copy(theta, theta + 5, tm);
      tp[j] += h;
      tm[j] -= h;
      problem.Evaluate(tp, &c, gp);
      problem.Evaluate(tm, &c, gm);
        for (int i = 0; i < N; ++i) H(i, j) = (gp[i] - gm[i]) / (2 * h) * terms;
      g(j) = g0[j] * terms;
    }
    H = (0.5 * (H + H.transpose())).eval();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(H);
    information_ok = eig.info() == Eigen::Success && eig.eigenvalues().minCoeff() > 0;
    if (!information_ok) break;
    cov = H.inverse();
    const Eigen::Matrix<double, N, 1> step = cov * g;
    const double rel = (step.array().abs() / cov.diagonal().array().sqrt()).maxCoeff();
    r.converged = rel < 0.01;
    if (r.converged) break;
    double trial[5];
    std::copy(theta, theta + 5, trial);
    for (int i = 0; i < N; ++i) trial[i] -= step(i);
    double c_new;
    problem.Evaluate(trial, &c_new, gp);
    if (!(c_new <= c)) break;  // Newton does not help here: keep Ceres' point
    std::copy(trial, trial + 5, theta);
    r.iterations += 1;
  }
  r.model = model_from(theta, N == 5);
  {
    double c;
    problem.Evaluate(theta, &c, nullptr);
    r.negative_log_likelihood = c * terms;
  }
  if (information_ok) {
    // Reported values g = [qx, qy, Rxx, Ryy, Rxy] and their Jacobian in theta.
    Eigen::Matrix<double, 5, N> J = Eigen::Matrix<double, 5, N>::Zero();
    for (int i = 0; i < 4; ++i) J(i, i) = std::exp(theta[i]);
    if (N == 5) {
      const double rx = std::exp(theta[2]), ry = std::exp(theta[3]), rho = std::tanh(theta[4]);
      const double rxy = rho * std::sqrt(rx * ry);
      J(4, 2) = 0.5 * rxy;  // d rxy / d log rx
      J(4, 3) = 0.5 * rxy;
      J(4, N - 1) = (1 - rho * rho) * std::sqrt(rx * ry);
    }
    const Eigen::Matrix<double, 5, 5> G = J * cov * J.transpose();
    r.q_stderr << std::sqrt(G(0, 0)), std::sqrt(G(1, 1));
    r.r_stderr << std::sqrt(G(2, 2)), std::sqrt(G(3, 3));
    if (N == 5) r.rxy_stderr = std::sqrt(G(4, 4));
  }
  return r;
}

}  // namespace

double negative_log_likelihood(const TrackSet& data, const filters::KalmanCvModel& model,
                               int* terms) {
  CvNoise<double> n;
  n.q = model.q;
  n.R = model.R;
  return negative_log_likelihood(data, n, terms);
}

filters::KalmanCvModel moment_estimate(const TrackSet& data) {
  // Per axis, regress D_k^2 and D_k D_{k+1} on their expected values (linear in q and r).
  Eigen::Matrix2d AtA[2] = {Eigen::Matrix2d::Zero(), Eigen::Matrix2d::Zero()};
  Eigen::Vector2d Atb[2] = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  double mean_d2[2] = {0, 0}, mean_b = 0, mean_a = 0;
  int count = 0;
  for (const Track& track : data.tracks) {
    std::vector<const Detection*> z;
    for (const Detection& d : track.steps)
      if (d.present) z.push_back(&d);
    Eigen::Vector2d prev_D = Eigen::Vector2d::Zero();
    for (size_t k = 2; k < z.size(); ++k) {
      const double h1 = z[k - 1]->t - z[k - 2]->t, h2 = z[k]->t - z[k - 1]->t;
      const Eigen::Vector2d D = (z[k]->z - z[k - 1]->z) / h2 - (z[k - 1]->z - z[k - 2]->z) / h1;
      const double b = (h1 + h2) / 3;
      const double a = 1 / (h1 * h1) + std::pow(1 / h1 + 1 / h2, 2) + 1 / (h2 * h2);
      for (int ax = 0; ax < 2; ++ax) {
        const Eigen::Vector2d row(b, a);
        AtA[ax] += row * row.transpose();
        Atb[ax] += row * D(ax) * D(ax);
        mean_d2[ax] += D(ax) * D(ax);
      }
      mean_b += b;
      mean_a += a;
      ++count;
      if (k > 2) {
        // Cov(D_{k-1}, D_k): the shared interval h1 gives q h1/6; the two shared detections
        // give the noise part.
        const double h0 = z[k - 2]->t - z[k - 3]->t;
        const double c = h1 / 6;
        const double d = -(1 / h1) * (1 / h1 + 1 / h2) - (1 / h0 + 1 / h1) * (1 / h1);
        for (int ax = 0; ax < 2; ++ax) {
          const Eigen::Vector2d row(c, d);
          AtA[ax] += row * row.transpose();
          Atb[ax] += row * prev_D(ax) * D(ax);
        }
      }
      prev_D = D;
    }
  }
  filters::KalmanCvModel m;
  if (count == 0) return m;
  mean_a /= count;
  mean_b /= count;
  for (int ax = 0; ax < 2; ++ax) {
    mean_d2[ax] /= count;
    Eigen::Vector2d qr = AtA[ax].ldlt().solve(Atb[ax]);
    // Fall back to a small share of the variance when a moment comes out non-positive.
    double q = qr(0), r = qr(1);
    if (!(q > 0)) q = 0.05 * mean_d2[ax] / mean_b;
    if (!(r > 0)) r = 0.05 * mean_d2[ax] / mean_a;
    if (!(q > 0)) q = 1;
    if (!(r > 0)) r = 1;
    m.q(ax) = q;
    m.R(ax, ax) = r;
  }
  m.R(0, 1) = m.R(1, 0) = 0;
  return m;
}

KalmanFitResult fit_kalman(const TrackSet& data, const KalmanFitOptions& options) {
  int terms = 0;
  negative_log_likelihood(data, CvNoise<double>{Eigen::Vector2d::Ones(),
                                                Eigen::Matrix2d::Identity()},
                          &terms);
  if (terms == 0) {
    const std::string file = data.tracks.empty() ? "(no input)" : data.tracks[0].file;
    throw InputError(file, data.tracks.empty() || data.tracks[0].steps.empty()
                               ? 0
                               : data.tracks[0].steps.back().line,
                     "too few detections to fit: " + std::to_string(data.detections()) +
                         " in " + std::to_string(data.tracks.size()) +
                         " track(s); a track needs at least 3 detections (2 start the "
                         "filter, the rest are scored)");
  }
  return options.full_R ? solve<5>(data, options, terms) : solve<4>(data, options, terms);
}

}  // namespace tether::fit
