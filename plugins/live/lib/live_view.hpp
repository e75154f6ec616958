// LiveView: a running graph seen from outside while it runs, through a FoxgloveServer: every
// output of every node whose type the MCAP recorder can write is a channel `/NODE/PORT` (same
// schemas and JSON encodings as plugins/record, so a layout made on a log works live), encoded
// only while someone subscribes; every parameter is `NODE.PARAM` (Runtime::set_param checks a
// change like the graph file would); `/tether/stats` carries the run's statistics twice a
// second; the built-in page is served at `/`.
//
// A packet costs the sending node a pointer copy (Runtime::set_output_tap); encoding (JPEG for
// images) happens once per message on the view's own thread, for all clients, at most
// `max_hz` times a second per channel, and the newest message replaces one not yet encoded.
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include <tether/runtime.hpp>

#include "live_server.hpp"

namespace tether::live {

struct LiveOptions {
  ServerOptions server;
  double max_hz = 30;      ///< per channel; faster streams are thinned
  int jpeg_quality = 80;   ///< images, 1..100
  double stats_hz = 2;     ///< /tether/stats
  std::string graph_file;  ///< shown on the page
  bool deterministic = false;  ///< the run's scheduler: its stamps are no wall clock
};

/// Counters of the view itself, also published in /tether/stats ("live").
struct LiveCounters {
  uint64_t encoded = 0;   ///< messages encoded
  uint64_t thinned = 0;   ///< skipped by max_hz, or replaced before they were encoded
  uint64_t dropped = 0;   ///< frames dropped from client queues (slow clients)
  uint64_t failed = 0;    ///< messages that could not be encoded
};

/// Makes the calling thread give way to the graph's threads (nice 10): the view's encoder and
/// network threads call it.
void lower_priority();

class LiveView {
 public:
  /// Takes the runtime's output tap and parameter listener and starts serving; throws
  /// std::runtime_error when the server cannot listen.
  LiveView(Runtime& rt, LiveOptions options);
  /// Stops serving; gives the tap and the listener back. Call after the run.
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  std::string url() const;
  uint16_t port() const;
  LiveCounters counters() const;
  /// The graph as the page draws it: nodes with ports, plugins, parameters (type, range,
  /// choices, doc, dynamic) and channel topics, edges with type, policy and depth.
  nlohmann::json graph_json() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tether::live
