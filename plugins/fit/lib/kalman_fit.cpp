#include "kalman_fit.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <memory>

#include "cv_likelihood.hpp"
#include "solver_logging.hpp"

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

// Full R: the 2x2 block filter over theta = [log qx, log qy, log Rxx, log Ryy, atanh rho].
struct FullNll {
  const TrackSet* data;
  double scale;
  template <typename T>
  bool operator()(const T* theta, T* cost) const {
    *cost = negative_log_likelihood(*data, noise_from(theta, true)) * T(scale);
    return std::isfinite(value_of(*cost));
  }
};

// Diagonal R: -log L splits exactly into an x and a y part (CvAxisFilter), so each axis is its
// own problem over theta = [log q, log r]: scalar filters, two parameters, fewer iterations.
struct AxisNll {
  const AxisSeries* series;
  double scale;
  template <typename T>
  bool operator()(const T* theta, T* cost) const {
    using std::exp;
    *cost = axis_negative_log_likelihood(*series, exp(theta[0]), exp(theta[1])) * T(scale);
    return std::isfinite(value_of(*cost));
  }
};

// The moments give R well but q poorly when the noise dominates second differences (q T^3 <<
// r): search log q on the likelihood itself, R held, and start from the best. Coarse steps of
// a factor 9 over 9^+-6, then the neighbours a factor 3 either side: 15 evaluations.
double scan_log_q(const AxisSeries& series, double log_q, double r) {
  auto nll = [&](double t) { return axis_negative_log_likelihood(series, std::exp(t), r); };
  double best_t = log_q, best = INFINITY;
  for (int k = -6; k <= 6; ++k) {
    const double t = log_q + k * std::log(9.0), v = nll(t);
    if (v < best) best = v, best_t = t;
  }
  const double centre = best_t;
  for (int k : {-1, 1}) {
    const double t = centre + k * std::log(3.0), v = nll(t);
    if (v < best) best = v, best_t = t;
  }
  return best_t;
}

class Progress : public ceres::IterationCallback {
 public:
  Progress(const std::function<void(int, double)>& f, int first, double offset)
      : f_(f), first_(first), offset_(offset) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (f_) f_(first_ + s.iteration, s.cost + offset_);
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const std::function<void(int, double)>& f_;
  int first_;
  double offset_;
};

// One minimisation and its observed information (the Hessian of the total -log L in theta).
template <int N>
struct Minimum {
  Eigen::Matrix<double, N, N> cov;  ///< inverse observed information
  Eigen::Matrix<double, N, 1> smallest_direction;  ///< eigenvector of the smallest eigenvalue
  double smallest_eigenvalue = NAN;
  bool information_ok = false, converged = false;
  int iterations = 0;
  double nll = 0;  ///< per scored detection, at the optimum
  std::string report;
};

