#include "robot.hpp"

#include <algorithm>
#include <cmath>

namespace tether::sim {
namespace {

// Unicycle over h with v and w taken constant (their means over the step): an exact arc.
void integrate(Pose2* p, double v, double w, double h) {
  const double dth = w * h;
  if (std::abs(dth) < 1e-9) {
    p->x += v * h * std::cos(p->theta + 0.5 * dth);
    p->y += v * h * std::sin(p->theta + 0.5 * dth);
  } else {
    p->x += v / w * (std::sin(p->theta + dth) - std::sin(p->theta));
    p->y -= v / w * (std::cos(p->theta + dth) - std::cos(p->theta));
  }
  p->theta += dth;
}

double wrap(double a) { return std::remainder(a, 2 * M_PI); }

}  // namespace

Base::Base(const BaseParams& p, const OdometryError& e, Pose2 start, double t0)
    : rotation_(Plant::Kind::FirstOrderDeadTime, p.rotation,
                {p.max_turn_rate, p.max_turn_accel}, t0),
      speed_(Plant::Kind::FirstOrderDeadTime, p.speed, {p.max_speed, p.max_accel}, t0),
      e_(e), pose_(start), now_(t0), rng_(e.seed), next_noise_t_(t0) {}

void Base::command(double t, double linear, double angular) {
  speed_.command(t, linear);
  rotation_.command(t, angular);
}

void Base::advance(double t, double max_step) {
  // The measured velocities' noise is drawn once per call (once per camera frame).
  std::normal_distribution<double> n(0.0, 1.0);
  n_v_ = e_.noise_linear > 0 ? e_.noise_linear * n(rng_) : 0;
  n_w_ = e_.noise_angular > 0 ? e_.noise_angular * n(rng_) : 0;
  while (now_ < t) {
    const double next = std::min(t, now_ + max_step), h = next - now_;
    const double v0 = speed_.y(), w0 = rotation_.y();
    speed_.advance(next, max_step);
    rotation_.advance(next, max_step);
    const double v = 0.5 * (v0 + speed_.y()), w = 0.5 * (w0 + rotation_.y());
    integrate(&pose_, v, w, h);
    // The wheels report only while they turn: a robot standing still does not drift.
    const bool moving = std::abs(v) > 1e-4 || std::abs(w) > 1e-4;
    if (moving)
      integrate(&odom_, v * (1 + e_.scale) + n_v_, w * (1 + e_.scale) + e_.heading_drift + n_w_, h);
    now_ = next;
  }
  pose_.theta = wrap(pose_.theta);
  odom_.theta = wrap(odom_.theta);
}

Head::Head(const HeadParams& p, double t0)
    : p_(p),
      pan_(Plant::Kind::IntegratorDeadTime, p.pan, {p.max_pan_rate, 0, -p.pan_range, p.pan_range}, t0),
      tilt_(Plant::Kind::IntegratorDeadTime, p.tilt,
            {p.max_tilt_rate, 0, -p.tilt_range, p.tilt_range}, t0) {
  pan_.position_gain = tilt_.position_gain = p.position_gain;
}

void Head::command(double t, double pan, double tilt, bool rates) {
  if (!rates) {
    pan = std::clamp(pan, -p_.pan_range, p_.pan_range);
    tilt = std::clamp(tilt, -p_.tilt_range, p_.tilt_range);
  }
  pan_.command(t, pan, !rates);
  tilt_.command(t, tilt, !rates);
}

void Head::advance(double t, double max_step) {
  pan_.advance(t, max_step);
  tilt_.advance(t, max_step);
}

double Head::quantise(double a) const {
  return p_.resolution > 0 ? std::round(a / p_.resolution) * p_.resolution : a;
}

}  // namespace tether::sim
