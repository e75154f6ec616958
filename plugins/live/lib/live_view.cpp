#include "live_view.hpp"

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <condition_variable>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include <tether/json_messages.hpp>

#include "packet_codec.hpp"
#include "web_assets.hpp"

namespace tether::live {

using nlohmann::json;

namespace {

// The statistics channel's schema: what /tether/stats carries (see docs/live.md).
const char* kStatsSchema = R"({
  "title": "tether.LiveStats",
  "description": "Statistics of a running tether graph, published by the live view",
  "type": "object",
  "properties": {
    "timestamp": {"type": "object", "properties": {"sec": {"type": "integer"}, "nsec": {"type": "integer"}}},
    "wall_s": {"type": "number", "description": "seconds since the run started"},
    "nodes": {"type": "array", "items": {"type": "object", "properties": {
      "name": {"type": "string"}, "messages": {"type": "integer"},
      "rate_hz": {"type": "number"}, "mean_us": {"type": "number"}, "p50_us": {"type": "number"},
      "p99_us": {"type": "number"}, "max_us": {"type": "number"},
      "latency_p50_us": {"type": "number"}, "latency_p99_us": {"type": "number"}}}},
    "edges": {"type": "array", "items": {"type": "object", "properties": {
      "from": {"type": "string"}, "to": {"type": "string"}, "delivered": {"type": "integer"},
      "dropped": {"type": "integer"}, "depth": {"type": "integer"}}}},
    "live": {"type": "object", "properties": {
      "encoded": {"type": "integer"}, "thinned": {"type": "integer"},
      "dropped": {"type": "integer"}, "failed": {"type": "integer"},
      "clients": {"type": "array", "items": {"type": "object"}}}}
  }
})";

const char* kStatsTopic = "/tether/stats";

}  // namespace

void lower_priority() {
  // Linux: nice applies per thread (by its tid); a view that competes with the graph for a
  // busy CPU loses, so the graph's frame rate and latency stay as they were.
  setpriority(PRIO_PROCESS, static_cast<id_t>(syscall(SYS_gettid)), 10);
}

namespace {

std::string param_type_name(ParamType t) { return to_string(t); }

json param_spec_json(const std::string& node, const ParamSpec& ps, const ParamValue& value) {
  json j = parameter(node + "." + ps.name, value);
  j["param"] = ps.name;
  j["param_type"] = param_type_name(ps.type);
  j["default"] = parameter("", ps.default_value)["value"];
  j["doc"] = ps.doc;
  j["dynamic"] = ps.dynamic;
  if (ps.min) j["min"] = *ps.min;
  if (ps.max) j["max"] = *ps.max;
  if (!ps.choices.empty()) j["choices"] = ps.choices;
  if (ps.type == ParamType::DoubleList) {
    j["min_size"] = ps.min_size;
    if (ps.max_size != SIZE_MAX) j["max_size"] = ps.max_size;
  }
  return j;
}

}  // namespace

struct LiveView::Impl {
  struct Chan {
    Channel info;
    std::string type;  ///< tether type
    int node = -1, output = -1;
    std::mutex m;
    Packet pending;    ///< newest message not yet encoded
    int64_t next_ok_ns = 0;
    bool failed = false;
  };

  Runtime& rt;
  LiveOptions opt;
  CodecOptions images;  ///< the encoders' settings: images as JPEG at opt.jpeg_quality
  std::vector<std::unique_ptr<Chan>> chans;          ///< channel id = index
  std::vector<std::vector<Chan*>> by_port;           ///< [node][output], null: not served
  uint32_t stats_id = 0;
  json graph;
  std::unique_ptr<FoxgloveServer> server;

  std::mutex m;  ///< stops the encoder; `latest_stats`, counters
  std::condition_variable wake;
  bool stop = false;
  static constexpr int kPollMs = 5;  ///< how often the encoder looks for new messages
  std::string latest_stats = "{}";
  LiveCounters counters;
  std::atomic<uint64_t> thinned{0};
  std::atomic<int64_t> newest_stamp{0};
  std::thread encoder;

