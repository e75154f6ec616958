#include "gaussian_colour_model.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/LU>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace tether::colour {

double GaussianColourModel::mahalanobis2(const Eigen::Vector2d& zeta) const {
  const Eigen::Vector2d d = zeta - mu;
  return d.dot(Sigma.inverse() * d);
}

double GaussianColourModel::density(const Eigen::Vector2d& zeta) const {
  return std::exp(-0.5 * mahalanobis2(zeta)) / (2 * M_PI * std::sqrt(Sigma.determinant()));
}

bool GaussianColourModel::valid() const {
  return mu.allFinite() && Sigma.allFinite() && mu(0) >= 0 && mu(1) >= 0 && mu.sum() <= 1 &&
         std::abs(Sigma(0, 1) - Sigma(1, 0)) <= 1e-12 + 1e-9 * Sigma.norm() && Sigma(0, 0) > 0 &&
         Sigma(1, 1) > 0 && Sigma.determinant() > 0;
}

void GaussianColourModel::validate(const std::string& what) const {
  if (!valid())
    throw std::invalid_argument(what + ": invalid colour model (mu must lie in the rg triangle, "
                                       "Sigma must be symmetric positive definite)");
}

GaussianColourModel RgStatistics::model(double variance_floor) const {
  GaussianColourModel m;
  if (n <= 0) return m;
  m.mu = {sr / n, sg / n};
  // Eq. 2 with 1/N; clamp tiny negatives from cancellation.
  m.Sigma(0, 0) = std::max(srr / n - m.mu(0) * m.mu(0), 0.0) + variance_floor;
  m.Sigma(1, 1) = std::max(sgg / n - m.mu(1) * m.mu(1), 0.0) + variance_floor;
  m.Sigma(0, 1) = m.Sigma(1, 0) = srg / n - m.mu(0) * m.mu(1);
  return m;
}

namespace {

std::string where(const std::string& path, const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return path + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

GaussianColourModel read_model(const YAML::Node& n, const std::string& path,
                               const std::string& key) {
  if (!n || !n.IsMap())
    throw std::runtime_error(path + ": '" + key + "' missing or not a map {mu: [r, g], sigma: "
                                                  "[[vrr, vrg], [vrg, vgg]]}");
  GaussianColourModel m;
  try {
    const YAML::Node mu = n["mu"], sigma = n["sigma"];
    if (!mu || !mu.IsSequence() || mu.size() != 2)
      throw std::runtime_error("'" + key + ".mu' must be a list [r, g]");
    if (!sigma || !sigma.IsSequence() || sigma.size() != 2 || !sigma[0].IsSequence() ||
        sigma[0].size() != 2 || !sigma[1].IsSequence() || sigma[1].size() != 2)
      throw std::runtime_error("'" + key + ".sigma' must be a 2x2 list [[vrr, vrg], [vgr, vgg]]");
    m.mu = {mu[0].as<double>(), mu[1].as<double>()};
    for (int i = 0; i < 2; ++i)
      for (int j = 0; j < 2; ++j) m.Sigma(i, j) = sigma[i][j].as<double>();
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(where(path, n) + ": '" + key + "': " + e.msg);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(where(path, n) + ": " + e.what());
  }
  if (!m.valid())
    throw std::runtime_error(where(path, n) + ": '" + key +
                             "' is not a valid model: mu in the rg triangle, sigma symmetric "
                             "positive definite");
  return m;
}

double read_number(const YAML::Node& n, const char* key, double def, const std::string& path) {
  if (!n[key]) return def;
  try {
    return n[key].as<double>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error(where(path, n[key]) + ": '" + key + "' must be a number");
  }
}

YAML::Node write_model(const GaussianColourModel& m) {
  YAML::Node n;
  n["mu"].push_back(m.mu(0));
  n["mu"].push_back(m.mu(1));
  n["mu"].SetStyle(YAML::EmitterStyle::Flow);
  for (int i = 0; i < 2; ++i) {
    YAML::Node row;
    row.push_back(m.Sigma(i, 0));
    row.push_back(m.Sigma(i, 1));
    row.SetStyle(YAML::EmitterStyle::Flow);
    n["sigma"].push_back(row);
  }
  n["sigma"].SetStyle(YAML::EmitterStyle::Flow);
  return n;
}

}  // namespace

ColourModelSet ColourModelSet::load_yaml(const std::string& path, const ThresholdCheck& check) {
  YAML::Node root;
  {
    std::ifstream probe(path);
    if (!probe)
      throw std::runtime_error(path + ": cannot open colour model file (write one with "
                                      "`tether colour-model`)");
  }
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) + ": YAML error: " +
                             e.msg);
  }
  const YAML::Node pairs = root["pairs"];
  if (!pairs || !pairs.IsSequence() || pairs.size() == 0)
    throw std::runtime_error(path + ": expected 'pairs:' with at least one {name, face, shirt}");
  ColourModelSet set;
  for (const YAML::Node& p : pairs) {
    if (!p.IsMap()) throw std::runtime_error(where(path, p) + ": each pair must be a map");
    ColourModelPair m;
    m.name = p["name"] ? p["name"].as<std::string>() : "pair" + std::to_string(set.pairs.size());
    m.face = read_model(p["face"], path, m.name + ".face");
    m.shirt = read_model(p["shirt"], path, m.name + ".shirt");
    m.reference_face_area = read_number(p, "reference_face_area", 0, path);
    m.reference_shirt_area = read_number(p, "reference_shirt_area", 0, path);
    m.scene_intensity = read_number(p, "scene_intensity", -1, path);
    m.face_threshold = read_number(p, "face_threshold", 0, path);
    m.shirt_threshold = read_number(p, "shirt_threshold", 0, path);
    if (m.face_threshold < 0 || m.face_threshold >= 1 || m.shirt_threshold < 0 ||
        m.shirt_threshold >= 1)
      throw std::runtime_error(where(path, p) + ": face_threshold and shirt_threshold must lie "
                                                "in [0, 1) (0: the detector's)");
    if (check)
      for (const char* key : {"face_threshold", "shirt_threshold"}) {
        const double v = key[0] == 'f' ? m.face_threshold : m.shirt_threshold;
        if (!p[key] || v == 0) continue;  // 0: the detector's own
        if (const std::string err = check(key, v); !err.empty())
          throw std::runtime_error(where(path, p[key]) + ": '" + key + "' " + err);
      }
    if (set.find(m.name) >= 0)
      throw std::runtime_error(where(path, p) + ": duplicate pair name '" + m.name + "'");
    set.pairs.push_back(m);
  }
  return set;
}

void ColourModelSet::save_yaml(const std::string& path) const {
  YAML::Node root;
  for (const ColourModelPair& p : pairs) {
    YAML::Node n;
    n["name"] = p.name;
    n["face"] = write_model(p.face);
    n["shirt"] = write_model(p.shirt);
    n["reference_face_area"] = p.reference_face_area;
    n["reference_shirt_area"] = p.reference_shirt_area;
    n["scene_intensity"] = p.scene_intensity;
    if (p.face_threshold > 0) n["face_threshold"] = p.face_threshold;
    if (p.shirt_threshold > 0) n["shirt_threshold"] = p.shirt_threshold;
    root["pairs"].push_back(n);
  }
  YAML::Emitter out;
  out.SetDoublePrecision(9);
  out << YAML::Comment("tether colour models: rg chromaticity Gaussians (paper eq. 2)") << root;
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot write colour model file");
  f << out.c_str() << "\n";
}

int ColourModelSet::find(const std::string& name) const {
  for (size_t i = 0; i < pairs.size(); ++i)
    if (pairs[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace tether::colour
