// The online CNN person tracker (paper Sec. III): trained from scratch on the first box,
// scoring a search region around the last position in one dense pass, updated only when the
// target is found, scanning the whole frame after 0.5 s without it.
#pragma once

#include <array>

#include <memory>
#include <opencv2/core.hpp>
#include <random>
#include <string>
#include <vector>

#include "online_net.hpp"
#include "patch_sampling.hpp"

namespace tether::cnn {

struct TrackerConfig {
  NetConfig net;
  double search_scale = 2.0;      ///< search region / box size, per side
  double found_threshold = 0.5;   ///< class-1 response needed to call it found
  double missing_after_s = 0.5;   ///< below threshold this long: missing mode (whole frame)
  double missing_scan_px = 60000;   ///< missing mode: most resampled pixels scored per frame;
                                    ///< a larger frame is scanned in strips, one per frame
  double refind_threshold = 0.9;  ///< response that ends missing mode (a whole-frame scan
                                  ///< meets more look-alikes than a local search)
  double depth_tolerance_m = 0.25;
  double depth_tolerance_quadratic = 0;  ///< gate at least this x depth^2 wide (stereo error)
  double depth_fraction = 0.7;    ///< share of a window's pixels that must be within tolerance
  int pool_size = 50;             ///< class-1 FIFO
  int negatives = 40;             ///< n: class-0 patches per training set (and class-1 copies)
  int global_negatives = 10;      ///< of the uniform class-0 patches, this many from the whole
                                  ///< frame (what missing mode will scan)
  double poisson_lambda = 1.0;
  double negative_max_iou = 0.3;  ///< a class-0 box overlaps the target at most this much
  int hard_negatives = 10;        ///< of the n class-0 patches, this many are the best-scoring
                                  ///< windows away from the target in the last frame
  double init_jitter = 0.1;       ///< first-frame class-1 copies shifted by up to this many
                                  ///< score strides and resized by up to 3% (0: exact copies)
  double init_accuracy = 0.98;
  int init_max_steps = 300;
  int train_interval = 5;         ///< frames between training rounds
  int train_steps = 2;            ///< Adam steps per round
  bool lockstep = true;           ///< swap each round in exactly train_interval frames later
  int scales = 3;                 ///< box sizes tried per frame (odd), scale_step apart
  double scale_step = 1.05;
  double scale_penalty = 0.2;     ///< logit margin taken off a scaled box's score
  double size_rate = 0.5;         ///< how far the box size moves to the best scale
  double motion_penalty = 1.0;    ///< logit margin off per (offset / box diagonal)^2
  double velocity_rate = 0.1;     ///< constant-velocity search centre: EMA weight (0: off)
  bool scale_from_depth = true;   ///< with depth: box size = init size * init depth / depth
};

struct TrackResult {
  bool present = false;
  cv::Rect2d box;          ///< best window (last position when not present)
  double response = 0;     ///< class-1 probability of the best window
  double depth_m = 0;      ///< median depth in the box centre, 0 unknown
  bool missing_mode = false;
  cv::Rect2d next_search;  ///< where the next frame is searched (whole frame in missing mode)
  int candidates = 0, gated = 0;  ///< windows scored / dropped by the depth gate
};

class CnnTracker {
 public:
  explicit CnnTracker(const TrackerConfig& config);

  /// Trains the network on `box` of the first frame (depth may be empty). Throws
  /// std::invalid_argument for an empty frame, a depth of another size, a box outside it.
  void init(const cv::Mat& bgr, const cv::Mat& depth, const cv::Rect2d& box, double t_s);
  TrackResult track(const cv::Mat& bgr, const cv::Mat& depth, double t_s);
  bool initialised() const { return initialised_; }
  /// Takes the tuning values of `c` (thresholds, search scale, gate, motion penalty) between
  /// two frames; the network and pool settings stay as started.
  void retune(const TrackerConfig& c);

  /// The class-1/class-0 set the next round would train on (tests: class balance).
  TrainingSet make_training_set(const cv::Mat& bgr, const cv::Mat& depth);
  /// Network input of `src` (image continuous coordinates) resampled to `size`.
  cv::Mat region_input(const cv::Mat& bgr, const cv::Mat& depth, const cv::Rect2d& src,
                       cv::Size size, cv::Mat* depth_out = nullptr) const;

  const OnlineNet& net() const { return *net_; }
  OnlineNet& net() { return *net_; }
  const PatchPool& pool() const { return pool_; }
  const TrackerConfig& config() const { return config_; }
  double last_score_ms() const { return last_score_ms_; }
  int updates() const { return updates_; }
  cv::Rect2d box() const;

 private:
  void check_frame(const cv::Mat& bgr, const cv::Mat& depth) const;
  cv::Rect2d search_region(double scale) const;
  cv::Point2d predicted_center() const;
  void schedule_training(const cv::Mat& bgr, const cv::Mat& depth);

  TrackerConfig config_;
  std::unique_ptr<OnlineNet> net_;
  PatchPool pool_;
  PoissonPoolSampler sampler_;
  std::mt19937 rng_;
  bool initialised_ = false, missing_ = false;
  cv::Point2d center_, velocity_;  ///< last found centre; px/s
  cv::Size2d size_, init_size_;
  double depth_ref_ = 0, init_depth_ = 0;
  double last_found_t_ = 0, now_t_ = 0;
  cv::Size image_size_;
  long frame_ = 0, swap_due_ = -1, scan_index_ = 0;
  size_t hypothesis_ = 0;    ///< missing mode with depth: index into kMissingDepthFactors
  double lost_depth_ = 0;    ///< the person's depth when missing mode began
  /// Missing mode with depth: distances tried in turn, as factors of lost_depth_.
  static constexpr std::array<double, 6> kMissingDepthFactors{1.0, 1.3, 1.7, 2.2, 2.8, 0.75};
  int updates_ = 0;
  std::vector<std::pair<float, cv::Rect2d>> scored_;  ///< last frame's windows at scale 1
  double last_score_ms_ = 0;
};

}  // namespace tether::cnn
