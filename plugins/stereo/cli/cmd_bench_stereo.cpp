// `tether bench stereo`: the stereo_depth node on one rectified pair: its bad-pixel rate
// against a truth map beside plain default cv::StereoSGBM in the same run, and medians of its
// cost over the full frame, on a person-sized ROI and at half resolution, on one core. Prints
// a JSON line last.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tether/testing.hpp>
#include <tether/types.hpp>

#include "disparity_truth.hpp"
#include "tether/cli.hpp"
#include "tether/cli_bench.hpp"

namespace tether::cli {
namespace {

struct BenchStereoArgs {
  std::string left, right, truth, size;
  double truth_scale = 0;
  int repeat = 7;
  int num_disparities = 0;
  std::vector<std::string> params;
};

double now_ms() {
  return std::chrono::duration<double, std::milli>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// CPU time of this process: on a machine shared with other work it shows the cost the
// wall clock hides behind waiting for a core.
double cpu_ms() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec / 1e6;
}

[[noreturn]] void bad_input(const std::string& what) {
  std::cerr << "error: " << what << "\n";
  fail(2);
}

// The node in the runtime's own runner, one pair (and window) per call.
class DepthRun {
 public:
  explicit DepthRun(const testing::ParamMap& params)
      : h_(testing::Harness::node("stereo_depth", params)) {
    h_.connect("window");
  }
  ~DepthRun() { h_.finish(); }
  cv::Mat run(const std::shared_ptr<const StereoPair>& pair, const Window* window) {
    if (window) h_.feed("window", *window, seq_);
    h_.feed_packet("pair", Packet::of<StereoPair>(pair, seq_, seq_));
    ++seq_;
    if (!h_.run()) throw std::runtime_error(h_.error());
    auto sent = h_.outputs<Image>("disparity");
    h_.clear_outputs();
    if (sent.empty()) throw std::runtime_error("stereo_depth sent no disparity");
    return sent.back()->pixels;
  }

