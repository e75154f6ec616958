// kalman_cv: smooths the face centre with the paper's constant-velocity Kalman filter
// (eq. 5-8) and predicts the next search window, which a delayed edge feeds back to the
// detector. Missed detections coast on the prediction; after `max_misses` the target is lost
// and the window covers the whole frame.
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>

#include "kalman_cv_model.hpp"

namespace tether::filters {

class KalmanCvNode : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("Constant-velocity Kalman filter on the target centre (colour paper eq. 5-8); "
          "predicts the search window fed back to the detector.");
    meas_ = s.input<Target>("measurement", "detected target (present=false: missed)");
    target_ = s.output<Target>("target", "filtered target; present while tracked or coasting");
    estimate_ = s.output<StateEstimate>("estimate", "state [X, Xdot, Y, Ydot] and P");
    window_ = s.output<Window>("window", "predicted search window for the next frame");
    // q and r are tuned while watching: a change takes effect from the next measurement, the
    // steady-state gain (gain: steady_state) recomputed for the new noise.
    s.param("q", &q_, {2000.0, 2000.0},
            "white-acceleration spectral density per axis [qx, qy], (px/s^2)^2*s")
        .min(0)
        .size(2)
        .on_change([this] { retune(true, false); });
    s.param("r", &r_, {9.0, 9.0}, "measurement variance per axis [rx, ry], px^2")
        .min(1e-9)
        .size(2)
        .on_change([this] { retune(false, true); });
    s.param("model_file", &model_file_, "",
            "YAML model (model/q/r, from `tether fit kalman`); overrides q, r (a later run-time "
            "change of q or r applies on top of it)");
    s.param("gain", &gain_mode_, "full", "full: gain from the propagated P; steady_state: the "
                                         "off-line gain of the paper, per frame period")
        .choices({"full", "steady_state"});
    s.param("window_scale", &window_scale_, 2.0, "search window = person box times this factor")
        .range(1, 20)
        .dynamic();
    s.param("window_sigma", &window_sigma_, 3.0,
            "plus this many predicted position sigmas on each side")
        .range(0, 20)
        .dynamic();
    s.param("min_window", &min_window_, 24.0, "smallest window side, px").range(1, 1e5);
    s.param("max_misses", &max_misses_, 5, "consecutive misses before the target is lost")
        .range(0, 10000)
        .dynamic();
    s.param("gate", &gate_, 0.0, "reject measurements whose innovation NIS exceeds this "
                                 "(chi-square, 2 dof; 13.8 = 99.9%); 0: off")
        .min(0)
        .dynamic();
    s.param("initial_velocity_std", &v0_std_, 100.0, "velocity std at track start, px/s").min(0);
    s.param("default_period", &default_T_, 1.0 / 30, "period used when stamps do not advance, s")
        .range(1e-6, 10);
    s.param("max_period", &max_T_, 2.0, "a gap longer than this restarts the track, s")
        .range(1e-6, 1e6);

