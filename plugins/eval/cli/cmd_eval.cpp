// tether eval: runs a tracking graph and OpenCV baseline trackers on one OTB sequence and
// scores them OTB-style (precision at 20/50 px, success AUC). Writes per-frame CSV and PNG
// precision/success plots; the last stdout line is the JSON summary.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>

#include "tether/cli.hpp"
#include "opencv_baseline.hpp"
#include "otb_sequence.hpp"
#include "plot.hpp"
#include "tether/graph.hpp"
#include "tether/plugin.hpp"
#include "tether/runtime.hpp"
#include "tether/types.hpp"
#include "tracking_metrics.hpp"

namespace tether::eval {
namespace {

namespace fs = std::filesystem;
const char* const kCollector = "__eval_collector";

/// Built-in sink that records the evaluated graph output, one entry per message.
class TargetCollector : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("tether eval: records the targets of the evaluated output.");
    in_ = s.input<Target>("target", "evaluated target");
    s.param("total", 0, "frames expected (progress)").min(0);
    s.param("label", "graph", "name shown in progress");
  }
  void start(const Params& p) override {
    total_ = p.get<int>("total");
    label_ = p.get<std::string>("label");
    got.clear();
  }
  void process(Context& ctx) override {
    auto t = ctx.get(in_);
    got.push_back({ctx.stamp_ns(), {t->present, t->box}});
    if (got.size() % 20 == 0 || static_cast<int>(got.size()) == total_)
      std::cerr << "  " << label_ << ": frame " << got.size() << "/" << total_ << "\n";
  }
  std::vector<std::pair<int64_t, TrackedFrame>> got;

 private:
  Input<Target> in_;
  int total_ = 0;
  std::string label_;
};

struct Run {
  std::string tracker;
  std::vector<TrackedFrame> frames;
  double seconds = 0;  ///< tracking time only (no image decoding, no sinks)
};

struct Args {
  std::string graph, sequence, out, output;
  std::vector<std::string> baselines, sets;
  int max_frames = 0;
};

[[noreturn]] void bad_input(const std::string& message) {
  spdlog::error("{}", message);
  cli::fail(2);
}

bool declares(const std::string& plugin, const std::string& param) {
  auto node = PluginRegistry::global().create(plugin);
  if (!node) return false;
  Spec s;
  node->declare(s);
  return s.find_param(param) != nullptr;
}

/// Default evaluated output: the Kalman filter's target, else the detector's.
std::string default_output(const GraphDesc& g) {
  for (const char* plugin : {"kalman_cv", "colour_person_detector"})
    for (const auto& n : g.nodes)
      if (n.plugin == plugin) return n.name + ".target";
  return "";
}

Run run_graph(const Args& a, const video::OtbSequence& seq, size_t frames) {
  Diagnostics d;
  GraphDesc g = load_graph_file(a.graph, d);
  for (const auto& s : a.sets) apply_override(g, s, d);
  if (!d.ok()) bad_input(d.format() + "cannot load graph " + a.graph);

  NodeDesc* source = nullptr;
  for (auto& n : g.nodes)
    if (n.plugin == "otb_source") source = &n;
  if (!source)
    for (auto& n : g.nodes)
      if (n.plugin == "video_source") {
        source = &n;  // same `image` port; the sequence replaces the video
        n.plugin = "otb_source";
        n.params.clear();
      }
  if (!source)
    bad_input(a.graph + ": no otb_source or video_source node to feed the sequence into");
  source->params["path"] = tether::ConfigValue(seq.dir);
  source->params["realtime"] = tether::ConfigValue(false);
  source->params["loop"] = tether::ConfigValue(false);
  source->params["first_frame"] = tether::ConfigValue(1);
  source->params["max_frames"] = tether::ConfigValue(static_cast<int>(frames));
  double fps = 30;
  if (source->params.count("fps") && !source->params["fps"].to_double(fps)) fps = 30;

  // Initialise from the first ground-truth box (detectors that take one declare init_box).
  const cv::Rect2d b = seq.truth[0];
  const tether::ConfigValue box(std::vector<double>{b.x, b.y, b.width, b.height});
  std::set<std::string> sinks{"overlay_video_writer", "target_csv_writer", "command_log",
                              "otb_source"};
  std::vector<std::string> truth_sinks;  // sinks that show or write truth, not yet fed it
  for (auto& n : g.nodes) {
    if (declares(n.plugin, "init_box")) {
      n.params["init_box"] = box;
      spdlog::info("{}: init_box = [{}, {}, {}, {}]", n.name, b.x, b.y, b.width, b.height);
    }
    // Recordings of the graph go to the output folder, not where the graph file says.
    if (n.plugin == "overlay_video_writer")
      n.params["path"] = tether::ConfigValue((fs::path(a.out) / (n.name + ".avi")).string());
    else if (n.plugin == "target_csv_writer" || n.plugin == "command_log")
      n.params["path"] = tether::ConfigValue((fs::path(a.out) / (n.name + ".csv")).string());
    // The ground truth goes on the overlays and into the CSVs' truth columns too.
    if ((n.plugin == "overlay_video_writer" || n.plugin == "target_csv_writer") &&
        std::none_of(g.edges.begin(), g.edges.end(), [&](const EdgeDesc& e) {
          return e.to_node == n.name && e.to_port == "truth";
        }))
      truth_sinks.push_back(n.name);
  }

  const std::string source_name = source->name;  // add_edge may move the nodes
  for (const auto& o : truth_sinks) g.add_edge(source_name + ".truth", o + ".truth");

  const std::string output = a.output.empty() ? default_output(g) : a.output;
  if (output.empty())
    bad_input(a.graph + ": no kalman_cv or colour_person_detector node; name the evaluated "
                        "Target output with --output NODE.PORT");
  const std::string tracker = fs::path(a.graph).stem().string();
  NodeDesc& col = g.add_node(kCollector, kCollector);
  col.params["total"] = tether::ConfigValue(static_cast<int>(frames));
  col.params["label"] = tether::ConfigValue(tracker);
  g.add_edge(output, std::string(kCollector) + ".target");

  auto graph = build_graph(g, PluginRegistry::global(), d);
  if (!graph) bad_input(d.format() + "invalid graph " + a.graph);
  spdlog::info("running {} on {} ({} frames)", a.graph, seq.dir, frames);
  Runtime rt(*graph);
  RunOptions o;
  o.deterministic = true;
  RunResult r = rt.run(o);
  if (!r.ok) {
    spdlog::error("{}: {}", a.graph, r.error);
    cli::fail(1);
  }

  Run run;
  run.tracker = tracker;
  run.frames.resize(frames);
  const int64_t period = static_cast<int64_t>(1e9 / fps);
  auto* c = dynamic_cast<TargetCollector*>(graph->node(kCollector));
  for (const auto& [stamp, f] : c->got) {
    const long i = period > 0 ? std::lround(double(stamp) / period) : -1;
    if (i >= 0 && i < static_cast<long>(frames)) run.frames[i] = f;
  }
  for (const auto& ns : r.nodes) {
    const int k = graph->find(ns.name);
    if (k < 0 || ns.name == kCollector || sinks.count(graph->nodes[k].desc.plugin)) continue;
    run.seconds += ns.mean_us * ns.messages * 1e-6;
  }
  return run;
}

