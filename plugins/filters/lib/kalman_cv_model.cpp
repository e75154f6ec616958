#include "kalman_cv_model.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace tether::filters {
namespace {

std::string where(const std::string& source, const YAML::Node& n) {
  std::ostringstream o;
  o << source;
  if (n.Mark().line >= 0) o << ":" << n.Mark().line + 1 << ":" << n.Mark().column + 1;
  return o.str();
}

double number(const YAML::Node& n, const std::string& source, const std::string& key) {
  if (!n.IsScalar())
    throw std::runtime_error(where(source, n) + ": '" + key + "' must be a number");
  try {
    return n.as<double>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error(where(source, n) + ": '" + key + "' must be a number, got '" +
                             n.Scalar() + "'");
  }
}

Eigen::Vector2d pair(const YAML::Node& n, const std::string& source, const std::string& key) {
  if (!n.IsSequence() || n.size() != 2)
    throw std::runtime_error(where(source, n) + ": '" + key +
                             "' must be a list of two numbers [x, y]");
  return {number(n[0], source, key), number(n[1], source, key)};
}

}  // namespace

KalmanCvModel KalmanCvModel::load_yaml(const std::string& path, const ValueCheck& check) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(path + ": cannot open Kalman model file (write one with "
                             "`tether fit kalman --out " + path + "`)");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) +
                             ": malformed YAML: " + e.msg);
  }
  return from_yaml(root, path, check);
}

KalmanCvModel KalmanCvModel::from_yaml(const YAML::Node& root, const std::string& source,
                                       const ValueCheck& check) {
  if (!root.IsMap())
    throw std::runtime_error(source + ": Kalman model must be a YAML map with keys model, q, r");
  if (root["model"] && root["model"].as<std::string>("") != "constant_velocity")
    throw std::runtime_error(where(source, root["model"]) + ": model '" +
                             root["model"].as<std::string>("?") +
                             "' is not supported; expected 'constant_velocity'");
  if (!root["q"]) throw std::runtime_error(source + ": missing key 'q: [qx, qy]'");
  // The element a check refuses is named by its own line and column ("element 2 ..." of a
  // pair; r_matrix: the diagonal entry).
  auto checked = [&](const std::string& key, const YAML::Node& at, const Eigen::Vector2d& v,
                     const YAML::Node& first, const YAML::Node& second) {
    if (!check) return;
    const std::string err = check(key, {v(0), v(1)});
    if (err.empty()) return;
    const YAML::Node& n = err.rfind("element 2", 0) == 0 ? second
                          : err.rfind("element 1", 0) == 0 ? first
                                                            : at;
    throw std::runtime_error(where(source, n) + ": '" + key + "' " + err);
  };
  KalmanCvModel m;
  const YAML::Node q = root["q"];
  m.q = pair(q, source, "q");
  checked("q", q, m.q, q[0], q[1]);
  if (root["r_matrix"]) {
    const YAML::Node r = root["r_matrix"];
    if (!r.IsSequence() || r.size() != 2)
      throw std::runtime_error(where(source, r) +
                               ": 'r_matrix' must be [[rxx, rxy], [rxy, ryy]]");
    Eigen::Vector2d r0 = pair(r[0], source, "r_matrix"), r1 = pair(r[1], source, "r_matrix");
    m.R << r0(0), r0(1), r1(0), r1(1);
    checked("r", r, {r0(0), r1(1)}, r[0][0], r[1][1]);
  } else if (root["r"]) {
    const YAML::Node rn = root["r"];
    Eigen::Vector2d r = pair(rn, source, "r");
    checked("r", rn, r, rn[0], rn[1]);
    m.R = r.asDiagonal();
  } else {
    throw std::runtime_error(source + ": missing key 'r: [rx, ry]' (or 'r_matrix')");
  }
  try {
    m.validate();
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(source + ": " + e.what());
  }
  return m;
}

void KalmanCvModel::save_yaml(const std::string& path) const {
  validate();
  YAML::Emitter e;
  e << YAML::BeginMap << YAML::Key << "model" << YAML::Value << "constant_velocity";
  e << YAML::Key << "q" << YAML::Value << YAML::Flow << YAML::BeginSeq << q(0) << q(1)
    << YAML::EndSeq;
  if (R(0, 1) == 0.0 && R(1, 0) == 0.0) {
    e << YAML::Key << "r" << YAML::Value << YAML::Flow << YAML::BeginSeq << R(0, 0) << R(1, 1)
      << YAML::EndSeq;
  } else {
    e << YAML::Key << "r_matrix" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int i = 0; i < 2; ++i)
      e << YAML::Flow << YAML::BeginSeq << R(i, 0) << R(i, 1) << YAML::EndSeq;
    e << YAML::EndSeq;
  }
  e << YAML::EndMap;
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write Kalman model file");
  out << e.c_str() << "\n";
  if (!out) throw std::runtime_error(path + ": write failed");
}

void KalmanCvModel::validate() const {
  if (!q.allFinite() || (q.array() < 0).any())
    throw std::invalid_argument("q must be finite and >= 0, got [" + std::to_string(q(0)) +
                                ", " + std::to_string(q(1)) + "]");
  if (!R.allFinite() || std::abs(R(0, 1) - R(1, 0)) > 1e-9 * (1 + std::abs(R(0, 1))))
    throw std::invalid_argument("R must be finite and symmetric");
  Eigen::LLT<Eigen::Matrix2d> llt(R);
  if (llt.info() != Eigen::Success || R(0, 0) <= 0 || R(1, 1) <= 0)
    throw std::invalid_argument("R must be positive definite (variances > 0, |rxy| < "
                                "sqrt(rxx*ryy))");
}