// `theta` in: the start; out: the optimum. Progress reports iterations from `first_iteration`
// and costs plus `cost_offset` (the other axis's share of -log L).
template <int N, typename F>
Minimum<N> minimise(const F& f, int terms, double* theta, const KalmanFitOptions& o,
                    int first_iteration, double cost_offset) {
  Minimum<N> m;
  // -log L is a smooth scalar, not a sum of squares: Ceres' gradient solver (BFGS) with
  // automatic derivatives; the problem takes ownership of the function (Ceres' API).
  ceres::GradientProblem problem(new ceres::AutoDiffFirstOrderFunction<F, N>(new F(f)));
  ceres::GradientProblemSolver::Options options;
  options.line_search_direction_type = ceres::BFGS;
  options.max_num_iterations = o.max_iterations;
  // A relative change of 1e-10 in -log L per detection is far below a standard error (which
  // moves the total by 1/2); the Newton polish below checks convergence statistically.
  options.function_tolerance = 1e-10;
  options.gradient_tolerance = 1e-9;
  options.parameter_tolerance = 1e-10;
  Progress progress(o.progress, first_iteration, cost_offset);
  options.callbacks.push_back(&progress);
  ceres::GradientProblemSolver::Summary summary;
  ceres::Solve(options, problem, theta, &summary);
  m.iterations = static_cast<int>(summary.iterations.size());
  m.report = summary.BriefReport();

  // Observed information by central differences of the exact gradient. Convergence is judged
  // statistically: the Newton step H^-1 g left must be far below the standard errors (Ceres
  // stops on a stalled line search too). Up to a few Newton steps polish the optimum.
  for (int polish = 0; polish < 4; ++polish) {
    Eigen::Matrix<double, N, N> H;
    Eigen::Matrix<double, N, 1> g;
    double c, gp[N], gm[N], g0[N];
    problem.Evaluate(theta, &c, g0);
    const double h = 1e-4;
    for (int j = 0; j < N; ++j) {
      double tp[N], tm[N];
      std::copy(theta, theta + N, tp);
      std::copy(theta, theta + N, tm);
      tp[j] += h;
      tm[j] -= h;
      problem.Evaluate(tp, &c, gp);
      problem.Evaluate(tm, &c, gm);
      for (int i = 0; i < N; ++i) H(i, j) = (gp[i] - gm[i]) / (2 * h) * terms;
      g(j) = g0[j] * terms;
    }
    H = (0.5 * (H + H.transpose())).eval();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(H);
    m.information_ok = eig.info() == Eigen::Success && eig.eigenvalues().minCoeff() > 0 &&
                       H.allFinite();
    if (eig.info() == Eigen::Success) {
      m.smallest_eigenvalue = eig.eigenvalues()(0);
      m.smallest_direction = eig.eigenvectors().col(0);
    }
    if (!m.information_ok) break;
    m.cov = H.inverse();
    const Eigen::Matrix<double, N, 1> step = m.cov * g;
    const double rel = (step.array().abs() / m.cov.diagonal().array().sqrt()).maxCoeff();
    m.converged = rel < 0.01;
    if (m.converged) break;
    double trial[N];
    std::copy(theta, theta + N, trial);
    for (int i = 0; i < N; ++i) trial[i] -= step(i);
    double c_new;
    problem.Evaluate(trial, &c_new, gp);
    if (!(c_new <= c)) break;  // Newton does not help here: keep Ceres' point
    std::copy(trial, trial + N, theta);
    m.iterations += 1;
  }
  problem.Evaluate(theta, &m.nll, nullptr);
  return m;
}

// The parameter that weighs most in the direction of the smallest eigenvalue.
template <int N>
std::string flat_parameter(const Minimum<N>& m, const char* const (&names)[N]) {
  if (std::isnan(m.smallest_eigenvalue)) return names[0];
  int k = 0;
  m.smallest_direction.cwiseAbs().maxCoeff(&k);
  return names[k];
}

KalmanFitResult solve_diagonal(const TrackSet& data, const KalmanFitOptions& o, int terms) {
  KalmanFitResult r;
  r.terms = terms;
  const filters::KalmanCvModel moments = moment_estimate(data);
  const AxisSeries series[2] = {axis_series(data, 0), axis_series(data, 1)};
  double theta[2][2];
  double start_nll[2];
  for (int a = 0; a < 2; ++a) {
    const double rr = moments.R(a, a);
    theta[a][0] = scan_log_q(series[a], std::log(moments.q(a)), rr);
    theta[a][1] = std::log(rr);
    AxisNll{&series[a], 1.0 / terms}(theta[a], &start_nll[a]);
  }
  r.initial_guess.q << std::exp(theta[0][0]), std::exp(theta[1][0]);
  r.initial_guess.R = Eigen::Vector2d(std::exp(theta[0][1]), std::exp(theta[1][1])).asDiagonal();
  r.initial_negative_log_likelihood = (start_nll[0] + start_nll[1]) * terms;

  Minimum<2> m[2];
  r.converged = true;
  for (int a = 0; a < 2; ++a) {
    // While x is fitted, y still sits at its start; then x at its optimum.
    const double other = a == 0 ? start_nll[1] : m[0].nll;
    m[a] = minimise<2>(AxisNll{&series[a], 1.0 / terms}, terms, theta[a], o, r.iterations, other);
    r.iterations += m[a].iterations;
    r.converged = r.converged && m[a].converged;
    r.solver_report += std::string(a == 0 ? "x: " : "; y: ") + m[a].report;
  }
  r.model.q << std::exp(theta[0][0]), std::exp(theta[1][0]);
  r.model.R = Eigen::Vector2d(std::exp(theta[0][1]), std::exp(theta[1][1])).asDiagonal();
  r.negative_log_likelihood = (m[0].nll + m[1].nll) * terms;
  r.information_ok = m[0].information_ok && m[1].information_ok;
  static const char* const x_names[2] = {"qx", "rx"};
  static const char* const y_names[2] = {"qy", "ry"};
  if (!m[0].information_ok) r.flat = flat_parameter<2>(m[0], x_names);
  else if (!m[1].information_ok) r.flat = flat_parameter<2>(m[1], y_names);
  if (r.information_ok) {
    // d value / d log value = value: the delta method on each axis's 2x2 block.
    for (int a = 0; a < 2; ++a) {
      r.q_stderr(a) = std::exp(theta[a][0]) * std::sqrt(m[a].cov(0, 0));
      r.r_stderr(a) = std::exp(theta[a][1]) * std::sqrt(m[a].cov(1, 1));
    }
  }
  return r;
}

