// The only file of the tracker that includes libtorch.
#include "online_net.hpp"

#include <ATen/CPUGeneratorImpl.h>
#include <ATen/Parallel.h>
#include <torch/torch.h>

#include <chrono>
#include <cmath>
#include <stdexcept>

namespace tether::cnn {

ModelKind parse_model(const std::string& name) {
  if (name == "rgb") return ModelKind::Rgb;
  if (name == "rgbd") return ModelKind::Rgbd;
  if (name == "two_stream") return ModelKind::TwoStream;
  throw std::invalid_argument("unknown model '" + name + "': use rgb, rgbd or two_stream");
}

std::string model_name(ModelKind kind) {
  switch (kind) {
    case ModelKind::Rgb: return "rgb";
    case ModelKind::Rgbd: return "rgbd";
    case ModelKind::TwoStream: return "two_stream";
  }
  return "?";
}

namespace {

// Feature map side after conv5 -> pool2 -> conv3 -> pool2 (valid convolutions, floor pooling).
int feature_side(int n) { return ((n - 4) / 2 - 2) / 2; }

void set_threads(int n) {
  // OpenMP's thread count is per calling thread: set it on whichever thread runs the pass.
  if (at::get_num_threads() != n) at::set_num_threads(n);
}

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

cv::Size score_map_size(const NetConfig& c, int rows, int cols) {
  const int kh = feature_side(c.patch_h), kw = feature_side(c.patch_w);
  return cv::Size(std::max(0, feature_side(cols) - kw + 1), std::max(0, feature_side(rows) - kh + 1));
}

struct Snapshot {
  uint64_t version = 0;
  std::vector<torch::Tensor> w;
  double checksum = 0;
};

namespace {
double checksum_of(const std::vector<torch::Tensor>& w) {
  double s = 0;
  for (const auto& t : w) s += t.to(torch::kDouble).abs().sum().item<double>();
  return s;
}
}  // namespace

uint64_t snapshot_version(const Snapshot& s) { return s.version; }
bool snapshot_intact(const Snapshot& s) {
  torch::NoGradGuard ng;
  return checksum_of(s.w) == s.checksum;
}

struct OnlineNet::Impl {
  std::vector<torch::Tensor> w;  // trainable; see forward() for the order
  std::unique_ptr<torch::optim::Adam> opt;
};

namespace {

// Weight order: [conv1 w, b, conv2 w, b, (depth conv1 w, b, depth conv2 w, b,) fc w, b, out w, b].
torch::Tensor stream(const torch::Tensor& x, const std::vector<torch::Tensor>& w, size_t i) {
  auto h = torch::relu(torch::conv2d(x, w[i], w[i + 1]));
  h = torch::max_pool2d(h, 2);
  h = torch::relu(torch::conv2d(h, w[i + 2], w[i + 3]));
  return torch::max_pool2d(h, 2);
}

torch::Tensor forward(ModelKind kind, const std::vector<torch::Tensor>& w, const torch::Tensor& x) {
  torch::Tensor h;
  size_t i = 4;
  if (kind == ModelKind::TwoStream) {
    // Two streams, joined where the fully connected layer takes both feature maps.
    h = torch::cat({stream(x.slice(1, 0, 3), w, 0), stream(x.slice(1, 3, 4), w, 4)}, 1);
    i = 8;
  } else {
    h = stream(x, w, 0);
  }
  h = torch::relu(torch::conv2d(h, w[i], w[i + 1]));
  return torch::conv2d(h, w[i + 2], w[i + 3]);
}

// He-uniform weights and zero biases from the tracker's own generator, so that runs repeat
// whatever else uses torch's global one.
std::vector<torch::Tensor> init_weights(const NetConfig& c) {
  auto gen = at::make_generator<at::CPUGeneratorImpl>(c.seed);
  const int kh = feature_side(c.patch_h), kw = feature_side(c.patch_w);
  std::vector<torch::Tensor> w;
  auto layer = [&](int out, int in, int h, int wd) {
    const double bound = std::sqrt(6.0 / (in * h * wd));
    w.push_back((torch::rand({out, in, h, wd}, gen) * 2 - 1) * bound);
    w.push_back(torch::zeros({out}));
  };
  const int in = c.kind == ModelKind::Rgb ? 3 : (c.kind == ModelKind::Rgbd ? 4 : 3);
  layer(c.conv1, in, 5, 5);
  layer(c.conv2, c.conv1, 3, 3);
  int joined = c.conv2;
  if (c.kind == ModelKind::TwoStream) {
    layer(c.conv1 / 2, 1, 5, 5);
    layer(c.conv2 / 2, c.conv1 / 2, 3, 3);
    joined += c.conv2 / 2;
  }
  layer(c.fc, joined, kh, kw);
  layer(2, c.fc, 1, 1);
  for (auto& t : w) t.set_requires_grad(true);
  return w;
}

torch::Tensor to_batch(const std::vector<cv::Mat>& patches, int h, int w, int ch) {
  auto x = torch::empty({static_cast<long>(patches.size()), h, w, ch});
  float* dst = x.data_ptr<float>();
  const size_t n = static_cast<size_t>(h) * w * ch;
  for (const auto& p : patches) {
    if (p.rows != h || p.cols != w || p.channels() != ch || p.depth() != CV_32F)
      throw std::invalid_argument("training patch of the wrong size or type");
    cv::Mat c = p.isContinuous() ? p : p.clone();
    std::memcpy(dst, c.ptr<float>(), n * sizeof(float));
    dst += n;
  }
  return x.permute({0, 3, 1, 2}).contiguous();
}

}  // namespace

OnlineNet::OnlineNet(const NetConfig& config) : config_(config), impl_(std::make_unique<Impl>()) {
  if (config.patch_h < 16 || config.patch_w < 16 || config.patch_h % 4 || config.patch_w % 4)
    throw std::invalid_argument("patch size " + std::to_string(config.patch_h) + "x" +
                                std::to_string(config.patch_w) +
                                " must be multiples of 4, at least 16x16");
  impl_->w = init_weights(config);
  impl_->opt = std::make_unique<torch::optim::Adam>(
      impl_->w, torch::optim::AdamOptions(config.learning_rate));
  {
    std::lock_guard<std::mutex> lock(mu_);
    publish_locked();
    current_ = published_;
  }
  thread_ = std::thread([this] { loop(); });
}

OnlineNet::~OnlineNet() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    quit_ = true;
  }
  cv_.notify_all();
  thread_.join();
}