Eigen::Matrix4d KalmanCvModel::A(double T) const {
  Eigen::Matrix4d A;
  A << 1, T, 0, 0,
       0, 1, 0, 0,
       0, 0, 1, T,
       0, 0, 0, 1;
  return A;
}

Eigen::Matrix4d KalmanCvModel::Q(double T) const {
  // Continuous white acceleration integrated over one period, per axis.
  Eigen::Matrix2d axis;
  axis << T * T * T / 3, T * T / 2,
          T * T / 2,     T;
  Eigen::Matrix4d Q = Eigen::Matrix4d::Zero();
  Q.block<2, 2>(0, 0) = q(0) * axis;
  Q.block<2, 2>(2, 2) = q(1) * axis;
  return Q;
}

Eigen::Matrix<double, 2, 4> KalmanCvModel::C() const {
  Eigen::Matrix<double, 2, 4> C;
  C << 1, 0, 0, 0,
       0, 0, 1, 0;
  return C;
}

double Innovation::nis() const { return nu.dot(S.ldlt().solve(nu)); }

KalmanCv::KalmanCv(KalmanCvModel model, Gain gain) : model_(std::move(model)), gain_(gain) {
  model_.validate();
}

void KalmanCv::set_model(const KalmanCvModel& model) {
  model.validate();
  model_ = model;
  steady_cache_.clear();
}

void KalmanCv::initialize(const Eigen::Vector2d& z, double velocity_variance) {
  x_ << z(0), 0, z(1), 0;
  P_ = Eigen::Matrix4d::Zero();
  P_(0, 0) = model_.R(0, 0);
  P_(0, 2) = P_(2, 0) = model_.R(0, 1);
  P_(2, 2) = model_.R(1, 1);
  P_(1, 1) = P_(3, 3) = velocity_variance;
  initialized_ = true;
  last_T_ = 0;
}

void KalmanCv::predict(double T) {
  if (!(T > 0) || !std::isfinite(T))
    throw std::invalid_argument("KalmanCv::predict: period T must be > 0 s, got " +
                                std::to_string(T));
  const Eigen::Matrix4d A = model_.A(T);
  x_ = A * x_;  // eq. 7
  // P is propagated in both gain modes, so that it stays honest through missed detections.
  P_ = A * P_ * A.transpose() + model_.Q(T);
  last_T_ = T;
}

Innovation KalmanCv::innovation(const Eigen::Vector2d& z) const {
  const Eigen::Matrix<double, 2, 4> C = model_.C();
  Innovation inn;
  inn.nu = z - C * x_;
  inn.S = C * P_ * C.transpose() + model_.R;
  return inn;
}

Innovation KalmanCv::update(const Eigen::Vector2d& z) {
  const Eigen::Matrix<double, 2, 4> C = model_.C();
  Innovation inn = innovation(z);
  const Eigen::Matrix<double, 4, 2> K = gain_ == Gain::SteadyState && last_T_ > 0
                                             ? steady_for(last_T_).K
                                             : Eigen::Matrix<double, 4, 2>(
                                                   P_ * C.transpose() * inn.S.inverse());
  // Joseph form: valid for any gain (the steady one included) and keeps P symmetric.
  const Eigen::Matrix4d IKC = Eigen::Matrix4d::Identity() - K * C;
  P_ = IKC * P_ * IKC.transpose() + K * model_.R * K.transpose();
  x_ = x_ + K * inn.nu;  // eq. 8
  return inn;
}

KalmanCv::SteadyState KalmanCv::steady_state(const KalmanCvModel& m, double T) {
  const Eigen::Matrix4d A = m.A(T), Q = m.Q(T);
  const Eigen::Matrix<double, 2, 4> C = m.C();
  Eigen::Matrix4d P = Q + Eigen::Matrix4d::Identity() * m.R.trace();
  SteadyState ss;
  for (int i = 0; i < 20000; ++i) {
    const Eigen::Matrix2d S = C * P * C.transpose() + m.R;
    const Eigen::Matrix<double, 4, 2> K = P * C.transpose() * S.inverse();
    const Eigen::Matrix4d post = (Eigen::Matrix4d::Identity() - K * C) * P;
    const Eigen::Matrix4d next = A * post * A.transpose() + Q;
    const double change = (next - P).norm();
    P = 0.5 * (next + next.transpose());
    if (change <= 1e-12 * (1 + P.norm())) break;
  }
  const Eigen::Matrix2d S = C * P * C.transpose() + m.R;
  ss.P_prior = P;
  ss.K = P * C.transpose() * S.inverse();
  ss.P_post = (Eigen::Matrix4d::Identity() - ss.K * C) * P;
  return ss;
}

const KalmanCv::SteadyState& KalmanCv::steady_for(double T) {
  const long long key = std::llround(T * 1e6);
  auto it = steady_cache_.find(key);
  if (it == steady_cache_.end()) {
    if (steady_cache_.size() > 256) steady_cache_.clear();  // bounded under jittery periods
    it = steady_cache_.emplace(key, steady_state(model_, key * 1e-6)).first;
  }
  return it->second;
}

}  // namespace tether::filters
