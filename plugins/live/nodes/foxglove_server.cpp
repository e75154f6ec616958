// foxglove_server: serves the streams wired to it over the Foxglove WebSocket protocol, for
// graphs that choose what they show (`tether run --live` serves every output instead, with
// parameters, statistics and the page). One input per topic listed in `topics` (in0..inN-1,
// like mcap_recorder's, with the recorder's schemas); a channel is advertised when its first
// message arrives (an Any input learns its type only then). Messages are encoded only while a
// client subscribes, at most `max_hz` a second per topic; wire it with drop-oldest or
// keep-latest edges so that it never holds up the producers.
#include <spdlog/spdlog.h>

#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <tether/plugin.hpp>

#include "live_server.hpp"
#include "live_view.hpp"
#include "packet_codec.hpp"

namespace tether::live {

class FoxgloveServerNode : public Node {
 public:
  static constexpr int kDefaultInputs = 8;

  void declare(Spec& s) override {
    s.doc("Serves its inputs (any recordable type) to Foxglove over WebSocket.");
    s.own_thread();  // encodes (JPEG) on a thread of its own, never on a pool worker
    topics_ = split(s.config<std::string>("topics", ""));
    const int inputs = topics_.empty() ? kDefaultInputs : static_cast<int>(topics_.size());
    for (int i = 0; i < inputs; ++i)
      in_.push_back(s.input<Any>("in" + std::to_string(i), "stream served as topic '" + topic(i) + "'")
                        .optional());
    s.sync(SyncPolicy::Any);
    s.param("topics", &topics_text_, "",
            "comma-separated topic names for in0, in1, ..., one input each (none: eight inputs "
            "served as /in0../in7)");
    s.param("address", &address_, "127.0.0.1",
            "where to listen: 127.0.0.1 (this computer only) or 0.0.0.0 (every network)");
    s.param("port", &port_, 8765, "TCP port (0: any free one, logged)").range(0, 65535);
    s.param("token", &token_, "", "when set, clients must give ?token=TOKEN in the URL");
    s.param("max_hz", &max_hz_, 30.0, "at most this many messages a second per topic")
        .range(0.1, 1000)
        .dynamic();
    s.param("jpeg_quality", &jpeg_quality_, 80, "JPEG quality of images").range(1, 100);
  }

  void start(const Params&) override {
    options_ = {{"image_format", "jpeg"}, {"jpeg_quality", std::to_string(jpeg_quality_)}};
    ServerOptions o;
    o.address = address_;
    o.port = static_cast<uint16_t>(port_);
    o.token = token_;
    o.name = "tether foxglove_server";
    o.parameters = false;
    o.on_thread_start = lower_priority;
    channel_.assign(in_.size(), -1);
    next_ok_.assign(in_.size(), 0);
    FoxgloveServer::Callbacks cb;
    cb.http_get = [](const std::string& path, std::string& body, std::string& type) {
      body = "foxglove_server serves WebSocket clients (Foxglove); the page is `tether run --live`'s\n";
      type = "text/plain";
      return path == "/";
    };
    server_ = std::make_unique<FoxgloveServer>(o, std::vector<Channel>{}, std::move(cb));
    spdlog::info("foxglove_server: {} (Foxglove: ws{})", server_->url(), server_->url().substr(4));
  }

  void process(Context& ctx) override {
    for (size_t i = 0; i < in_.size(); ++i) {
      const Packet& p = ctx.packet(in_[i]);
      if (p.empty()) continue;
      if (channel_[i] < 0) open(i, p.type());
      const uint32_t id = static_cast<uint32_t>(channel_[i]);
      const int64_t now = now_ns();
      if (!server_->subscribed(id) || now < next_ok_[i]) continue;
      next_ok_[i] = now + static_cast<int64_t>(0.9e9 / max_hz_);
      server_->publish(id, static_cast<uint64_t>(std::max<int64_t>(p.stamp_ns, 0)),
                       std::make_shared<const std::string>(record::encode_packet(p, options_)));
    }
  }

  void stop() override {
    if (server_)
      spdlog::info("foxglove_server: {} frames dropped for slow clients", server_->dropped());
    server_.reset();
  }

 private:
  static std::vector<std::string> split(const std::string& text) {
    std::vector<std::string> out;
    std::stringstream ss(text);
    std::string t;
    while (std::getline(ss, t, ',')) {
      const size_t a = t.find_first_not_of(" \t"), b = t.find_last_not_of(" \t");
      out.push_back(a == std::string::npos ? "" : t.substr(a, b - a + 1));
    }
    return out;
  }
  std::string topic(size_t i) const {
    return i < topics_.size() && !topics_[i].empty() ? topics_[i] : "/in" + std::to_string(i);
  }
  void open(size_t i, const std::string& type) {
    record::ChannelEncoding e;
    try {
      e = record::channel_encoding(type, options_);
    } catch (const record::CodecError& err) {
      throw std::runtime_error("input in" + std::to_string(i) + " (topic '" + topic(i) +
                               "'): " + err.what());
    }
    Channel c;
    c.id = static_cast<uint32_t>(i);
    c.topic = topic(i);
    c.encoding = e.message_encoding;
    c.schema_name = e.schema_name;
    c.schema = e.schema_text;
    c.schema_encoding = e.schema_encoding;
    server_->add_channel(c);
    channel_[i] = static_cast<int>(i);
  }

  std::vector<Input<Any>> in_;
  std::vector<std::string> topics_;
  std::string topics_text_, address_, token_;
  int port_ = 8765;
  double max_hz_ = 30;
  int jpeg_quality_ = 80;
  CodecOptions options_;  ///< the encoders' settings (images: JPEG at jpeg_quality)
  std::vector<int> channel_;
  std::vector<int64_t> next_ok_;
  std::unique_ptr<FoxgloveServer> server_;
};

}  // namespace tether::live

TETHER_PLUGIN(tether::live::FoxgloveServerNode, "foxglove_server")