  Impl(Runtime& r, LiveOptions o) : rt(r), opt(std::move(o)) {
    images = {{"image_format", "jpeg"}, {"jpeg_quality", std::to_string(opt.jpeg_quality)}};
  }

  void build_channels() {
    const Graph& g = rt.graph();
    by_port.resize(g.nodes.size());
    for (size_t n = 0; n < g.nodes.size(); ++n) {
      const GraphNode& gn = g.nodes[n];
      by_port[n].assign(gn.spec.outputs().size(), nullptr);
      for (size_t o = 0; o < gn.spec.outputs().size(); ++o) {
        const std::string type = o < gn.output_types.size() ? gn.output_types[o] : "";
        // Every type with a JSON form in the MessageRegistry, a plugin's own included; not
        // Empty, StereoPair or a type nothing registered.
        if (!record::is_recordable(type)) continue;
        auto c = std::make_unique<Chan>();
        const record::ChannelEncoding e = record::channel_encoding(type, images);
        c->info.id = static_cast<uint32_t>(chans.size());
        c->info.topic = "/" + gn.desc.name + "/" + gn.spec.outputs()[o].name;
        c->info.encoding = e.message_encoding;
        c->info.schema_name = e.schema_name;
        c->info.schema = e.schema_text;
        c->info.schema_encoding = e.schema_encoding;
        c->type = type;
        c->node = static_cast<int>(n);
        c->output = static_cast<int>(o);
        by_port[n][o] = c.get();
        chans.push_back(std::move(c));
      }
    }
    auto s = std::make_unique<Chan>();
    s->info.id = stats_id = static_cast<uint32_t>(chans.size());
    s->info.topic = kStatsTopic;
    s->info.schema_name = "tether.LiveStats";
    s->info.schema = kStatsSchema;
    s->type = "LiveStats";
    chans.push_back(std::move(s));
  }

  void build_graph_json() {
    const Graph& g = rt.graph();
    json nodes = json::array();
    for (size_t n = 0; n < g.nodes.size(); ++n) {
      const GraphNode& gn = g.nodes[n];
      json ins = json::array(), outs = json::array(), params = json::array();
      for (size_t i = 0; i < gn.spec.inputs().size(); ++i) {
        const PortSpec& p = gn.spec.inputs()[i];
        ins.push_back({{"name", p.name},
                       {"type", i < gn.input_types.size() && !gn.input_types[i].empty()
                                    ? gn.input_types[i] : p.type},
                       {"latest", p.mode == InputMode::Latest},
                       {"doc", p.doc}});
      }
      for (size_t o = 0; o < gn.spec.outputs().size(); ++o) {
        const PortSpec& p = gn.spec.outputs()[o];
        json out = {{"name", p.name},
                    {"type", o < gn.output_types.size() ? gn.output_types[o] : p.type},
                    {"doc", p.doc}};
        if (by_port[n][o]) {
          out["topic"] = by_port[n][o]->info.topic;
          out["channel"] = by_port[n][o]->info.id;
        }
        outs.push_back(std::move(out));
      }
      for (const auto& ps : gn.spec.params())
        params.push_back(param_spec_json(gn.desc.name, ps, gn.params.raw(ps.name)));
      nodes.push_back({{"name", gn.desc.name},
                       {"plugin", gn.desc.plugin},
                       {"doc", gn.spec.doc()},
                       {"inputs", std::move(ins)},
                       {"outputs", std::move(outs)},
                       {"params", std::move(params)}});
    }
    json edges = json::array();
    for (const auto& e : g.edges)
      edges.push_back({{"from", e.desc.from_node + "." + e.desc.from_port},
                       {"to", e.desc.to_node + "." + e.desc.to_port},
                       {"type", e.type},
                       {"policy", to_string(e.desc.policy)},
                       {"depth", e.desc.depth},
                       {"delayed", e.desc.delayed}});
    graph = {{"file", opt.graph_file},
             {"nodes", std::move(nodes)},
             {"edges", std::move(edges)},
             {"topo_order", g.topo_order},
             {"dot", g.to_dot()},
             {"stats_topic", kStatsTopic}};
  }

