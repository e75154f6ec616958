// `tether bench ros2`: images from one tether process to another over Cyclone DDS, as
// sensor_msgs/msg/Image through ros2_publisher and ros2_subscriber, with raw Cyclone
// (`ddsperf ping size <same bytes>` against `ddsperf pong`) measured in the same run.
// The receiver is this executable again (`--receive`), so both ends are real processes.
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <tether/cli.hpp>
#include <tether/cli_bench.hpp>
#include <tether/graph.hpp>
#include <tether/plugin.hpp>
#include <tether/registry.hpp>
#include <tether/runtime.hpp>
#include <tether/types.hpp>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <mutex>
#include <regex>
#include <sstream>
#include <thread>

#include "dds_domain.hpp"

namespace tether::ros2 {
namespace {

// Loopback only unless the caller set CYCLONEDDS_URI: a benchmark never goes on the network.
const char* kLoopbackConfig =
    "<CycloneDDS><Domain id=\"any\"><General><Interfaces><NetworkInterface address=\"127.0.0.1\"/>"
    "</Interfaces><AllowMulticast>false</AllowMulticast></General><Discovery>"
    "<ParticipantIndex>auto</ParticipantIndex><MaxAutoParticipantIndex>40</MaxAutoParticipantIndex>"
    "<Peers><Peer address=\"localhost\"/></Peers></Discovery></Domain></CycloneDDS>";

const char* kTopic = "/tether_bench/image";

// Frames of the given size at a fixed rate, each stamped with the steady-clock time it is made.
class BenchImageSource : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("tether bench ros2: bgr8 frames at a fixed rate, stamped when made");
    out_ = s.output<Image>("image", "frames");
    s.param("width", &w_, 640, "px").min(1);
    s.param("height", &h_, 480, "px").min(1);
    s.param("rate_hz", &rate_, 30.0, "frames per second").range(0.1, 10000);
    s.param("seconds", &seconds_, 10.0, "how long to send").min(0);
  }
  void start(const Params&) override {
    frame_ = cv::Mat(h_, w_, CV_8UC3);
    cv::randu(frame_, 0, 255);
  }
  void process(Context& ctx) override {
    const int64_t period = static_cast<int64_t>(1e9 / rate_);
    if (next_ == 0) next_ = now_ns();
    const int64_t total = static_cast<int64_t>(seconds_ * rate_);
    if (sent_ >= total || ctx.stopping()) {
      ctx.finish();
      return;
    }
    ctx.sleep_until(next_);
    ctx.set_stamp(now_ns());
    Image im;
    im.pixels = frame_;  // shared, never written after start
    im.encoding = "bgr8";
    ctx.send(out_, std::move(im));
    ++sent_;
    next_ += period;
  }

 private:
  Output<Image> out_;
  int64_t w_ = 640, h_ = 480, sent_ = 0, next_ = 0;
  double rate_ = 30, seconds_ = 10;
  cv::Mat frame_;
};

struct Arrivals {
  std::mutex m;
  std::vector<double> latency_ms;
};
Arrivals& arrivals() {
  static Arrivals a;
  return a;
}

// The receiving end: latency from the capture stamp (header.stamp) to arrival in the graph.
class BenchImageSink : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("tether bench ros2: records each frame's latency from its capture stamp");
    in_ = s.input<Image>("image", "frames");
  }
  void process(Context& ctx) override {
    const Packet& p = ctx.packet(in_);
    const double ms = (now_ns() - p.stamp_ns) / 1e6;
    std::lock_guard<std::mutex> lock(arrivals().m);
    arrivals().latency_ms.push_back(ms);
  }

 private:
  Input<Image> in_;
};

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t i = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  return v[i];
}

double cpu_seconds(int who) {
  rusage u{};
  getrusage(who, &u);
  return u.ru_utime.tv_sec + u.ru_utime.tv_usec / 1e6 + u.ru_stime.tv_sec + u.ru_stime.tv_usec / 1e6;
}

struct Args {
  std::string size = "640x480";
  double rate = 30, seconds = 10;
  std::string qos = "reliable";
  int depth = 10, domain = -1;
  bool receive = false, no_ddsperf = false;
};

std::unique_ptr<Graph> build(GraphDesc& desc) {
  Diagnostics d;
  auto g = build_graph(desc, PluginRegistry::global(), d);
  if (!g) {
    spdlog::error("tether bench ros2: {}", d.format());
    cli::fail(1);
  }
  return g;
}

