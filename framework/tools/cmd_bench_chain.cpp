// `tether bench chain`: a source, N pass-through nodes and a sink: in one thread, with every
// hop between two threads (a thread per node), and on the default worker pool (the source on
// its own thread, the rest on one worker per core); with --idle-nodes, the pool's chain again
// inside a graph of that many more pool nodes that never receive anything. Prints a JSON line
// last.
#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <iostream>
#include <thread>

#include "bench_nodes.hpp"
#include "tether/cli.hpp"
#include "tether/runtime.hpp"

namespace tether::cli {
namespace {

struct ChainArgs {
  int nodes = 4;
  int64_t messages = 200000;
  std::string size;  // WxH: image payload
  int64_t latency_messages = 20000;
  int repeats = 5;
  std::string scheduler = "all";  // all, pool, threads: which real-time runs to measure
  int idle_nodes = 0;
};

struct ChainRun {
  double msgs_per_s = 0;  ///< messages over the whole run: building the graph to its end
  double stream_msgs_per_s = 0;  ///< messages over the source's first send to the sink's last
  std::vector<int64_t> hops;
};

double percentile_us(std::vector<int64_t> v, double q) {
  if (v.empty()) return 0;
  size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k] / 1e3;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

// workers: RunOptions::workers of a real-time run (-1 a thread per node, 0 the pool); threaded
// false: the deterministic scheduler. idle: pool nodes beside the chain, fed by a source that
// sends nothing and ends when the chain's sink has everything.
ChainRun run_chain(const ChainArgs& a, bool threaded, int64_t messages, int in_flight,
                   int workers = -1, int idle = 0) {
  GraphDesc desc;
  auto& src = desc.add_node("source", "bench_source");
  src.params["messages"] = tether::ConfigValue(messages);
  src.params["in_flight"] = tether::ConfigValue(in_flight);
  if (!a.size.empty()) {
    int w = 0, h = 0;
    if (sscanf(a.size.c_str(), "%dx%d", &w, &h) != 2 || w <= 0 || h <= 0) {
      std::cerr << "error: --size takes WxH, e.g. 640x480; got '" << a.size << "'\n";
      fail(2);
    }
    src.params["payload"] = tether::ConfigValue("image");
    src.params["width"] = tether::ConfigValue(w);
    src.params["height"] = tether::ConfigValue(h);
  }
  std::string prev = "source";
  for (int i = 0; i < a.nodes; ++i) {
    std::string name = "relay" + std::to_string(i);
    desc.add_node(name, "bench_relay");
    desc.add_edge(prev + ".out", name + ".in").depth = 64;
    prev = name;
  }
  desc.add_node("sink", "bench_sink");
  desc.add_edge(prev + ".out", "sink.in").depth = 64;
  if (idle > 0) {
    desc.add_node("idle_source", "bench_idle").params["until_received"] =
        tether::ConfigValue(messages);
    for (int i = 0; i < idle; ++i) {
      std::string name = "idle" + std::to_string(i);
      desc.add_node(name, "bench_relay");
      desc.add_edge("idle_source.out", name + ".in").depth = 64;
    }
  }

  Diagnostics d;
  auto g = build_graph(desc, PluginRegistry::global(), d);
  if (!g) {
    std::cerr << d.format();
    fail(2);
  }
  RunOptions o;
  o.deterministic = !threaded;
  o.watchdog_s = 0;
  o.workers = workers;
  Runtime rt(*g);
  RunResult r = rt.run(o);
  if (!r.ok) {
    std::cerr << "error: " << r.error << "\n";
    fail(1);
  }
  ChainRun out;
  auto* sink = dynamic_cast<bench::BenchSink*>(g->node("sink"));
  out.msgs_per_s = messages / r.wall_s;
  auto* source = dynamic_cast<bench::BenchSource*>(g->node("source"));
  if (sink->last_ns > source->first_ns)
    out.stream_msgs_per_s = messages / ((sink->last_ns - source->first_ns) / 1e9);
  for (int i = 0; i < a.nodes; ++i) {
    auto* relay = dynamic_cast<bench::BenchRelay*>(g->node("relay" + std::to_string(i)));
    out.hops.insert(out.hops.end(), relay->hop_ns.begin(), relay->hop_ns.end());
  }
  out.hops.insert(out.hops.end(), sink->hop_ns.begin(), sink->hop_ns.end());
  return out;
}

}  // namespace

TETHER_CLI_COMMAND([](CLI::App& app) {
  auto* bench = app.add_subcommand("bench", "benchmarks (medians, JSON summary last)");
  bench->require_subcommand(1);
  auto a = std::make_shared<ChainArgs>();
  auto* c = bench->add_subcommand("chain", "source -> N pass-through nodes -> sink");
  c->add_option("--nodes", a->nodes, "pass-through nodes")->capture_default_str()->check(CLI::Range(1, 256));
  c->add_option("--messages", a->messages, "messages per run")->capture_default_str()->check(CLI::Range(int64_t{1}, int64_t{100000000}));
  c->add_option("--size", a->size, "send WxH images (BGR) instead of empty messages");
  c->add_option("--latency-messages", a->latency_messages,
                "threaded latency pass: messages sent one in flight at a time")->capture_default_str();
  c->add_option("--repeats", a->repeats, "runs per mode; medians are reported")->capture_default_str()->check(CLI::Range(1, 100));
  c->add_option("--scheduler", a->scheduler,
                "real-time runs to measure: all (a thread per node and the pool), pool, threads")
      ->capture_default_str()
      ->check(CLI::IsMember({"all", "pool", "threads"}));
  c->add_option("--idle-nodes", a->idle_nodes,
                "also run the pool's chain inside a graph of this many idle pool nodes")
      ->capture_default_str()
      ->check(CLI::Range(0, 100000));
  c->callback([a] {
    load_plugins();
    const bool threads = a->scheduler != "pool", pool = a->scheduler != "threads";
    const int64_t paced_messages = std::min(a->messages, a->latency_messages);
    std::vector<double> inline_rate, threaded_rate, pool_rate, idle_rate;
    std::vector<double> threaded_stream, pool_stream, idle_stream;
    std::vector<int64_t> inline_hops, threaded_hops, pool_hops;
    // Each repeat runs every mode once, so that a busy spell of the machine hits all of them.
    for (int k = 0; k < a->repeats; ++k) {
      spdlog::info("bench chain: repeat {}/{}", k + 1, a->repeats);
      ChainRun in = run_chain(*a, false, a->messages, 0);
      inline_rate.push_back(in.msgs_per_s);
      inline_hops.insert(inline_hops.end(), in.hops.begin(), in.hops.end());
      // The throughput runs back to back (thread per node, pool, pool beside idle nodes), then
      // the latency runs: one message in flight, so a hop measures the hand-over, not queueing.
      if (threads) {
        ChainRun flood = run_chain(*a, true, a->messages, 0);
        threaded_rate.push_back(flood.msgs_per_s);
        threaded_stream.push_back(flood.stream_msgs_per_s);
      }
      if (pool) {
        ChainRun flood = run_chain(*a, true, a->messages, 0, 0);
        pool_rate.push_back(flood.msgs_per_s);
        pool_stream.push_back(flood.stream_msgs_per_s);
        if (a->idle_nodes > 0) {
          ChainRun idle = run_chain(*a, true, a->messages, 0, 0, a->idle_nodes);
          idle_rate.push_back(idle.msgs_per_s);
          idle_stream.push_back(idle.stream_msgs_per_s);
        }
      }
      if (threads) {
        ChainRun paced = run_chain(*a, true, paced_messages, 1);
        threaded_hops.insert(threaded_hops.end(), paced.hops.begin(), paced.hops.end());
      }
      if (pool) {
        ChainRun paced = run_chain(*a, true, paced_messages, 1, 0);
        pool_hops.insert(pool_hops.end(), paced.hops.begin(), paced.hops.end());
      }
    }
    auto range = [](nlohmann::ordered_json& j, const std::string& key,
                    const std::vector<double>& v) {
      j[key + "_min"] = *std::min_element(v.begin(), v.end());
      j[key + "_max"] = *std::max_element(v.begin(), v.end());
    };
    nlohmann::ordered_json j;
    j["nodes"] = a->nodes;
    j["messages"] = a->messages;
    if (!a->size.empty()) j["size"] = a->size;
    j["inline_msgs_per_s"] = median(inline_rate);
    j["inline_hop_p50_us"] = percentile_us(inline_hops, 0.5);
    j["inline_hop_p99_us"] = percentile_us(inline_hops, 0.99);
    if (threads) {
      j["threaded_msgs_per_s"] = median(threaded_rate);
      j["threaded_hop_p50_us"] = percentile_us(threaded_hops, 0.5);
      j["threaded_hop_p99_us"] = percentile_us(threaded_hops, 0.99);
    }
    if (pool) {
      j["pool_msgs_per_s"] = median(pool_rate);
      j["pool_hop_p50_us"] = percentile_us(pool_hops, 0.5);
      j["pool_hop_p99_us"] = percentile_us(pool_hops, 0.99);
      j["pool_workers"] = static_cast<int>(std::thread::hardware_concurrency());
    }
    j["repeats"] = a->repeats;
    j["scheduler"] = a->scheduler;
    range(j, "inline_msgs_per_s", inline_rate);
    // *_stream_*: the chain's own rate, from the source's first send to the sink's last
    // arrival; *_msgs_per_s also counts building, starting and ending the graph.
    if (threads) {
      range(j, "threaded_msgs_per_s", threaded_rate);
      j["threaded_stream_msgs_per_s"] = median(threaded_stream);
      range(j, "threaded_stream_msgs_per_s", threaded_stream);
    }
    if (pool) {
      range(j, "pool_msgs_per_s", pool_rate);
      j["pool_stream_msgs_per_s"] = median(pool_stream);
      range(j, "pool_stream_msgs_per_s", pool_stream);
    }
    // Paired: each repeat's own ratio (its runs are back to back, so a busy spell of the
    // machine tends to hit both), then their median and range.
    auto paired = [&](const std::string& key, const std::vector<double>& a,
                      const std::vector<double>& b) {
      std::vector<double> r;
      for (size_t k = 0; k < a.size() && k < b.size(); ++k) r.push_back(a[k] / b[k]);
      j[key] = median(r);
      range(j, key, r);
    };
    if (threads && pool) {
      j["pool_over_threaded"] = median(pool_rate) / median(threaded_rate);
      j["pool_stream_over_threaded"] = median(pool_stream) / median(threaded_stream);
      paired("pool_over_threaded_paired", pool_stream, threaded_stream);
    }
    if (pool && a->idle_nodes > 0) {
      j["idle_nodes"] = a->idle_nodes;
      j["pool_idle_msgs_per_s"] = median(idle_rate);
      range(j, "pool_idle_msgs_per_s", idle_rate);
      j["pool_idle_over_pool"] = median(idle_rate) / median(pool_rate);
      j["pool_idle_stream_msgs_per_s"] = median(idle_stream);
      range(j, "pool_idle_stream_msgs_per_s", idle_stream);
      j["pool_idle_stream_over_pool"] = median(idle_stream) / median(pool_stream);
      paired("pool_idle_over_pool_paired", idle_stream, pool_stream);
    }
    std::cout << j.dump() << std::endl;
  });
});

}  // namespace tether::cli