  // On the sending node's thread: keep the packet for the encoder, nothing more.
  void tap(int node, int output, const Packet& p) {
    Chan* c = by_port[node][output];
    if (!c) return;
    const int64_t now = now_ns();
    {
      std::lock_guard<std::mutex> lock(c->m);
      if (now < c->next_ok_ns || c->failed) {
        thinned.fetch_add(1, std::memory_order_relaxed);
        return;
      }
      // 10% slack: a stream at exactly max_hz, with jitter, is kept whole.
      c->next_ok_ns = now + static_cast<int64_t>(0.9e9 / opt.max_hz);
      if (!c->pending.empty()) thinned.fetch_add(1, std::memory_order_relaxed);
      c->pending = p;
    }
    int64_t seen = newest_stamp.load(std::memory_order_relaxed);
    while (p.stamp_ns > seen && !newest_stamp.compare_exchange_weak(seen, p.stamp_ns)) {
    }
    // No wake-up from here: the encoder looks every kPollMs, so that the graph's threads make
    // no system call for the view.
  }

  // The clock of the run: the steady clock in real-time runs, the packets' own (replay, sim
  // time, deterministic rounds) when they are far from it.
  int64_t clock_ns() const {
    const int64_t now = now_ns(), seen = newest_stamp.load();
    if (seen != 0 && (opt.deterministic || std::llabs(seen - now) > 60'000'000'000LL)) return seen;
    return now;
  }

  void encode_pending() {
    for (auto& c : chans) {
      Packet p;
      {
        std::lock_guard<std::mutex> lock(c->m);
        if (c->pending.empty()) continue;
        p = std::move(c->pending);
        c->pending = Packet();
      }
      try {
        auto payload = std::make_shared<const std::string>(record::encode_packet(p, images));
        server->publish(c->info.id, static_cast<uint64_t>(std::max<int64_t>(p.stamp_ns, 0)),
                        std::move(payload));
        std::lock_guard<std::mutex> lock(m);
        ++counters.encoded;
      } catch (const std::exception& e) {
        spdlog::warn("live view: cannot encode a message of {} ({}): {}; the channel stays quiet",
                     c->info.topic, c->type, e.what());
        {
          std::lock_guard<std::mutex> lock(c->m);
          c->failed = true;
        }
        std::lock_guard<std::mutex> lock(m);
        ++counters.failed;
      }
    }
  }

  /// Rates are over the last two seconds or so: one stats period alone is too few frames.
  json stats_json(std::deque<std::pair<double, std::map<std::string, uint64_t>>>& history,
                  int64_t stamp_ns) {
    const RunResult r = rt.live_stats();
    std::map<std::string, uint64_t> now;
    for (const auto& n : r.nodes) now[n.name] = n.messages;
    if (!history.empty() && r.wall_s < history.back().first) history.clear();  // a new run
    history.emplace_back(r.wall_s, now);
    while (history.size() > 2 && history[1].first <= r.wall_s - 2.0) history.pop_front();
    const double dt = r.wall_s - history.front().first;
    auto& prev = history.front().second;
    json nodes = json::array();
    for (const auto& n : r.nodes) {
      const uint64_t before = prev.count(n.name) ? prev[n.name] : 0;
      json j = {{"name", n.name},         {"messages", n.messages},
                {"rate_hz", dt > 0 ? (n.messages - before) / dt : 0.0},
                {"mean_us", n.mean_us},   {"p50_us", n.p50_us},
                {"p99_us", n.p99_us},     {"max_us", n.max_us}};
      if (n.latency_samples) {
        j["latency_p50_us"] = n.latency_p50_us;
        j["latency_p99_us"] = n.latency_p99_us;
      }
      nodes.push_back(std::move(j));
    }
    json edges = json::array();
    for (const auto& e : r.edges)
      edges.push_back({{"from", e.from}, {"to", e.to}, {"delivered", e.delivered},
                       {"dropped", e.dropped}, {"depth", e.depth}});
    json clients = json::array();
    for (const auto& c : server->clients())
      clients.push_back({{"remote", c.remote}, {"subscriptions", c.subscriptions},
                         {"sent", c.sent}, {"dropped", c.dropped}, {"queued", c.queued},
                         {"buffered", c.buffered}});
    const LiveCounters k = snapshot();
    return {{"timestamp", msgs::time_to_json(stamp_ns)},
            {"wall_s", r.wall_s},
            {"running", !r.nodes.empty()},
            {"nodes", std::move(nodes)},
            {"edges", std::move(edges)},
            {"live", {{"encoded", k.encoded}, {"thinned", k.thinned}, {"dropped", k.dropped},
                      {"failed", k.failed}, {"clients", std::move(clients)}}}};
  }

  LiveCounters snapshot() {
    std::lock_guard<std::mutex> lock(m);
    LiveCounters k = counters;
    k.thinned = thinned.load();
    k.dropped = server ? server->dropped() : 0;
    return k;
  }

  void encoder_loop() {
    std::deque<std::pair<double, std::map<std::string, uint64_t>>> history;
    const auto stats_period = std::chrono::duration<double>(1.0 / opt.stats_hz);
    const auto time_period = std::chrono::milliseconds(100);
    auto next_stats = std::chrono::steady_clock::now();
    auto next_time = next_stats;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(m);
        wake.wait_for(lock, std::chrono::milliseconds(kPollMs), [this] { return stop; });
        if (stop) return;
      }
      encode_pending();
      const auto now = std::chrono::steady_clock::now();
      if (now >= next_time) {
        next_time = now + time_period;
        server->publish_time(static_cast<uint64_t>(std::max<int64_t>(clock_ns(), 0)));
      }
      if (now >= next_stats) {
        next_stats = now + std::chrono::duration_cast<std::chrono::steady_clock::duration>(stats_period);
        const int64_t stamp = std::max<int64_t>(clock_ns(), 0);
        const std::string text = stats_json(history, stamp).dump();
        {
          std::lock_guard<std::mutex> lock(m);
          latest_stats = text;
        }
        if (server->subscribed(stats_id))
          server->publish(stats_id, static_cast<uint64_t>(stamp),
                          std::make_shared<const std::string>(text));
      }
    }
  }

