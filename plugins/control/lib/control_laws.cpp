#include "control_laws.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace tether::control {

double SlewLimiter::apply(double u, double T) {
  if (!std::isfinite(u)) u = 0;  // a NaN command must never reach a motor
  u = std::clamp(u, limits_.min_speed, limits_.max_speed);
  const double step = limits_.max_accel * std::max(T, 0.0);
  u = std::clamp(u, last_ - step, last_ + step);
  last_ = u;
  return u;
}

double PdController::update(double x, double T) {
  double y = kp_ * x;  // eq. 9
  if (primed_ && T > 0) y += kd_ * (x - previous_) / T;
  previous_ = x;
  primed_ = true;
  return y;
}

double PiController::update(double e, double T) {
  if (ki_ != 0) {
    const double held = integral_;
    integral_ += e * std::max(T, 0.0);
    const double bound = limit_ / std::abs(ki_);
    integral_ = std::clamp(integral_, -bound, bound);
    // Integrating further into saturation only stores windup to unwind later.
    const double u = kp_ * e + ki_ * integral_;
    if ((u > hi_ && ki_ * e > 0) || (u < lo_ && ki_ * e < 0)) integral_ = held;
  }
  return std::clamp(kp_ * e + ki_ * integral_, lo_, hi_);
}

namespace {

std::string at(const std::string& path, const YAML::Node& n) {
  return path + ":" + std::to_string(n.Mark().line + 1) + ":" + std::to_string(n.Mark().column + 1);
}

double read(const YAML::Node& section, const std::string& path, const std::string& name,
            const std::string& key) {
  const YAML::Node v = section[key];
  if (!v)
    throw std::runtime_error(at(path, section) + ": gains section '" + name + "' lacks '" + key +
                             "'");
  double d = 0;
  try {
    d = v.as<double>();
  } catch (const YAML::Exception&) {
    throw std::runtime_error(at(path, v) + ": '" + name + "." + key + "' must be a number");
  }
  if (!std::isfinite(d))
    throw std::runtime_error(at(path, v) + ": '" + name + "." + key + "' must be finite");
  return d;
}

}  // namespace

GainsFile GainsFile::load_yaml(const std::string& path) {
  std::ifstream in(path);
  if (!in)
    throw std::runtime_error(path + ": cannot open gains file (write one with `tether fit "
                             "gains`, or set the gains as parameters)");
  YAML::Node root;
  try {
    root = YAML::Load(in);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) +
                             ": malformed YAML: " + e.msg);
  }
  if (!root.IsMap())
    throw std::runtime_error(path + ": gains file must be a map with pan/tilt/rotation/speed");
  GainsFile g;
  auto pd = [&](const char* name, Pd& out) {
    if (!root[name]) return;
    if (!root[name].IsMap())
      throw std::runtime_error(at(path, root[name]) + ": '" + name + "' must be {kp: .., kd: ..}");
    out = {read(root[name], path, name, "kp"), read(root[name], path, name, "kd"), true};
  };
  auto pi = [&](const char* name, Pi& out) {
    if (!root[name]) return;
    if (!root[name].IsMap())
      throw std::runtime_error(at(path, root[name]) + ": '" + name + "' must be {kp: .., ki: ..}");
    out = {read(root[name], path, name, "kp"), read(root[name], path, name, "ki"), true};
  };
  pd("pan", g.pan);
  pd("tilt", g.tilt);
  pi("rotation", g.rotation);
  pi("speed", g.speed);
  pi("distance", g.distance);
  pi("column", g.column);
  return g;
}

void GainsFile::save_yaml(const std::string& path) const {
  YAML::Emitter e;
  e << YAML::BeginMap;
  auto pd = [&](const char* name, const Pd& g) {
    if (!g.present) return;
    e << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "kp"
      << YAML::Value << g.kp << YAML::Key << "kd" << YAML::Value << g.kd << YAML::EndMap;
  };
  auto pi = [&](const char* name, const Pi& g) {
    if (!g.present) return;
    e << YAML::Key << name << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "kp"
      << YAML::Value << g.kp << YAML::Key << "ki" << YAML::Value << g.ki << YAML::EndMap;
  };
  pd("pan", pan);
  pd("tilt", tilt);
  pi("rotation", rotation);
  pi("speed", speed);
  pi("distance", distance);
  pi("column", column);
  e << YAML::EndMap;
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write gains file");
  out << e.c_str() << "\n";
}

}  // namespace tether::control
