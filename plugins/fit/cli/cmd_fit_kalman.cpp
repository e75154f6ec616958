// `tether fit kalman DATA... --out FILE` and `tether fit kalman --model FILE --evaluate DATA...`
#include <fmt/format.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>

#include "tether/cli.hpp"
#include "fit_commands.hpp"
#include "kalman_report.hpp"
#include "plugin_defaults.hpp"
#include "track_readers.hpp"

namespace tether::fit {
namespace {

struct KalmanArgs {
  std::vector<std::string> data;
  std::string out, model, plots, report, topic, units = "units";
  bool evaluate = false, full_r = false;
  double fps = 0, annotation_period = 0.4, max_gap = 0;
  int max_iterations = 200;
};

std::string stem(const std::string& path) {
  const std::filesystem::path p(path);
  return (p.parent_path() / p.stem()).string();
}

void run(const KalmanArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  auto elapsed = [&] {
    return fmt::format("[{:.3f} s] ", std::chrono::duration<double>(
                                          std::chrono::steady_clock::now() - t0).count());
  };
  if (a.data.empty()) {
    std::cerr << "error: no DATA files given\n";
    cli::fail(2);
  }
  if (a.evaluate && a.model.empty()) {
    std::cerr << "error: --evaluate needs --model FILE (a model from `tether fit kalman --out`)\n";
    cli::fail(2);
  }
  if (!a.evaluate && a.out.empty()) {
    std::cerr << "error: --out FILE is required to fit (or use --model FILE --evaluate)\n";
    cli::fail(2);
  }
  KalmanReport r;
  TrackSet data;
  try {
    // The baseline is what kalman_cv runs with when a graph sets nothing.
    load_plugin_module("tether_kalman_cv");
    const auto q = plugin_default_list("kalman_cv", "q"), rr = plugin_default_list("kalman_cv", "r");
    r.before_model.q = {q.at(0), q.at(1)};
    r.before_model.R = Eigen::Vector2d(rr.at(0), rr.at(1)).asDiagonal();
    const double max_gap =
        a.max_gap > 0 ? a.max_gap : plugin_default_double("kalman_cv", "max_period");

    InputOptions in;
    in.eth.fps = a.fps;
    in.eth.annotation_period_s = a.annotation_period;
    in.log.topic = a.topic;
    const auto r0 = std::chrono::steady_clock::now();
    std::cerr << elapsed() << "reading " << a.data.size() << " file(s)\n";
    data = normalise_tracks(read_tracks(a.data, in, &r.notes), max_gap);
    for (const std::string& n : r.notes) std::cerr << "note: " << n << "\n";
    const double t_read = std::chrono::duration<double>(std::chrono::steady_clock::now() - r0).count();
    r.files = static_cast<int>(a.data.size());
    r.tracks = static_cast<int>(data.tracks.size());
    std::cerr << elapsed() << data.detections() << " detections, " << data.steps() - data.detections()
              << " misses, " << data.tracks.size() << " track(s) (split at gaps > " << max_gap
              << " s)\n";
    if (a.evaluate) {
      r.model = filters::KalmanCvModel::load_yaml(a.model);
      if (data.detections() < 3 || evaluate_kalman(data, r.model).innovations.empty())
        throw InputError(a.data[0], 0, "too few detections to evaluate: a track needs at least "
                                       "3 detections (2 start the filter)");
    } else {
      KalmanFitOptions fo;
      fo.full_R = a.full_r;
      fo.max_iterations = a.max_iterations;
      fo.progress = [&](int it, double cost) {
        std::cerr << elapsed() << "iteration " << it << ": -log L per innovation " << cost << "\n";
      };
      std::cerr << elapsed() << "fitting q and R by maximum likelihood (Ceres)\n";
      const auto f0 = std::chrono::steady_clock::now();
      r.fit = fit_kalman(data, fo);
      std::cerr << fmt::format("timing: read {:.4f} s, fit {:.4f} s\n", t_read,
                               std::chrono::duration<double>(std::chrono::steady_clock::now() - f0).count());
      r.model = r.fit->model;
      r.model.save_yaml(a.out);
      std::cerr << elapsed() << "wrote " << a.out << "\n";
    }
    std::cerr << elapsed() << "evaluating kalman_cv with the default and the "
              << (a.evaluate ? "given" : "fitted") << " model\n";
    // The two passes are independent: the default model's runs beside the other.
    auto before =
        std::async(std::launch::async, [&] { return evaluate_kalman(data, r.before_model); });
    r.after = evaluate_kalman(data, r.model);
    r.before = before.get();
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    cli::fail(2);
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    cli::fail(2);
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cerr << elapsed() << "done; writing plots\n";

  const std::string prefix =
      !a.plots.empty() ? a.plots : a.evaluate ? stem(a.model) + "_eval" : stem(a.out);
  std::string text = format_report(r, a.units);
  try {
    for (const std::string& p : save_kalman_plots(r, prefix)) text += "plot: " + p + "\n";
    const std::string report = !a.report.empty() ? a.report : prefix + "_report.txt";
    std::ofstream(report) << text;
    text += "report: " + report + "\n";
  } catch (const std::exception& e) {
    std::cerr << "error: writing plots/report: " << e.what() << "\n";
    cli::fail(1);
  }
  std::cout << text << summary_json(r).dump() << std::endl;
}

}  // namespace

void add_fit_kalman(CLI::App& fit) {
  auto a = std::make_shared<KalmanArgs>();
  auto* c = fit.add_subcommand(
      "kalman", "fit kalman_cv's noise (q per axis, R) to tracks by maximum likelihood");
  c->add_option("DATA", a->data,
                "CSV 'track,t,x,y' (empty x,y: missed), ETH/UCY 'frame id x y ...', MCAP logs")
      ->check(CLI::ExistingFile);
  c->add_option("--out", a->out, "model YAML to write (kalman_cv's model_file)");
  c->add_option("--model", a->model, "model YAML to score with --evaluate");
  c->add_flag("--evaluate", a->evaluate, "score --model on DATA without fitting");
  c->add_flag("--full-r", a->full_r, "fit the x-y covariance of R too (writes r_matrix)");
  c->add_option("--plots", a->plots, "prefix of the PNG plots and report (default: --out "
                                     "without extension)");
  c->add_option("--report", a->report, "text report file (default PREFIX_report.txt)");
  c->add_option("--topic", a->topic, "MCAP logs: topic of the measured Target stream");
  c->add_option("--fps", a->fps, "ETH/UCY: video frame rate (default: from the frame step, "
                                 "one step per --annotation-period)");
  c->add_option("--annotation-period", a->annotation_period,
                "ETH/UCY: seconds between annotations")->capture_default_str();
  c->add_option("--max-gap", a->max_gap,
                "split tracks where detections are further apart, s (default: kalman_cv's "
                "max_period)");
  c->add_option("--units", a->units, "name of the position unit in the report (px, m)");
  c->add_option("--max-iterations", a->max_iterations, "solver iterations")->capture_default_str();
  c->callback([a] { run(*a); });
}

}  // namespace tether::fit