  json get_parameters(const std::vector<std::string>& names) {
    json out = json::array();
    const Graph& g = rt.graph();
    for (const auto& gn : g.nodes) {
      for (const auto& ps : rt.get_params(gn.desc.name)) {
        const std::string full = gn.desc.name + "." + ps.spec.name;
        if (!names.empty() && std::find(names.begin(), names.end(), full) == names.end()) continue;
        out.push_back(parameter(full, ps.value));
      }
    }
    return out;
  }

  std::vector<std::pair<std::string, std::string>> set_parameters(const json& params, json& values) {
    std::vector<std::pair<std::string, std::string>> errors;
    for (const auto& p : params) {
      if (!p.is_object() || !p.contains("name") || !p["name"].is_string()) {
        errors.push_back({"", "setParameters: each parameter needs a \"name\" string"});
        continue;
      }
      const std::string name = p["name"].get<std::string>();
      std::string node, param;
      if (!split_parameter_name(name, node, param)) {
        errors.push_back({name, "parameter '" + name + "': names are NODE.PARAM (e.g. kf.q)"});
        continue;
      }
      ConfigValue value;
      std::string err = config_from_json(p.contains("value") ? p["value"] : json(), value);
      if (!err.empty()) err = "node '" + node + "': parameter '" + param + "' " + err;
      if (err.empty()) err = rt.set_param(node, param, value);
      std::vector<ParamState> now;
      try {
        now = rt.get_params(node);
      } catch (const std::out_of_range&) {
      }
      for (const auto& ps : now) {
        if (ps.spec.name != param) continue;
        ParamValue typed = ps.value;
        // Accepted: the value as typed (the node gets it between two process() calls).
        if (err.empty()) ps.spec.parse(value, typed);
        values.push_back(parameter(name, typed));
      }
      if (!err.empty()) {
        spdlog::info("live view: refused {} = {}: {}", name, p.value("value", json()).dump(), err);
        errors.push_back({name, err});
      } else {
        spdlog::info("live view: {} set to {}", name, p["value"].dump());
      }
    }
    return errors;
  }

