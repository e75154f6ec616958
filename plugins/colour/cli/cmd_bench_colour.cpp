// `tether bench colour`: per-frame cost of the colour detector node on real frames scaled to
// one size, on one core: full frame, with the Kalman filter, inside the predicted window, and
// OpenCV's KCF on the same frames. Prints a JSON line last.
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/tracking.hpp>
#include <opencv2/videoio.hpp>
#include <tether/testing.hpp>
#include <tether/registry.hpp>
#include <tether/types.hpp>

#include "tether/cli.hpp"
#include "tether/cli_bench.hpp"
#include "kalman_cv_model.hpp"
#include "otb_sequence.hpp"

namespace fs = std::filesystem;

namespace tether::cli {
namespace {

struct BenchColourArgs {
  std::string size = "320x240";
  std::string input;
  int frames = 120;
  std::vector<double> init_box;  // in the input's own pixels
  std::string model_file;
  double window_scale = 2.0;
};

double now_ms() {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::string default_input() {
  return tether::cli::shared_data_path(TETHER_SOURCE_DIR, "video/vtest.avi");
}

// Frames decoded and scaled up front, so that decoding is not timed.
std::vector<cv::Mat> load_frames(const std::string& input, int count, cv::Size size, cv::Size& native) {
  std::vector<cv::Mat> out;
  auto add = [&](const cv::Mat& f) {
    native = f.size();
    cv::Mat s;
    cv::resize(f, s, size, 0, 0, cv::INTER_AREA);
    out.push_back(s);
  };
  if (fs::is_directory(input)) {
    const auto seq = video::OtbSequence::load(input);
    for (size_t i = 0; i < seq.size() && static_cast<int>(out.size()) < count; ++i) add(seq.read_frame(i));
  } else {
    if (!fs::exists(input)) throw std::runtime_error("input '" + input + "' does not exist");
    cv::VideoCapture cap(input);
    if (!cap.isOpened()) throw std::runtime_error("cannot open video '" + input + "'");
    cv::Mat f;
    while (static_cast<int>(out.size()) < count && cap.read(f) && !f.empty()) add(f);
  }
  if (out.size() < 3) throw std::runtime_error("input '" + input + "' gave fewer than 3 frames");
  return out;
}

// The detector node in the runtime's own runner (tether/testing.hpp), one frame at a time.
class DetectorRun {
 public:
  explicit DetectorRun(const testing::ParamMap& params)
      : h_(testing::Harness::node("colour_person_detector", params)) {}
  ~DetectorRun() { h_.finish(); }
  // Runs process() once with `image` (and `window` when given); returns the sent Target.
  std::shared_ptr<const Target> run(const std::shared_ptr<const Image>& image, int64_t stamp,
                                    const std::shared_ptr<const Window>& window) {
    if (window) h_.feed_packet("window", Packet::of<Window>(window, stamp, seq_));
    h_.feed_packet("image", Packet::of<Image>(image, stamp, seq_++));
    if (!h_.run()) throw std::runtime_error(h_.error());
    auto sent = h_.outputs<Target>("target");
    h_.clear_outputs();
    return sent.empty() ? nullptr : sent.back().value;
  }

 private:
  testing::Harness h_;
  uint64_t seq_ = 0;
};

void run_bench(const BenchColourArgs& a) {
  int w = 0, h = 0;
  if (sscanf(a.size.c_str(), "%dx%d", &w, &h) != 2 || w < 16 || h < 16) {
    std::cerr << "error: --size takes WxH with W, H >= 16, e.g. 320x240; got '" << a.size << "'\n";
    fail(2);
  }
  cv::setNumThreads(1);  // one core, for the detector and KCF alike
  const std::string input = a.input.empty() ? default_input() : a.input;
  cv::Size native;
  std::vector<cv::Mat> frames;
  try {
    frames = load_frames(input, a.frames, {w, h}, native);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    fail(2);
  }
  const double sx = static_cast<double>(w) / native.width, sy = static_cast<double>(h) / native.height;
  // The person the models are fitted on: by default the walker facing the camera in vtest.avi.
  std::vector<double> box = a.init_box;
  if (box.empty()) {
    if (a.input.empty()) {
      box = {500, 157, 30, 75};
    } else if (fs::is_directory(input)) {
      const auto seq = video::OtbSequence::load(input);
      if (!seq.has_truth(0)) {
        std::cerr << "error: " << input << " has no first ground-truth box; give --init-box\n";
        fail(2);
      }
      box = {seq.truth[0].x, seq.truth[0].y, seq.truth[0].width, seq.truth[0].height};
    } else if (a.model_file.empty()) {
      std::cerr << "error: give --init-box x,y,w,h (person in the first frame) or --model\n";
      fail(2);
    }
  }
  testing::ParamMap params;
  if (!a.model_file.empty()) {
    params["model_file"] = a.model_file;
  } else {
    params["init_box"] = std::vector<double>{box[0] * sx, box[1] * sy, box[2] * sx, box[3] * sy};
  }
  load_plugins();
  spdlog::info("bench colour: {} frames of {} at {}x{}", frames.size(), input, w, h);

  std::vector<std::shared_ptr<const Image>> images;
  for (const auto& f : frames) {
    Image img;
    img.pixels = f;
    images.push_back(std::make_shared<const Image>(std::move(img)));
  }
  const int64_t period_ns = 100'000'000;  // 10 fps as vtest.avi; only T of the filter uses it
  const double T = period_ns / 1e9;

  // 1. The node alone over the full frame, as when the target is lost.
  std::vector<double> full_ms;
  int full_found = 0;
  {
    DetectorRun det(params);
    det.run(images[0], 0, nullptr);  // first frame: models fitted from the box, not timed
    for (size_t i = 1; i < images.size(); ++i) {
      const double t0 = now_ms();
      auto t = det.run(images[i], i * period_ns, nullptr);
      full_ms.push_back(now_ms() - t0);
      full_found += t && t->present;
    }
  }
  // 2. Tracking: Kalman prediction -> search window -> detection -> Kalman update.
  std::vector<double> kalman_ms, window_ms;
  int window_found = 0;
  {
    DetectorRun det(params);
    filters::KalmanCv kf(filters::KalmanCvModel{});
    cv::Size2d person(box[2] * sx, box[3] * sy);
    int misses = 0;
    det.run(images[0], 0, nullptr);
    for (size_t i = 1; i < images.size(); ++i) {
      const double t0 = now_ms();
      std::shared_ptr<const Window> win;
      bool windowed = false;
      if (kf.initialized()) {
        kf.predict(T);
        const Eigen::Vector2d c = kf.position();
        const double sdx = std::sqrt(kf.P()(0, 0)), sdy = std::sqrt(kf.P()(2, 2));
        const double ww = a.window_scale * person.width + 6 * sdx, wh = a.window_scale * person.height + 6 * sdy;
        Window wnd;
        // The face sits near the top of the person box: the window reaches down over the shirt.
        wnd.box = cv::Rect2d(c(0) - ww / 2, c(1) - wh / 4, ww, wh);
        win = std::make_shared<const Window>(wnd);
        windowed = true;
      }
      const double t1 = now_ms();
      auto t = det.run(images[i], i * period_ns, win);
      const double t2 = now_ms();
      if (t && t->present) {
        const Eigen::Vector2d z(t->center.x, t->center.y);
        if (!kf.initialized())
          kf.initialize(z, 1e4);
        else
          kf.update(z);
        person = t->box.size();
        misses = 0;
        if (windowed) ++window_found;
      } else if (++misses > 5) {
        kf.reset();  // lost: the next frames search the full frame
      }
      kalman_ms.push_back(now_ms() - t0);
      if (windowed) window_ms.push_back(t2 - t1);
    }
  }
  // 3. OpenCV KCF on a box of a person followed at 1-2 m: 1/6 of the width, 2/3 of the height.
  std::vector<double> kcf_ms;
  {
    const double bw = w / 6.0, bh = 2.0 * h / 3.0;
    const double cx = std::clamp((box[0] + box[2] / 2) * sx, bw / 2, w - bw / 2);
    const cv::Rect kbox(cvRound(cx - bw / 2), cvRound((h - bh) / 2), cvRound(bw), cvRound(bh));
    auto kcf = cv::TrackerKCF::create();
    kcf->init(frames[0], kbox);
    cv::Rect out;
    for (size_t i = 1; i < frames.size(); ++i) {
      const double t0 = now_ms();
      kcf->update(frames[i], out);
      kcf_ms.push_back(now_ms() - t0);
    }
  }
  const double colour = median(full_ms), kcf = median(kcf_ms);
  std::cout << "frames: " << frames.size() - 1 << " timed, input " << input << " scaled to " << a.size << "\n"
            << "colour full frame   median " << colour << " ms (person found in " << full_found << ")\n"
            << "colour + Kalman     median " << median(kalman_ms) << " ms\n"
            << "colour in window    median " << median(window_ms) << " ms over " << window_ms.size()
            << " windowed frames (person found in " << window_found << ")\n"
            << "KCF                 median " << kcf << " ms\n"
            << "KCF / colour        " << kcf / colour << "x\n";
  // The contract's layout: {"size": "WxH", "colour_ms": ..., ...} with ": " and ", ".
  auto num = [](double v) {
    if (!std::isfinite(v)) return std::string("null");
    char b[32];
    std::snprintf(b, sizeof b, "%.4f", v);
    return std::string(b);
  };
  std::cout << "{\"size\": " << nlohmann::json(a.size).dump() << ", \"colour_ms\": " << num(colour)
            << ", \"colour_kalman_ms\": " << num(median(kalman_ms)) << ", \"colour_window_ms\": "
            << num(median(window_ms)) << ", \"kcf_ms\": " << num(kcf) << "}" << std::endl;
}

}  // namespace

TETHER_CLI_COMMAND([](CLI::App& app) {
  CLI::App* bench = tether::cli::bench_group(app);
  auto a = std::make_shared<BenchColourArgs>();
  auto* c = bench->add_subcommand("colour", "colour person detector vs KCF, per frame, one core");
  c->add_option("--size", a->size, "frame size WxH the input is scaled to")->capture_default_str();
  c->add_option("--input", a->input, "video file or OTB sequence folder (default: "
                                     "$TETHER_SHARED_DATA or ../shared/data, video/vtest.avi)");
  c->add_option("--frames", a->frames, "frames to time")->capture_default_str()->check(CLI::Range(3, 100000));
  c->add_option("--init-box", a->init_box, "x,y,w,h of the person in the first frame, input pixels")
      ->delimiter(',')->expected(4);
  c->add_option("--model", a->model_file, "colour model YAML instead of fitting from the box");
  c->add_option("--window-scale", a->window_scale, "search window / person box size")->capture_default_str();
  c->callback([a] { run_bench(*a); });
});

}  // namespace tether::cli