// The receiving process: runs until SIGINT/SIGTERM, then prints one JSON line.
int run_receiver(const Args& a) {
  GraphDesc desc;
  auto& sub = desc.add_node("sub", "ros2_subscriber");
  sub.params["topic"] = ConfigValue(kTopic);
  sub.params["type"] = ConfigValue("sensor_msgs/msg/Image");
  sub.params["qos"] = ConfigValue(a.qos);
  sub.params["depth"] = ConfigValue(a.depth);
  sub.params["domain"] = ConfigValue(a.domain);
  desc.add_node("sink", "bench_ros2_sink");
  desc.add_edge("sub.out", "sink.image").depth = 64;
  auto g = build(desc);
  Runtime rt(*g);
  install_signal_handlers(&rt);
  std::printf("ready\n");
  std::fflush(stdout);
  RunResult r = rt.run(RunOptions{});
  install_signal_handlers(nullptr);
  uint64_t dropped = 0, lost = 0;
  for (const auto& n : r.nodes) {
    if (n.counters.count("dropped_samples")) dropped = n.counters.at("dropped_samples");
    if (n.counters.count("lost_samples")) lost = n.counters.at("lost_samples");
  }
  std::lock_guard<std::mutex> lock(arrivals().m);
  nlohmann::json j{{"received", arrivals().latency_ms.size()},
                   {"latency_ms", arrivals().latency_ms},
                   {"dropped_samples", dropped},
                   {"dds_lost_samples", lost},
                   {"cpu_s", cpu_seconds(RUSAGE_SELF)}};
  std::printf("%s\n", j.dump().c_str());
  return 0;
}