Run run_baseline(const std::string& name, const video::OtbSequence& seq, size_t frames) {
  Run run;
  run.tracker = name;
  auto tracker = make_baseline(name);
  cv::Rect2d box = seq.truth[0];
  using clock = std::chrono::steady_clock;
  for (size_t i = 0; i < frames; ++i) {
    const cv::Mat img = seq.read_frame(i);
    const auto t0 = clock::now();
    bool ok = true;
    if (i == 0)
      tracker->init(img, box);
    else
      ok = tracker->update(img, box);
    run.seconds += std::chrono::duration<double>(clock::now() - t0).count();
    run.frames.push_back({ok, box});
    if ((i + 1) % 20 == 0 || i + 1 == frames)
      std::cerr << "  " << name << ": frame " << i + 1 << "/" << frames << "\n";
  }
  return run;
}

void write_outputs(const fs::path& out, const video::OtbSequence& seq, size_t frames,
                   const std::vector<Run>& runs, const std::vector<Scores>& scores) {
  std::ofstream csv(out / "per_frame.csv");
  if (!csv) throw std::runtime_error("cannot write " + (out / "per_frame.csv").string());
  csv << "frame,tracker,present,x,y,w,h,has_truth,truth_x,truth_y,truth_w,truth_h,"
         "center_error,iou\n";
  for (const auto& r : runs)
    for (size_t i = 0; i < frames; ++i) {
      const auto& f = r.frames[i];
      const bool gt = seq.has_truth(i);
      const cv::Rect2d t = gt ? seq.truth[i] : cv::Rect2d();
      csv << i + 1 << ',' << r.tracker << ',' << f.present << ',' << f.box.x << ',' << f.box.y
          << ',' << f.box.width << ',' << f.box.height << ',' << gt << ',' << t.x << ',' << t.y
          << ',' << t.width << ',' << t.height << ',';
      if (gt && f.present) csv << center_error(f.box, t) << ',' << iou(f.box, t);
      else if (gt) csv << "inf,0";
      else csv << ',';
      csv << '\n';
    }

  const std::string name = fs::path(seq.dir).filename().string();
  plot::Figure precision{"Precision plot: " + name, "location error threshold (px)",
                         "precision", {}, {}, false};
  plot::Figure success{"Success plot: " + name, "overlap threshold (IoU)", "success rate",
                       {}, {}, false};
  for (size_t k = 0; k < runs.size(); ++k) {
    char label[128];
    std::snprintf(label, sizeof label, "%s [%.3f]", runs[k].tracker.c_str(),
                  scores[k].precision_20);
    precision.series.push_back({label, precision_thresholds(), scores[k].precision});
    std::snprintf(label, sizeof label, "%s [%.3f]", runs[k].tracker.c_str(),
                  scores[k].success_auc);
    success.series.push_back({label, success_thresholds(), scores[k].success});
  }
  plot::save_png(precision, (out / "precision.png").string());
  plot::save_png(success, (out / "success.png").string());
}