void OnlineNet::publish_locked() {
  torch::NoGradGuard ng;
  auto s = std::make_shared<Snapshot>();
  s->version = ++version_;
  for (const auto& t : impl_->w) s->w.push_back(t.detach().clone());
  s->checksum = checksum_of(s->w);
  published_ = std::move(s);
}

namespace {
// One full-batch Adam step; returns the training accuracy before the step.
double train_step(ModelKind kind, std::vector<torch::Tensor>& w, torch::optim::Adam& opt,
                  const torch::Tensor& x, const torch::Tensor& y, double* loss_out = nullptr) {
  opt.zero_grad();
  auto logits = forward(kind, w, x).flatten(1);
  auto loss = torch::nn::functional::cross_entropy(logits, y);
  loss.backward();
  opt.step();
  if (loss_out) *loss_out = loss.item<double>();
  return logits.argmax(1).eq(y).to(torch::kDouble).mean().item<double>();
}
}  // namespace

double OnlineNet::train_until(const TrainingSet& set, double accuracy, int max_steps) {
  wait();
  set_threads(config_.train_threads);
  const int ch = model_channels(config_.kind);
  auto x = to_batch(set.patches, config_.patch_h, config_.patch_w, ch);
  auto y = torch::tensor(std::vector<int64_t>(set.labels.begin(), set.labels.end()));
  double acc = 0, loss = 1;
  // Until the accuracy is high and the loss small: the paper trains to (over-)fit this set,
  // and a barely separated first set leaves every window near 0.5.
  for (int s = 0; s < max_steps && (acc < accuracy || loss > 0.02); ++s)
    acc = train_step(config_.kind, impl_->w, *impl_->opt, x, y, &loss);
  std::lock_guard<std::mutex> lock(mu_);
  publish_locked();
  current_ = published_;
  return acc;
}