  bool http_get(const std::string& path, std::string& body, std::string& type) {
    if (path == "/api/graph") {
      body = graph.dump();
      type = "application/json";
      return true;
    }
    if (path == "/api/stats") {
      std::lock_guard<std::mutex> lock(m);
      body = latest_stats;
      type = "application/json";
      return true;
    }
    const WebAsset* a = find_web_asset(path == "/" ? "/index.html" : path);
    if (!a) return false;
    body = a->body;
    type = a->content_type;
    return true;
  }
};

LiveView::LiveView(Runtime& rt, LiveOptions options)
    : impl_(std::make_unique<Impl>(rt, std::move(options))) {
  Impl& s = *impl_;
  if (!(s.opt.max_hz > 0)) throw std::invalid_argument("live view: max_hz must be > 0");
  if (!(s.opt.stats_hz > 0)) throw std::invalid_argument("live view: stats_hz must be > 0");
  s.build_channels();
  s.build_graph_json();
  std::vector<Channel> channels;
  for (const auto& c : s.chans) channels.push_back(c->info);

  FoxgloveServer::Callbacks cb;
  cb.on_subscription = [&s](uint32_t ch, bool on) {
    const auto& c = *s.chans.at(ch);
    if (c.node >= 0) s.rt.tap_output(c.node, c.output, on);
  };
  cb.get_parameters = [&s](const std::vector<std::string>& names) { return s.get_parameters(names); };
  cb.set_parameters = [&s](const json& params, json& values) { return s.set_parameters(params, values); };
  cb.http_get = [&s](const std::string& path, std::string& body, std::string& type) {
    return s.http_get(path, body, type);
  };
  ServerOptions so = s.opt.server;
  so.capabilities.push_back("time");
  so.on_thread_start = lower_priority;
  so.metadata["graph"] = s.opt.graph_file;
  so.metadata["stats_topic"] = kStatsTopic;
  s.server = std::make_unique<FoxgloveServer>(so, std::move(channels), std::move(cb));

  rt.set_output_tap([&s](int node, int output, const Packet& p) { s.tap(node, output, p); });
  rt.set_param_listener([&s](const std::string& node, const std::string& param, const ParamValue& v) {
    s.server->parameters_changed(json::array({parameter(node + "." + param, v)}));
  });
  s.encoder = std::thread([&s] {
    lower_priority();
    s.encoder_loop();
  });
}

LiveView::~LiveView() {
  Impl& s = *impl_;
  s.rt.set_output_tap(nullptr);
  s.rt.set_param_listener(nullptr);
  for (const auto& c : s.chans)
    if (c->node >= 0) s.rt.tap_output(c->node, c->output, false);
  {
    std::lock_guard<std::mutex> lock(s.m);
    s.stop = true;
  }
  s.wake.notify_one();
  if (s.encoder.joinable()) s.encoder.join();
  const LiveCounters k = s.snapshot();
  spdlog::info("live view: {} messages encoded, {} thinned (max {} Hz), {} frames dropped for "
               "slow clients", k.encoded, k.thinned, s.opt.max_hz, k.dropped);
  s.server.reset();
}

std::string LiveView::url() const { return impl_->server->url(); }
uint16_t LiveView::port() const { return impl_->server->port(); }
LiveCounters LiveView::counters() const { return impl_->snapshot(); }
json LiveView::graph_json() const { return impl_->graph; }

}  // namespace tether::live