// Registered only when eval runs, so that `tether plugins` does not list this internal node.
void register_collector() {
  static const tether_plugin_record record{
      TETHER_PLUGIN_ABI, kCollector, TETHER_VERSION, __FILE__,
      []() -> void* { return static_cast<Node*>(new TargetCollector()); }};  // NOLINT: registry owns
  if (!PluginRegistry::global().find(kCollector)) tether_register_plugin(&record);
}

// Creates the output folder up front (so a bad --out fails before a long run) and removes it
// again if the run fails and it is still empty: a failed eval leaves no stray folder behind.
class OutputFolder {
 public:
  explicit OutputFolder(const fs::path& dir) : dir_(dir) {
    std::error_code ec;
    const bool existed = fs::exists(dir_, ec);
    fs::create_directories(dir_, ec);
    if (ec || !fs::is_directory(dir_))
      bad_input("--out " + dir_.string() + ": cannot create folder");
    created_ = !existed;
  }
  ~OutputFolder() {
    std::error_code ec;
    if (created_ && !kept_ && fs::is_empty(dir_, ec)) fs::remove(dir_, ec);
  }
  void keep() { kept_ = true; }

 private:
  fs::path dir_;
  bool created_ = false, kept_ = false;
};

void eval(const Args& a) {
  cli::load_plugins();
  register_collector();
  video::OtbSequence seq;
  try {
    seq = video::OtbSequence::load(a.sequence);
  } catch (const std::exception& e) {
    bad_input(e.what());
  }
  if (seq.truth.empty() || !seq.has_truth(0))
    bad_input(a.sequence + ": the first frame has no ground-truth box to initialise from");
  for (const auto& b : a.baselines) {
    try {
      make_baseline(b);
    } catch (const std::exception& e) {
      bad_input(std::string("--baseline: ") + e.what());
    }
  }
  size_t frames = seq.size();
  if (a.max_frames > 0) frames = std::min(frames, static_cast<size_t>(a.max_frames));
  OutputFolder out_folder(a.out);

  std::vector<Run> runs;
  runs.push_back(run_graph(a, seq, frames));
  for (const auto& b : a.baselines) {
    spdlog::info("running OpenCV {} on {}", b, seq.dir);
    runs.push_back(run_baseline(b, seq, frames));
  }

  std::vector<cv::Rect2d> truth(frames);
  std::vector<bool> has(frames);
  for (size_t i = 0; i < frames; ++i) {
    has[i] = seq.has_truth(i);
    if (has[i]) truth[i] = seq.truth[i];
  }
  std::vector<Scores> scores;
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (const auto& r : runs) {
    scores.push_back(score(r.frames, truth, has));
    const Scores& s = scores.back();
    results.push_back({{"tracker", r.tracker},
                       {"precision_20", s.precision_20},
                       {"precision_50", s.precision_50},
                       {"success_auc", s.success_auc},
                       {"fps", r.seconds > 0 ? frames / r.seconds : 0.0},
                       {"frames_lost", s.frames_lost}});
  }
  out_folder.keep();
  write_outputs(a.out, seq, frames, runs, scores);
  nlohmann::ordered_json summary{{"sequence", fs::path(seq.dir).filename().string()},
                         {"results", results}};
  std::ofstream(fs::path(a.out) / "results.json") << summary.dump(2) << "\n";
  spdlog::info("per-frame CSV, precision.png and success.png written to {}", a.out);
  std::cout << summary.dump() << std::endl;
}

}  // namespace
}  // namespace tether::eval

TETHER_CLI_COMMAND([](CLI::App& app) {
  auto a = std::make_shared<tether::eval::Args>();
  auto* c = app.add_subcommand("eval", "score a tracking graph (and OpenCV baselines) on an "
                                       "OTB sequence: precision, success AUC, fps");
  c->add_option("--graph", a->graph, "tracking graph (YAML)")->required()->check(CLI::ExistingFile);
  c->add_option("--sequence", a->sequence, "OTB sequence folder (img/, groundtruth_rect.txt)")
      ->required();
  c->add_option("--out", a->out, "output folder (default: eval-<sequence>)");
  c->add_option("--baseline", a->baselines,
                "OpenCV trackers: kcf,csrt,mil,boosting,medianflow,mosse,tld")
      ->delimiter(',');
  c->add_option("--output", a->output,
                "evaluated Target output NODE.PORT (default: the kalman_cv node's target, "
                "else the colour_person_detector's)");
  c->add_option("--max-frames", a->max_frames, "use only the first N frames (0: all)");
  c->add_option("--set", a->sets, "override a graph parameter: node.param=value (repeatable)");
  c->callback([a] {
    tether::eval::Args args = *a;
    while (!args.sequence.empty() && args.sequence.back() == '/') args.sequence.pop_back();
    if (args.out.empty())
      args.out = "eval-" + std::filesystem::path(args.sequence).filename().string();
    tether::eval::eval(args);
  });
});