 private:
  testing::Harness h_;
  int64_t seq_ = 0;
};

std::string num(double v) {
  if (!std::isfinite(v)) return "null";
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", v);
  return b;
}

void run_bench(const BenchStereoArgs& a) {
  cv::setNumThreads(1);  // one core: the cost the robot's budget is counted in
  cv::Mat L = cv::imread(a.left, cv::IMREAD_COLOR), R = cv::imread(a.right, cv::IMREAD_COLOR);
  if (L.empty()) bad_input("cannot read left image '" + a.left + "'");
  if (R.empty()) bad_input("cannot read right image '" + a.right + "'");
  if (L.size() != R.size())
    bad_input("left image is " + std::to_string(L.cols) + "x" + std::to_string(L.rows) +
              " but right image is " + std::to_string(R.cols) + "x" + std::to_string(R.rows));
  cv::Mat truth;
  if (!a.truth.empty()) {
    try {
      truth = stereo::load_disparity_truth(a.truth, a.truth_scale);
    } catch (const std::exception& e) {
      bad_input(e.what());
    }
    if (truth.size() != L.size())
      bad_input("truth '" + a.truth + "' is " + std::to_string(truth.cols) + "x" +
                std::to_string(truth.rows) + " but the pair is " + std::to_string(L.cols) + "x" +
                std::to_string(L.rows));
  }
  if (!a.size.empty()) {
    int w = 0, h = 0;
    if (std::sscanf(a.size.c_str(), "%dx%d", &w, &h) != 2 || w < 32 || h < 32)
      bad_input("--size takes WxH with W, H >= 32, e.g. 640x480; got '" + a.size + "'");
    const double sx = static_cast<double>(w) / L.cols;
    cv::resize(L, L, {w, h}, 0, 0, cv::INTER_AREA);
    cv::resize(R, R, {w, h}, 0, 0, cv::INTER_AREA);
    if (!truth.empty()) {
      truth *= sx;  // disparity is a horizontal length
      cv::resize(truth, truth, {w, h}, 0, 0, cv::INTER_NEAREST);
    }
  }
  // The search range: what covers the truth (its largest disparity, rounded up to 16), so
  // that both matchers can find every true disparity; else the node's default.
  int nd = a.num_disparities;
  if (nd <= 0 && !truth.empty()) {
    double lo = 0, hi = 0;
    cv::minMaxLoc(truth, &lo, &hi, nullptr, nullptr, truth == truth);
    nd = std::max(16, static_cast<int>(std::ceil((std::floor(hi) + 1) / 16.0)) * 16);
  }
  if (nd <= 0) nd = 64;
  if (nd % 16 != 0) bad_input("--num-disparities must be a multiple of 16");

  testing::ParamMap params{{"num_disparities", nd}};
  for (const auto& kv : a.params) {
    const auto eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) bad_input("--param takes name=value, got '" + kv + "'");
    params[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  load_plugins();
  Image li, ri;
  li.pixels = L;
  ri.pixels = R;
  for (Image* i : {&li, &ri}) {
    i->camera.width = L.cols;
    i->camera.height = L.rows;
    i->camera.fx = i->camera.fy = 1000;  // any: the bench scores disparity
    i->camera.cx = L.cols / 2.0;
    i->camera.cy = L.rows / 2.0;
  }
  StereoPair p{li, ri, 0.1};
  auto pair = std::make_shared<const StereoPair>(p);
  const int runs = a.repeat;

  // Plain OpenCV: StereoSGBM::create() with only the search range set.
  cv::Mat cv_disp;
  std::vector<double> cv_ms;
  {
    auto sgbm = cv::StereoSGBM::create(0, nd);
    cv::Mat d16;
    const double t0 = now_ms();
    sgbm->compute(L, R, d16);
    cv_ms.push_back(now_ms() - t0);
    d16.convertTo(cv_disp, CV_32F, 1.0 / 16);
    cv_disp.setTo(std::numeric_limits<float>::quiet_NaN(), d16 < 0);
  }

  // Medians of wall-clock and CPU time per pair.
  auto time_runs = [&](const testing::ParamMap& ps, const Window* w, cv::Mat* out) {
    DepthRun run(ps);
    std::vector<double> ms, cpu;
    for (int i = 0; i < runs; ++i) {
      const double t0 = now_ms(), c0 = cpu_ms();
      cv::Mat d = run.run(pair, w);
      ms.push_back(now_ms() - t0);
      cpu.push_back(cpu_ms() - c0);
      if (i == 0 && out) *out = d;
    }
    return std::pair{median(ms), median(cpu)};
  };
  cv::Mat full, roi_disp, reduced;
  std::pair<double, double> full_ms, roi_ms, reduced_ms;
  Window person;  // a person at 1-2 m: a quarter of the width, three quarters of the height
  person.box = cv::Rect2d(L.cols * 3.0 / 8, L.rows / 8.0, L.cols / 4.0, L.rows * 3.0 / 4);
  try {
    full_ms = time_runs(params, nullptr, &full);
    roi_ms = time_runs(params, &person, &roi_disp);
    testing::ParamMap half = params;
    half["scale"] = 0.5;
    reduced_ms = time_runs(half, nullptr, &reduced);
  } catch (const std::invalid_argument& e) {
    bad_input(e.what());
  }
  // How much of the ROI's disparity is the full frame's, to the bit.
  const cv::Rect box(person.box);
  const cv::Mat a_roi = roi_disp(box), f_roi = full(box);
  const int both_nan = cv::countNonZero(~(a_roi == a_roi) & ~(f_roi == f_roi));  // NaN
  const double roi_equal =
      (cv::countNonZero(a_roi == f_roi) + both_nan) / static_cast<double>(box.area());

  stereo::BadPixels node_bad, cv_bad, reduced_bad;
  if (!truth.empty()) {
    node_bad = stereo::bad_pixels(full, truth);
    cv_bad = stereo::bad_pixels(cv_disp, truth);
    reduced_bad = stereo::bad_pixels(reduced, truth);
  }
  const bool scored = !truth.empty();
  const std::string size = std::to_string(L.cols) + "x" + std::to_string(L.rows);
  std::cout << "pair " << a.left << " | " << a.right << " at " << size << ", num_disparities " << nd
            << (a.num_disparities > 0 ? " (given)"
                : truth.empty()       ? " (default)"
                                      : " (covers the truth)")
            << ", " << runs << " runs each, one thread\n";
  if (scored)
    std::cout << "bad pixels (>1 px or none), " << node_bad.known << " with truth:\n"
              << "  stereo_depth        " << node_bad.rate() << " (no estimate "
              << static_cast<double>(node_bad.missing) / node_bad.known << ")\n"
              << "  default StereoSGBM  " << cv_bad.rate() << " (no estimate "
              << static_cast<double>(cv_bad.missing) / cv_bad.known << ")\n"
              << "  stereo_depth half   " << reduced_bad.rate() << "\n";
  std::cout << "stereo_depth full frame  median " << full_ms.first << " ms (CPU " << full_ms.second
            << " ms)\n"
            << "stereo_depth ROI " << box.width << "x" << box.height << "  median " << roi_ms.first
            << " ms (CPU " << roi_ms.second << " ms; equal to the full frame on " << roi_equal * 100
            << "% of the ROI)\n"
            << "stereo_depth half size   median " << reduced_ms.first << " ms (CPU "
            << reduced_ms.second << " ms)\n"
            << "default StereoSGBM       " << cv_ms[0] << " ms (one run)\n";
  auto rate = [&](const stereo::BadPixels& b) { return scored ? num(b.rate()) : "null"; };
  auto missing = [&](const stereo::BadPixels& b) {
    return scored ? num(static_cast<double>(b.missing) / b.known) : "null";
  };
  std::cout << "{\"size\": " << nlohmann::json(size).dump()
            << ", \"bad_px_rate\": " << rate(node_bad)
            << ", \"opencv_bad_px_rate\": " << rate(cv_bad)
            << ", \"full_ms\": " << num(full_ms.first) << ", \"roi_ms\": " << num(roi_ms.first)
            << ", \"reduced_ms\": " << num(reduced_ms.first) << ", \"num_disparities\": " << nd
            << ", \"missing_rate\": " << missing(node_bad)
            << ", \"opencv_missing_rate\": " << missing(cv_bad)
            << ", \"reduced_bad_px_rate\": " << rate(reduced_bad) << ", \"roi_size\": "
            << nlohmann::json(std::to_string(box.width) + "x" + std::to_string(box.height)).dump()
            << ", \"roi_equal_frac\": " << num(roi_equal) << ", \"opencv_ms\": " << num(cv_ms[0])
            << ", \"full_cpu_ms\": " << num(full_ms.second)
            << ", \"roi_cpu_ms\": " << num(roi_ms.second)
            << ", \"reduced_cpu_ms\": " << num(reduced_ms.second) << ", \"runs\": " << runs << "}"
            << std::endl;
}

}  // namespace

TETHER_CLI_COMMAND([](CLI::App& app) {
  CLI::App* bench = tether::cli::bench_group(app);
  auto a = std::make_shared<BenchStereoArgs>();
  auto* c = bench->add_subcommand("stereo",
                                  "stereo_depth vs default StereoSGBM: bad pixels "
                                  "and cost (full, ROI, half size), one core");
  c->add_option("--left", a->left, "left image of a rectified pair")->required();
  c->add_option("--right", a->right, "right image")->required();
  c->add_option("--truth", a->truth,
                "truth disparity of the left image: 8-bit PNG (value, 0 "
                "unknown), 16-bit PNG (value / S, 0 unknown) or PFM "
                "(Middlebury 2014, inf unknown)");
  c->add_option("--truth-scale", a->truth_scale,
                "S dividing PNG truth values (default 1 for "
                "8-bit, 256 for 16-bit as KITTI)")
      ->check(CLI::PositiveNumber);
  c->add_option("--size", a->size,
                "scale pair and truth to WxH first (truth disparities "
                "scaled with the width)");
  c->add_option("--repeat", a->repeat, "runs per timing")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  c->add_option("--num-disparities", a->num_disparities,
                "search range for both matchers (default: covers the truth, else 64)");
  c->add_option("--param", a->params, "stereo_depth parameter name=value (repeatable)");
  c->callback([a] { run_bench(*a); });
});

}  // namespace tether::cli