// Raw Cyclone: ddsperf ping of `bytes` at `rate` against a ddsperf pong, on the same domain
// and config; the median of its per-second latency medians, in ms (NaN when not measured).
// ddsperf prints half the round trip already (ddsperf.c, process_pong: update_roundtrip with
// (tnow - source_timestamp) / 2), so this is the one-way time, not the round trip.
double ddsperf_one_way_ms(size_t bytes, double rate, double seconds, int domain,
                          std::string& note) {
  const std::string exe = "ddsperf";
  const std::string dur = fmt::format("{:.0f}", std::max(3.0, seconds));
  const std::string pong = fmt::format("{} -i {} -D {} pong >/dev/null 2>&1 &", exe, domain,
                                       std::stoi(dur) + 3);
  if (std::system(pong.c_str()) != 0) {
    note = "could not start ddsperf pong";
    return std::nan("");
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const std::string ping = fmt::format("{} -i {} -D {} ping {:.0f}Hz size {} 2>&1", exe, domain,
                                       dur, rate, bytes);
  FILE* f = popen(ping.c_str(), "r");
  if (!f) {
    note = "could not run ddsperf";
    return std::nan("");
  }
  std::vector<double> medians;
  char line[1024];
  const std::regex re(R"(size (\d+) mean [0-9.]+us min [0-9.]+us 50% ([0-9.]+)us)");
  while (std::fgets(line, sizeof line, f)) {
    std::cmatch m;
    if (std::regex_search(line, m, re)) medians.push_back(std::stod(m[2].str()) / 1e3);
  }
  pclose(f);
  if (medians.size() > 1) medians.erase(medians.begin());  // the first second holds discovery
  if (medians.empty()) note = "ddsperf printed no round trips (is cyclonedds-tools installed?)";
  return cli::median(medians);
}

int run_bench(const Args& a, const std::string& self) {
  int w = 0, h = 0;
  if (std::sscanf(a.size.c_str(), "%dx%d", &w, &h) != 2 || w <= 0 || h <= 0) {
    spdlog::error("--size '{}': expected WIDTHxHEIGHT, e.g. 640x480", a.size);
    cli::fail(2);
  }
  if (!std::getenv("CYCLONEDDS_URI")) setenv("CYCLONEDDS_URI", kLoopbackConfig, 1);
  // Off the ROS default domain unless asked, so a robot on this network sees nothing.
  const int domain = a.domain >= 0 ? a.domain : 150 + static_cast<int>(getpid() % 70);

  // The receiver: this executable in --receive mode, its stdout piped back.
  int out_pipe[2];
  if (pipe(out_pipe) != 0) cli::fail(1);
  const pid_t child = fork();
  if (child == 0) {
    dup2(out_pipe[1], STDOUT_FILENO);
    close(out_pipe[0]);
    close(out_pipe[1]);
    const std::string d = std::to_string(domain), dep = std::to_string(a.depth);
    execl(self.c_str(), self.c_str(), "bench", "ros2", "--receive", "--domain", d.c_str(), "--qos",
          a.qos.c_str(), "--depth", dep.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  close(out_pipe[1]);
  FILE* from_child = fdopen(out_pipe[0], "r");
  char line[256];
  if (!std::fgets(line, sizeof line, from_child) || std::string(line).rfind("ready", 0) != 0) {
    spdlog::error("tether bench ros2: the receiving process did not start");
    cli::fail(1);
  }

  GraphDesc desc;
  auto& src = desc.add_node("camera", "bench_ros2_source");
  src.params["width"] = ConfigValue(w);
  src.params["height"] = ConfigValue(h);
  src.params["rate_hz"] = ConfigValue(a.rate);
  src.params["seconds"] = ConfigValue(a.seconds);
  auto& pub = desc.add_node("pub", "ros2_publisher");
  pub.params["topic"] = ConfigValue(kTopic);
  pub.params["type"] = ConfigValue("sensor_msgs/msg/Image");
  pub.params["qos"] = ConfigValue(a.qos);
  pub.params["depth"] = ConfigValue(a.depth);
  pub.params["domain"] = ConfigValue(domain);
  pub.params["wait_for_subscriber"] = ConfigValue(20.0);
  desc.add_edge("camera.image", "pub.in").depth = 64;
  auto g = build(desc);
  Runtime rt(*g);
  const double cpu0 = cpu_seconds(RUSAGE_SELF);
  const auto t0 = std::chrono::steady_clock::now();
  RunResult r = rt.run(RunOptions{});
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const double cpu_sender = cpu_seconds(RUSAGE_SELF) - cpu0;
  uint64_t sent = 0;
  for (const auto& n : r.nodes)
    if (n.counters.count("sent")) sent = n.counters.at("sent");
  if (!r.ok) spdlog::error("tether bench ros2: the sending graph failed: {}", r.error);

  // Let the last frames arrive, then stop the receiver.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  kill(child, SIGINT);
  std::string result;
  while (std::fgets(line, sizeof line, from_child)) result += line;
  fclose(from_child);
  int status = 0;
  waitpid(child, &status, 0);
  nlohmann::json rx;
  try {
    rx = nlohmann::json::parse(result.substr(result.find('{')));
  } catch (const std::exception&) {
    spdlog::error("tether bench ros2: the receiver printed no result: '{}'", result);
    cli::fail(1);
  }
  const std::vector<double> lat = rx["latency_ms"].get<std::vector<double>>();
  const uint64_t received = rx["received"].get<uint64_t>();
  const double cpu_receiver = rx["cpu_s"].get<double>();

  // The same payload through raw Cyclone: the Image sample is 921600 bytes of pixels plus
  // its header fields (stamp, frame_id, height, width, encoding, is_bigendian, step).
  const size_t pixels = static_cast<size_t>(w) * h * 3;
  std::string note;
  const double one_way = a.no_ddsperf ? std::nan("")
                                      : ddsperf_one_way_ms(pixels, a.rate,
                                                           std::min(a.seconds, 10.0), domain, note);
  if (!note.empty()) spdlog::warn("tether bench ros2: {}", note);

  nlohmann::ordered_json j;  // the contract's keys first, in its order
  j["size"] = fmt::format("{}x{}", w, h);
  j["rate_hz"] = a.rate;
  j["sent"] = sent;
  j["received"] = received;
  j["lost"] = sent > received ? sent - received : 0;
  j["latency_ms_p50"] = quantile(lat, 0.5);
  j["latency_ms_p99"] = quantile(lat, 0.99);
  // Both processes' CPU time over the sending run's wall time (100: one core busy).
  j["cpu_percent"] = wall > 0 ? 100.0 * (cpu_sender + cpu_receiver) / wall : 0.0;
  j["qos"] = a.qos;
  j["ddsperf_size"] = pixels;
  j["ddsperf_rtt_ms_p50"] = 2 * one_way;
  j["ddsperf_one_way_ms"] = one_way;
  j["p50_over_ddsperf_one_way"] = quantile(lat, 0.5) / one_way;
  j["dropped_samples"] = rx.value("dropped_samples", 0);
  std::cout << j.dump() << std::endl;
  return 0;
}

}  // namespace
}  // namespace tether::ros2

TETHER_PLUGIN(tether::ros2::BenchImageSource, "bench_ros2_source")
TETHER_PLUGIN(tether::ros2::BenchImageSink, "bench_ros2_sink")

TETHER_CLI_COMMAND([](CLI::App& app) {
  auto* c = tether::cli::bench_group(app)->add_subcommand(
      "ros2", "images from one tether process to another over Cyclone DDS, beside raw ddsperf");
  auto a = std::make_shared<tether::ros2::Args>();
  c->add_option("--size", a->size, "WIDTHxHEIGHT of the bgr8 frames")->capture_default_str();
  c->add_option("--rate", a->rate, "frames per second")->capture_default_str()->check(CLI::Range(0.1, 1000.0));
  c->add_option("--seconds", a->seconds, "how long to send")->capture_default_str()->check(CLI::Range(0.5, 600.0));
  c->add_option("--qos", a->qos, "reliable|best_effort|default|sensor_data")->capture_default_str()
      ->check(CLI::IsMember({"reliable", "best_effort", "default", "sensor_data"}));
  c->add_option("--depth", a->depth, "keep-last depth of both ends")->capture_default_str();
  c->add_option("--domain", a->domain, "DDS domain (default: one in 150-219, off ROS's 0)");
  c->add_flag("--no-ddsperf", a->no_ddsperf, "skip the raw Cyclone measurement");
  c->add_flag("--receive", a->receive, "(internal) the receiving process")->group("");
  c->callback([a] {
    tether::cli::load_plugins();
    char self[4096];
    const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
    self[n > 0 ? n : 0] = '\0';
    if (a->receive) tether::ros2::run_receiver(*a);
    else tether::ros2::run_bench(*a, self);
  });
});