KalmanFitResult solve_full(const TrackSet& data, const KalmanFitOptions& o, int terms) {
  // Start from the diagonal fit: the correlation is a small correction on it.
  KalmanFitOptions quiet = o;
  quiet.progress = nullptr;
  const KalmanFitResult diagonal = solve_diagonal(data, quiet, terms);
  KalmanFitResult r;
  r.terms = terms;
  r.initial_guess = diagonal.initial_guess;
  r.initial_negative_log_likelihood = diagonal.initial_negative_log_likelihood;
  double theta[5] = {std::log(diagonal.model.q(0)), std::log(diagonal.model.q(1)),
                     std::log(diagonal.model.R(0, 0)), std::log(diagonal.model.R(1, 1)), 0};
  const FullNll f{&data, 1.0 / terms};
  const Minimum<5> m = minimise<5>(f, terms, theta, o, 0, 0);
  r.iterations = diagonal.iterations + m.iterations;
  r.converged = m.converged;
  r.solver_report = m.report;
  r.model = model_from(theta, true);
  r.negative_log_likelihood = m.nll * terms;
  r.information_ok = m.information_ok;
  static const char* const names[5] = {"qx", "qy", "rx", "ry", "the x-y correlation of R"};
  if (!m.information_ok) r.flat = flat_parameter<5>(m, names);
  if (m.information_ok) {
    // Reported values g = [qx, qy, Rxx, Ryy, Rxy] and their Jacobian in theta.
    Eigen::Matrix<double, 5, 5> J = Eigen::Matrix<double, 5, 5>::Zero();
    for (int i = 0; i < 4; ++i) J(i, i) = std::exp(theta[i]);
    const double rx = std::exp(theta[2]), ry = std::exp(theta[3]), rho = std::tanh(theta[4]);
    const double rxy = rho * std::sqrt(rx * ry);
    J(4, 2) = 0.5 * rxy;  // d rxy / d log rx
    J(4, 3) = 0.5 * rxy;
    J(4, 4) = (1 - rho * rho) * std::sqrt(rx * ry);
    const Eigen::Matrix<double, 5, 5> G = J * m.cov * J.transpose();
    r.q_stderr << std::sqrt(G(0, 0)), std::sqrt(G(1, 1));
    r.r_stderr << std::sqrt(G(2, 2)), std::sqrt(G(3, 3));
    r.rxy_stderr = std::sqrt(G(4, 4));
  }
  return r;
}

// "FILE" or "FILE and N other files": where the data came from, for errors about all of it.
std::string data_files(const TrackSet& data) {
  std::vector<std::string> files;
  for (const Track& t : data.tracks)
    if (std::find(files.begin(), files.end(), t.file) == files.end()) files.push_back(t.file);
  if (files.empty()) return "(no input)";
  if (files.size() == 1) return files[0];
  return files[0] + " and " + std::to_string(files.size() - 1) + " other file(s)";
}

const char* axis_name(int a) { return a == 0 ? "x" : "y"; }

// What the positions of one axis do within the tracks, before fitting: a likelihood without
// noise to find runs off to variance 0 (r = 1e-320 and the like).
struct AxisMotion {
  double scale = 0;       // largest |position|
  double max_step = 0;    // largest change between consecutive detections of a track
  double max_curve = 0;   // largest second difference (position units) of a track
  double median_dt = 0;   // median step between detections
};

AxisMotion axis_motion(const TrackSet& data, int a) {
  AxisMotion m;
  std::vector<double> dts;
  for (const Track& track : data.tracks) {
    const Detection* z[3] = {nullptr, nullptr, nullptr};
    for (const Detection& d : track.steps) {
      if (!d.present) continue;
      m.scale = std::max(m.scale, std::abs(d.z(a)));
      z[0] = z[1];
      z[1] = z[2];
      z[2] = &d;
      if (z[1]) {
        m.max_step = std::max(m.max_step, std::abs(z[2]->z(a) - z[1]->z(a)));
        dts.push_back(z[2]->t - z[1]->t);
      }
      if (z[0]) {
        // The third point against the line through the first two.
        const double h1 = z[1]->t - z[0]->t, h2 = z[2]->t - z[1]->t;
        const double line = z[1]->z(a) + (z[1]->z(a) - z[0]->z(a)) * (h2 / h1);
        m.max_curve = std::max(m.max_curve, std::abs(z[2]->z(a) - line));
      }
    }
  }
  if (!dts.empty()) {
    std::nth_element(dts.begin(), dts.begin() + dts.size() / 2, dts.end());
    m.median_dt = dts[dts.size() / 2];
  }
  return m;
}