cv::Mat OnlineNet::score(const cv::Mat& region, std::shared_ptr<const Snapshot> weights) const {
  if (!weights) weights = current();
  const int ch = model_channels(config_.kind);
  if (region.depth() != CV_32F || region.channels() != ch)
    throw std::invalid_argument("score: region must be float with " + std::to_string(ch) + " channels");
  const cv::Size out = score_map_size(config_, region.rows, region.cols);
  if (out.area() == 0) return cv::Mat(out, CV_32F);
  set_threads(config_.score_threads);
  torch::NoGradGuard ng;
  cv::Mat c = region.isContinuous() ? region : region.clone();
  auto x = torch::from_blob(c.data, {1, c.rows, c.cols, ch}, torch::kFloat).permute({0, 3, 1, 2});
  // l1 - l0: the class-1 probability is its sigmoid; margins rank without saturating at 1.
  auto l = forward(config_.kind, weights->w, x.contiguous())[0];
  auto p = (l[1] - l[0]).contiguous();
  cv::Mat m(out, CV_32F);
  std::memcpy(m.data, p.data_ptr<float>(), out.area() * sizeof(float));
  return m;
}

bool OnlineNet::submit(TrainingSet set, int steps) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (has_job_ || busy_) return false;
    job_ = std::move(set);
    job_steps_ = steps;
    has_job_ = true;
    busy_ = true;
  }
  cv_.notify_all();
  return true;
}

void OnlineNet::wait() {
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [this] { return !has_job_ && !busy_; });
}

bool OnlineNet::swap_in() {
  std::lock_guard<std::mutex> lock(mu_);
  if (!published_ || published_ == current_) return false;
  current_ = published_;
  return true;
}

std::shared_ptr<const Snapshot> OnlineNet::current() const {
  std::lock_guard<std::mutex> lock(mu_);
  return current_;
}

std::shared_ptr<const Snapshot> OnlineNet::published() const {
  std::lock_guard<std::mutex> lock(mu_);
  return published_;
}

std::vector<double> OnlineNet::step_ms_history() const {
  std::lock_guard<std::mutex> lock(mu_);
  return step_ms_;
}

void OnlineNet::loop() {
  bool threads_set = false;
  for (;;) {
    TrainingSet job;
    int steps = 0;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [this] { return has_job_ || quit_; });
      if (quit_) return;
      job = std::move(job_);
      steps = job_steps_;
      has_job_ = false;
    }
    if (!threads_set) {
      set_threads(config_.train_threads);
      threads_set = true;
    }
    const int ch = model_channels(config_.kind);
    auto x = to_batch(job.patches, config_.patch_h, config_.patch_w, ch);
    auto y = torch::tensor(std::vector<int64_t>(job.labels.begin(), job.labels.end()));
    std::vector<double> times;
    for (int s = 0; s < steps; ++s) {
      const double t0 = now_ms();
      train_step(config_.kind, impl_->w, *impl_->opt, x, y);
      times.push_back(now_ms() - t0);
    }
    {
      std::lock_guard<std::mutex> lock(mu_);
      publish_locked();  // a copy: the trainer's own tensors change in the next round
      step_ms_.insert(step_ms_.end(), times.begin(), times.end());
      if (!times.empty()) last_step_ms_ = times.back();
      ++rounds_;
      busy_ = false;
    }
    cv_.notify_all();
  }
}

}  // namespace tether::cnn
