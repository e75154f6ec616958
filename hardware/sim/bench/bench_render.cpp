// Rendering speed of the simulator (docs/sim.md): one 640x480 colour view, a stereo pair with
// true depth, and a whole sim step, on one thread (cv::setNumThreads(1)) and on all.
//   build/bin/bench_sim_render [--world FILE] [--dump PREFIX] [benchmark flags]
// --dump writes PREFIX_left.png, PREFIX_right.png and PREFIX_depth.png of the view at 5 s;
// --frames N renders N mono frames on one thread and exits (for valgrind --tool=callgrind).
#include <benchmark/benchmark.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <cstring>
#include <string>

#include "simulation.hpp"

namespace {

std::string g_world = "graphs/sim/worlds/corridor.yaml";

tether::sim::Simulation make(bool stereo) {
  tether::sim::SimConfig c;
  c.stereo = stereo;
  tether::sim::Simulation sim(tether::sim::load_world(g_world), c);
  for (int i = 0; i < 75; ++i) sim.step();  // 5 s in: the target has walked off
  return sim;
}

void BM_Mono(benchmark::State& st) {
  cv::setNumThreads(static_cast<int>(st.range(0)));
  auto sim = make(false);
  const auto people = sim.people_at(sim.time());
  const auto light = tether::sim::light_at(sim.world(), sim.time());
  tether::sim::Renderer r(sim.world(), sim.intrinsics(), {tether::sim::SkinPalette::builtin().face(1)});
  cv::Mat bgr, ids;
  tether::sim::RenderOptions opt;
  opt.noise = 2;
  for (auto _ : st) r.render(sim.camera_pose(), people, light, opt, &bgr, nullptr, &ids);
}

void BM_StereoDepth(benchmark::State& st) {
  cv::setNumThreads(static_cast<int>(st.range(0)));
  auto sim = make(true);
  const auto people = sim.people_at(sim.time());
  const auto light = tether::sim::light_at(sim.world(), sim.time());
  tether::sim::Renderer r(sim.world(), sim.intrinsics(), {tether::sim::SkinPalette::builtin().face(1)});
  cv::Mat left, right, depth, ids;
  tether::sim::RenderOptions opt;
  opt.noise = 2;
  for (auto _ : st) {
    r.render(sim.camera_pose(), people, light, opt, &left, &depth, &ids);
    r.render(sim.camera_pose().shifted_right(0.12), people, light, opt, &right, nullptr, nullptr);
  }
}

void BM_SimFrame(benchmark::State& st) {  // render, truth, odometry, state: what sim_world does
  cv::setNumThreads(static_cast<int>(st.range(0)));
  auto sim = make(st.range(1) != 0);
  for (auto _ : st) {
    sim.command_base(0.8, 0.05);
    sim.step();
    benchmark::DoNotOptimize(sim.frame());
  }
}

}  // namespace

BENCHMARK(BM_Mono)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_StereoDepth)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SimFrame)->Args({1, 0})->Args({1, 1})->Unit(benchmark::kMillisecond);

int main(int argc, char** argv) {
  std::string dump;
  int n = 1, frames = 0;
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--world") && i + 1 < argc) g_world = argv[++i];
    else if (!std::strcmp(argv[i], "--dump") && i + 1 < argc) dump = argv[++i];
    else if (!std::strcmp(argv[i], "--frames") && i + 1 < argc) frames = std::atoi(argv[++i]);
    else argv[n++] = argv[i];
  }
  argc = n;
  if (!dump.empty()) {
    auto sim = make(true);
    const auto f = sim.frame();
    cv::imwrite(dump + "_left.png", f.image);
    cv::imwrite(dump + "_right.png", f.right);
    cv::Mat d8;
    f.depth.convertTo(d8, CV_8U, 255.0 / 30);
    cv::imwrite(dump + "_depth.png", d8);
    return 0;
  }
  if (frames > 0) {  // a fixed amount of work on one thread (for instruction counts)
    cv::setNumThreads(1);
    auto sim = make(false);
    for (int i = 0; i < frames; ++i) {
      sim.step();
      benchmark::DoNotOptimize(sim.frame());
    }
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  return 0;
}
