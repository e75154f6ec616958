// `tether run GRAPH --live [ADDRESS:]PORT`: the live view beside the run (docs/live.md). The
// options join `tether run` through tether::cli::RunExtension, so the core knows nothing of
// Foxglove.
#include <spdlog/spdlog.h>

#include <memory>
#include <tether/cli.hpp>
#include <tether/runtime.hpp>

#include "live_view.hpp"

namespace tether::live {
namespace {

struct LiveArgs {
  std::string where;  ///< "[ADDRESS:]PORT"; empty: no live view
  std::string token;
  double max_hz = 30;
  int jpeg_quality = 80;
  size_t queue = 32;
};

/// "8765", ":8765", "0.0.0.0:8765", "[::1]:8765"; false when it is none of these.
bool parse_where(const std::string& text, std::string& address, uint16_t& port) {
  std::string p = text;
  address = "127.0.0.1";
  const size_t colon = text.rfind(':');
  if (colon != std::string::npos) {
    std::string a = text.substr(0, colon);
    if (a.size() >= 2 && a.front() == '[' && a.back() == ']') a = a.substr(1, a.size() - 2);
    if (!a.empty()) address = a;
    p = text.substr(colon + 1);
  }
  if (p.empty() || p.size() > 5 || p.find_first_not_of("0123456789") != std::string::npos)
    return false;
  const long v = std::stol(p);
  if (v > 65535) return false;
  port = static_cast<uint16_t>(v);
  return true;
}

std::shared_ptr<LiveArgs>& live_args() {
  static std::shared_ptr<LiveArgs> args;
  return args;
}

const cli::RunExtensionRegistrar registrar(cli::RunExtension{
    [](CLI::App& run) {
      auto a = std::make_shared<LiveArgs>();
      // Options live as long as the subcommand: the attach step below reads them.
      run.add_option("--live", a->where,
                     "serve the running graph over the Foxglove WebSocket protocol and a status "
                     "page at http://ADDRESS:PORT/ ([ADDRESS:]PORT; address 127.0.0.1 unless "
                     "given; port 0: any free one)");
      run.add_option("--live-token", a->token,
                     "clients must give ?token=TOKEN in the URL (set it when the address is not "
                     "127.0.0.1)");
      run.add_option("--live-max-hz", a->max_hz, "at most this many messages a second per channel")
          ->capture_default_str()
          ->check(CLI::Range(0.1, 1000.0));
      run.add_option("--live-jpeg-quality", a->jpeg_quality, "JPEG quality of images (1-100)")
          ->capture_default_str()
          ->check(CLI::Range(1, 100));
      run.add_option("--live-queue", a->queue,
                     "messages waiting per client before the oldest is dropped")
          ->capture_default_str()
          ->check(CLI::Range(1, 10000));
      live_args() = a;
    },
    [](Runtime& rt, const RunOptions& options, const std::string& graph_file) -> std::shared_ptr<void> {
      const auto& a = live_args();
      if (!a || a->where.empty()) return nullptr;
      LiveOptions o;
      if (!parse_where(a->where, o.server.address, o.server.port)) {
        spdlog::error("--live '{}': expected [ADDRESS:]PORT, e.g. 8765, 0.0.0.0:8765 or 0 for any "
                      "free port", a->where);
        cli::fail(2);
      }
      if (a->token.empty() && o.server.address != "127.0.0.1" && o.server.address != "localhost" &&
          o.server.address != "::1")
        spdlog::warn("live view on {} without --live-token: anyone on that network can change "
                     "parameters of this graph", o.server.address);
      o.server.token = a->token;
      o.server.queue_messages = a->queue;
      o.max_hz = a->max_hz;
      o.jpeg_quality = a->jpeg_quality;
      o.graph_file = graph_file;
      o.deterministic = options.deterministic;
      auto view = std::make_shared<LiveView>(rt, std::move(o));
      const std::string url = view->url();
      std::string ws = "ws" + url.substr(4);
      spdlog::info("live view: {} (Foxglove: open connection, Foxglove WebSocket, {})", url, ws);
      return view;
    }});

}  // namespace
}  // namespace tether::live
