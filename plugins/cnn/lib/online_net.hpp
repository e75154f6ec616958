// The tracker's small fully convolutional network and its training thread. The header is free
// of libtorch (which is slow to compile): the network lives in online_net.cpp.
//
// A patch of patch_h x patch_w pixels goes through conv 5x5 -> ReLU -> max-pool 2 -> conv 3x3
// -> ReLU -> max-pool 2 -> "fully connected" layer written as a conv whose kernel covers the
// patch's whole feature map -> ReLU -> 1x1 conv to two classes. Applied to a larger region the
// same weights score every window of the region at a stride of 4 px in one forward pass.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <opencv2/core.hpp>
#include <string>
#include <thread>
#include <vector>

namespace tether::cnn {

/// The paper's three inputs: (1) RGB+depth as 4 channels, (2) RGB and depth in two conv
/// streams joined at the fully connected layer, (3) RGB only.
enum class ModelKind { Rgbd, TwoStream, Rgb };

/// "rgb", "rgbd", "two_stream"; throws std::invalid_argument naming the value otherwise.
ModelKind parse_model(const std::string& name);
std::string model_name(ModelKind kind);
inline int model_channels(ModelKind k) { return k == ModelKind::Rgb ? 3 : 4; }

struct NetConfig {
  ModelKind kind = ModelKind::Rgb;
  int patch_h = 32, patch_w = 16;  ///< input patch (multiple of 4, >= 16)
  int conv1 = 16, conv2 = 32, fc = 64;
  double learning_rate = 1e-3;  ///< Adam
  uint64_t seed = 1;
  int score_threads = 1, train_threads = 1;  ///< libtorch intra-op threads per side
};

/// Output stride of the dense score map, in input pixels.
constexpr int kScoreStride = 4;
/// Rows/cols of the score map of a region of `rows` x `cols` input pixels.
cv::Size score_map_size(const NetConfig& c, int rows, int cols);

/// Class-1 patches and class-0 patches, CV_32FC(channels) of patch_h x patch_w each.
struct TrainingSet {
  std::vector<cv::Mat> patches;
  std::vector<int> labels;  ///< 1 target, 0 background
};

/// Immutable weights, made by copying the trainer's; forward passes hold one by shared_ptr,
/// so a swap never changes weights under a pass that is running.
struct Snapshot;
uint64_t snapshot_version(const Snapshot& s);
/// The weights still sum to the checksum taken when the snapshot was made (tests: no tearing).
bool snapshot_intact(const Snapshot& s);

/// Network + training thread. score() and the swap are called from the tracking side; one
/// training round at a time runs on the thread of its own.
class OnlineNet {
 public:
  explicit OnlineNet(const NetConfig& config);
  ~OnlineNet();
  OnlineNet(const OnlineNet&) = delete;
  OnlineNet& operator=(const OnlineNet&) = delete;

  const NetConfig& config() const { return config_; }

  /// Trains on the calling thread until the training accuracy reaches `accuracy` (or
  /// `max_steps` full-batch steps), then publishes the weights and makes them current.
  /// Returns the accuracy reached.
  double train_until(const TrainingSet& set, double accuracy, int max_steps);

  /// Logit margin (class 1 - class 0; the class-1 probability is its sigmoid) of every window
  /// of `region` (CV_32FC(channels)), CV_32F of score_map_size(), with the given weights
  /// (current() when null).
  cv::Mat score(const cv::Mat& region, std::shared_ptr<const Snapshot> weights = nullptr) const;

  /// Starts a round of `steps` steps on the training thread; false when one is still running.
  bool submit(TrainingSet set, int steps);
  bool busy() const { return busy_.load(); }
  /// Waits for the round in flight, if any.
  void wait();
  /// Makes the newest finished round's weights current; false when there is none.
  bool swap_in();

  std::shared_ptr<const Snapshot> current() const;
  /// Newest published weights (what swap_in() would make current), for tests.
  std::shared_ptr<const Snapshot> published() const;

  /// Median-worthy figures: ms of the last training step, rounds finished.
  double last_step_ms() const { return last_step_ms_.load(); }
  std::vector<double> step_ms_history() const;
  int rounds_done() const { return rounds_.load(); }

 private:
  struct Impl;
  void loop();
  void publish_locked();

  NetConfig config_;
  std::unique_ptr<Impl> impl_;  // trainer weights + optimiser: the training thread's only
  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::shared_ptr<const Snapshot> current_, published_;
  TrainingSet job_;
  int job_steps_ = 0;
  bool has_job_ = false, quit_ = false;
  std::atomic<bool> busy_{false};
  std::atomic<double> last_step_ms_{0};
  std::atomic<int> rounds_{0};
  std::vector<double> step_ms_;
  uint64_t version_ = 0;
  std::thread thread_;
};

}  // namespace tether::cnn