void refuse(const TrackSet& data, const std::string& why) {
  throw InputError(data_files(data), 0,
                   "degenerate fit, no model written: " + why);
}

// Refuses data without noise to fit, before any solver runs.
void check_data(const TrackSet& data) {
  AxisMotion m[2] = {axis_motion(data, 0), axis_motion(data, 1)};
  bool still[2], straight[2];
  for (int a = 0; a < 2; ++a) {
    const double tol = 1e-12 * m[a].scale;
    still[a] = m[a].max_step <= tol;
    straight[a] = !still[a] && m[a].max_curve <= tol;
  }
  if (still[0] && still[1])
    refuse(data, "the positions never change: every track stays where it starts, in x and y, "
                 "so there is no measurement noise to fit (r would go to 0); fit tracks of "
                 "moving objects");
  for (int a = 0; a < 2; ++a) {
    const std::string ax = axis_name(a);
    if (still[a])
      refuse(data, "the " + ax + " positions never change within any track, so " + ax +
                       "'s noise cannot be fitted (r" + ax + " would go to 0)");
    if (straight[a])
      refuse(data, "the " + ax + " positions of every track lie exactly on a straight line at "
                   "constant speed (no second difference above " +
                       fmt::format("{:.3g}", m[a].max_curve) + "), so there is no noise to fit "
                       "(r" + ax + " and q" + ax + " would go to 0); noiseless simulated data?");
  }
}

// Refuses an optimum at the edge of the parameter space or not identified.
void check_result(const TrackSet& data, const KalmanFitResult& r, bool full_R) {
  const filters::KalmanCvModel& m = r.model;
  for (int a = 0; a < 2; ++a) {
    const std::string ax = axis_name(a);
    if (!std::isfinite(m.q(a)) || !std::isfinite(m.R(a, a)))
      refuse(data, fmt::format("the fit gives a non-finite value (q{} = {}, r{} = {})", ax,
                               m.q(a), ax, m.R(a, a)));
  }
  if (full_R && !std::isfinite(m.R(0, 1)))
    refuse(data, fmt::format("the fit gives a non-finite rxy ({})", m.R(0, 1)));
  for (int a = 0; a < 2; ++a) {
    const std::string ax = axis_name(a);
    const AxisMotion mo = axis_motion(data, a);
    const double floor = kVarianceFloor * mo.scale * mo.scale;
    if (!(m.R(a, a) > floor))
      refuse(data, fmt::format(
                       "r{} goes to {:.3g}, below the floor {:.3g} (1e-12 of the largest |{}| "
                       "{:.6g}, squared): the {} positions show no measurement noise the "
                       "model can fit",
                       ax, m.R(a, a), floor, ax, mo.scale, ax));
    const double t3 = mo.median_dt * mo.median_dt * mo.median_dt;
    if (!(m.q(a) * t3 > floor))
      refuse(data, fmt::format(
                       "q{} goes to {:.3g}, so that q{} T^3 at the median step T = {:.3g} s is "
                       "below the floor {:.3g}: the {} motion shows no random acceleration "
                       "(constant velocity within the noise); the filter would trust its "
                       "velocity for ever",
                       ax, m.q(a), ax, mo.median_dt, floor, ax));
  }
  if (full_R) {
    const double rho = m.R(0, 1) / std::sqrt(m.R(0, 0) * m.R(1, 1));
    if (!(std::abs(rho) < kMaxCorrelation))
      refuse(data, fmt::format("the x-y correlation of R goes to {:.7g} (beyond +-{}): R is "
                               "singular, x and y carry one noise; fit without --full-r",
                               rho, kMaxCorrelation));
  }
  if (!r.information_ok)
    refuse(data, "the information matrix at the optimum is not positive definite (the "
                 "likelihood is flat along " + r.flat + "), so the data do not determine the "
                 "noise: the standard errors would be NaN; add tracks or longer tracks");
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
  check_data(data);
  quiet_solver_logging();
  KalmanFitResult r =
      options.full_R ? solve_full(data, options, terms) : solve_diagonal(data, options, terms);
  check_result(data, r, options.full_R);
  return r;
}

}  // namespace tether::fit