    // A model file stands for q and r: it is read when the graph is checked, and its numbers
    // are checked as those parameters are (length, finite, range), with its line and column.
    for (auto [name, spec] : {std::pair{"q", &q_spec_}, std::pair{"r", &r_spec_}}) {
      *spec = *s.find_param(name);
      spec->bind = nullptr;  // only its checks are kept
      spec->on_change = nullptr;
    }
    const std::string file = s.config<std::string>("model_file", "");
    if (!file.empty()) file_model_ = load_model(file);
  }

  void start(const Params&) override {
    KalmanCvModel m;
    if (!model_file_.empty()) {
      m = file_model_ ? *file_model_ : load_model(model_file_);
    } else {
      m.q = {q_[0], q_[1]};
      m.R = Eigen::Vector2d(r_[0], r_[1]).asDiagonal();
    }
    kf_.emplace(m, gain_mode_ == "steady_state" ? KalmanCv::Gain::SteadyState
                                                 : KalmanCv::Gain::Full);
  }

  void process(Context& ctx) override {
    auto z = ctx.get(meas_);
    const int64_t stamp = ctx.stamp_ns();
    double T = default_T_;
    if (last_stamp_ && stamp > *last_stamp_) T = (stamp - *last_stamp_) * 1e-9;
    last_stamp_ = stamp;
    if (T > max_T_) kf_->reset();

    // A detection with a non-finite centre is treated as a miss, never fed to the filter.
    const bool seen = z->present && std::isfinite(z->center.x) && std::isfinite(z->center.y);
    bool used = false;
    if (kf_->initialized()) {
      kf_->predict(T);
      period_ = T;
      if (seen) {
        const Eigen::Vector2d eta(z->center.x, z->center.y);
        if (gate_ <= 0 || kf_->innovation(eta).nis() <= gate_) {
          kf_->update(eta);
          used = true;
        }
      }
    } else if (seen) {
      kf_->initialize({z->center.x, z->center.y}, std::pow(v0_std_, 2));
      period_ = default_T_;
      used = true;
    }
    if (used) {
      misses_ = 0;
      box_ = z->box;
      offset_ = {z->box.x + z->box.width / 2 - z->center.x,
                 z->box.y + z->box.height / 2 - z->center.y};
      area_ = z->area;
      confidence_ = z->confidence;
    } else if (kf_->initialized() && ++misses_ > max_misses_) {
      kf_->reset();
    }

    Target out;
    out.id = z->id;
    out.depth_m = used ? z->depth_m : 0;
    Window w;
    w.full_frame = true;
    if (kf_->initialized()) {
      out.present = true;
      const Eigen::Vector2d c = kf_->position();
      out.center = {c(0), c(1)};
      out.area = area_;
      out.confidence = used ? confidence_ : 0;
      out.box = {c(0) + offset_.x - box_.width / 2, c(1) + offset_.y - box_.height / 2,
                 box_.width, box_.height};
      w = predicted_window();

      StateEstimate e;
      e.x = kf_->x();
      e.P = kf_->P();
      e.labels = {"X", "Xdot", "Y", "Ydot"};
      e.predicted_only = !used;
      ctx.send(estimate_, std::move(e));
    }
    ctx.send(target_, std::move(out));
    ctx.send(window_, std::move(w));
  }

 private:
  // Reads a model file, checking its q and r (r_matrix: its variances) against the q and r
  // declarations, so that a file is refused for what the graph file would be refused for.
  KalmanCvModel load_model(const std::string& file) const {
    return KalmanCvModel::load_yaml(
        file, [this](const std::string& key, const std::vector<double>& values) {
          return (key == "q" ? q_spec_ : r_spec_).check(ParamValue{values});
        });
  }

  // q or r changed while running: the filter uses the new noise model from the next step
  // (the other one stays as it was, a model file's included; a new r is diagonal).
  void retune(bool q, bool r) {
    if (!kf_) return;
    KalmanCvModel m = kf_->model();
    if (q) m.q = {q_[0], q_[1]};
    if (r) m.R = Eigen::Vector2d(r_[0], r_[1]).asDiagonal();
    kf_->set_model(m);
  }

  // Where the person should be next frame: the box moved to the predicted centre, enlarged by
  // window_scale plus window_sigma predicted standard deviations (grows while coasting).
  Window predicted_window() const {
    // One step of eq. 7 ahead, with its covariance, without touching the filter.
    const KalmanCvModel& m = kf_->model();
    const Eigen::Matrix4d A = m.A(period_);
    const Eigen::Vector4d x = A * kf_->x();
    const Eigen::Matrix4d P = A * kf_->P() * A.transpose() + m.Q(period_);
    const Eigen::Vector2d c(x(0), x(2));
    const double sx = std::sqrt(std::max(0.0, P(0, 0)));
    const double sy = std::sqrt(std::max(0.0, P(2, 2)));
    double bw = box_.width, bh = box_.height;
    if (bw <= 0 || bh <= 0) bw = bh = std::sqrt(std::max(area_, 1.0));
    const double w = std::max(min_window_, bw * window_scale_ + 2 * window_sigma_ * sx);
    const double h = std::max(min_window_, bh * window_scale_ + 2 * window_sigma_ * sy);
    Window win;
    win.box = {c(0) + offset_.x - w / 2, c(1) + offset_.y - h / 2, w, h};
    return win;
  }

  Input<Target> meas_;
  Output<Target> target_;
  Output<StateEstimate> estimate_;
  Output<Window> window_;
  std::optional<KalmanCv> kf_;
  std::vector<double> q_, r_;
  std::string model_file_, gain_mode_;
  std::optional<KalmanCvModel> file_model_;  ///< read (and checked) when declared
  ParamSpec q_spec_, r_spec_;                 ///< the q and r declarations, for model files
  double window_scale_ = 2, window_sigma_ = 3, min_window_ = 24, gate_ = 0, v0_std_ = 100;
  double default_T_ = 1.0 / 30, max_T_ = 2, period_ = 1.0 / 30;
  int max_misses_ = 5, misses_ = 0;
  std::optional<int64_t> last_stamp_;
  cv::Rect2d box_;
  cv::Point2d offset_;
  double area_ = 0, confidence_ = 0;
};

}  // namespace tether::filters

TETHER_PLUGIN(tether::filters::KalmanCvNode, "kalman_cv")
