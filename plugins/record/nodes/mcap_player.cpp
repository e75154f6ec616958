// mcap_player: replays an MCAP log into a graph. Ports are typed before a graph runs, so the
// player has one output per framework type, and each output replays the topic named by its
// `<port>_topic` param (all empty: each output takes the log's only channel of its type).
// Messages go out in log-time order with their recorded stamps, paced at `rate` times the
// recorded speed (0: as fast as possible; deterministic runs never pace), so a deterministic
// replay gives identical outputs every time.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <stdexcept>

#include <tether/diagnostics.hpp>
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include "mcap_reader.hpp"
#include "packet_codec.hpp"

namespace tether::record {

class McapPlayer : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("Replays an MCAP log: one output per type, each fed by a topic of the log.");
    image_ = s.output<Image>("image", "frames (foxglove.CompressedImage or RawImage)");
    depth_ = s.output<DepthImage>("depth", "depth images (foxglove.RawImage 32FC1)");
    target_ = s.output<Target>("target", "targets (tether.Target)");
    truth_ = s.output<GroundTruth>("truth", "ground truth (tether.GroundTruth)");
    window_ = s.output<Window>("window", "search windows (tether.Window)");
    estimate_ = s.output<StateEstimate>("estimate", "filter states (tether.StateEstimate)");
    velocity_ = s.output<VelocityCommand>("velocity", "base commands (tether.VelocityCommand)");
    pantilt_ = s.output<PanTiltCommand>("pantilt", "camera head commands (tether.PanTiltCommand)");
    odometry_ = s.output<OdometryPose>("odometry", "base poses (foxglove.Odometry)");
    s.param("path", &path_, "", "MCAP log to replay").required();
    for (size_t i = 0; i < kPorts; ++i)
      s.param(std::string(ports()[i].name) + "_topic", &chosen_[i], "",
              std::string("topic replayed on output '") + ports()[i].name + "' (" +
                  ports()[i].type + ")");
    s.param("rate", &rate_, 1.0,
            "replay speed: 1 recorded speed, 2 twice as fast, 0 as fast as possible")
        .range(0, 1e6);
    s.param("replay_unverified", &replay_unverified_, false,
            "damaged log: also replay the messages no CRC vouches for (they may hold the damage)");
  }

  void start(const Params&) override {
    reader_ = std::make_unique<McapReader>(path_);
    const size_t replayable = replayable_messages();

    std::array<std::string, kPorts> chosen = chosen_;
    if (std::all_of(chosen.begin(), chosen.end(), [](const std::string& t) { return t.empty(); }))
      auto_select(chosen);

    std::map<uint16_t, int> port_of_channel;
    for (size_t i = 0; i < kPorts; ++i) {
      if (chosen[i].empty()) continue;
      const Port& port = ports()[i];
      const McapChannel* c = reader_->find_topic(chosen[i]);
      if (!c)
        throw std::invalid_argument("param '" + std::string(port.name) + "_topic': log '" +
                                    path_ + "' has no topic '" + chosen[i] + "'" +
                                    did_you_mean(chosen[i], topic_names()) +
                                    " (topics: " + topic_list() + ")");
      const std::string type = channel_tether_type(*c, reader_->schema_of(*c));
      if (type != port.type)
        throw std::invalid_argument("param '" + std::string(port.name) + "_topic': topic '" +
                                    chosen[i] + "' holds " + (type.empty() ? "an unknown type" : type) +
                                    ", output '" + port.name + "' sends " + port.type +
                                    " (topics: " + topic_list() + ")");
      port_of_channel[c->id] = static_cast<int>(i);
    }
    for (size_t i = 0; i < replayable; ++i) {
      const McapMessageRef& m = reader_->messages()[i];
      auto it = port_of_channel.find(m.channel_id);
      if (it != port_of_channel.end()) queue_.push_back({m, it->second});
    }
    std::stable_sort(queue_.begin(), queue_.end(), [](const Item& a, const Item& b) {
      return a.ref.log_time < b.ref.log_time;
    });
  }

  void process(Context& ctx) override {
    if (next_ >= queue_.size() || ctx.stopping()) {
      ctx.finish();
      return;
    }
    const uint64_t t = queue_[next_].ref.log_time;
    if (first_steady_ns_ < 0) {
      first_steady_ns_ = now_ns();
      first_log_time_ = t;
    } else if (rate_ > 0) {
      ctx.sleep_until(first_steady_ns_ +
                      static_cast<int64_t>(static_cast<double>(t - first_log_time_) / rate_));
    }
    ctx.set_stamp(static_cast<int64_t>(t));
    // Everything recorded at one instant goes out in one firing, so stamp-synchronised
    // consumers see the set together.
    for (; next_ < queue_.size() && queue_[next_].ref.log_time == t; ++next_) send(ctx, queue_[next_]);
  }

  size_t replayed() const { return next_; }

 private:
  struct Port {
    const char* name;
    const char* type;
  };
  static constexpr size_t kPorts = 9;
  static const std::array<Port, kPorts>& ports() {
    static const std::array<Port, kPorts> p = {{{"image", "Image"},
                                                {"depth", "DepthImage"},
                                                {"target", "Target"},
                                                {"window", "Window"},
                                                {"estimate", "StateEstimate"},
                                                {"velocity", "VelocityCommand"},
                                                {"pantilt", "PanTiltCommand"},
                                                {"odometry", "OdometryPose"},
                                                {"truth", "GroundTruth"}}};
    return p;
  }
  struct Item {
    McapMessageRef ref;
    int port;
  };

  // How many leading messages (file order) go out. A cut log: all it holds. A damaged one
  // (a CRC that does not match, a record that is not what it says): only those a matching CRC
  // vouches for, as `fit` does, since any other may hold the damage; none vouched for is an
  // error unless `replay_unverified` asks for them anyway.
  size_t replayable_messages() const {
    const McapStatus& st = reader_->status();
    const size_t read = reader_->messages().size();
    if (!st.damaged) {
      if (st.complete) return read;
      spdlog::warn("mcap_player: '{}': {}; replaying the readable part", path_, st.describe(read));
      return read;
    }
    const std::string what = "damaged log: " + st.problem + "; read " + std::to_string(read) +
                             " messages up to byte " + std::to_string(st.readable_bytes) + " of " +
                             std::to_string(st.file_size);
    if (st.intact_messages >= read) {
      spdlog::warn("mcap_player: '{}': {}; a matching CRC vouches for every message read "
                   "(before the damage), replaying all {}",
                   path_, what, read);
      return read;
    }
    if (replay_unverified_) {
      spdlog::warn("mcap_player: '{}': {}; replay_unverified: replaying all {}, of which {} no "
                   "CRC vouches for and any may hold the damage",
                   path_, what, read, read - st.intact_messages);
      return read;
    }
    if (st.intact_messages == 0)
      throw std::runtime_error(
          "log '" + path_ + "': " + what + ". No CRC that matched vouches for any message (an " +
          "unchunked log has only its data section's), so any of them may hold the damage: not " +
          "replaying it. `tether log info` shows the log; replay an undamaged copy, or set " +
          "param 'replay_unverified: true' to replay the " + std::to_string(read) +
          " messages anyway");
    spdlog::warn("mcap_player: '{}': {}; replaying only the {} messages before the damage (in "
                 "chunks whose CRC matches), leaving out the other {} (param "
                 "'replay_unverified: true' replays them too)",
                 path_, what, st.intact_messages, read - st.intact_messages);
    return st.intact_messages;
  }

  std::vector<std::string> topic_names() const {
    std::vector<std::string> names;
    for (const auto& [id, c] : reader_->channels()) names.push_back(c.topic);
    return names;
  }

  std::string topic_list() const {
    std::string s;
    for (const auto& [id, c] : reader_->channels()) {
      const std::string type = channel_tether_type(c, reader_->schema_of(c));
      s += (s.empty() ? "" : ", ") + c.topic + " (" + (type.empty() ? "?" : type) + ")";
    }
    return s.empty() ? "none" : s;
  }

  // No topic named: each output takes the only channel of its type; two of one type is
  // ambiguous and must be chosen.
  void auto_select(std::array<std::string, kPorts>& chosen) const {
    for (size_t i = 0; i < kPorts; ++i) {
      std::vector<std::string> matches;
      for (const auto& [id, c] : reader_->channels())
        if (channel_tether_type(c, reader_->schema_of(c)) == ports()[i].type)
          matches.push_back(c.topic);
      if (matches.size() > 1)
        throw std::invalid_argument("log '" + path_ + "' has " + std::to_string(matches.size()) +
                                    " " + ports()[i].type + " topics (" + topic_list() +
                                    "); choose one with param '" + ports()[i].name + "_topic'");
      if (matches.size() == 1) chosen[i] = matches[0];
    }
    if (std::all_of(chosen.begin(), chosen.end(), [](const std::string& s) { return s.empty(); }))
      throw std::invalid_argument("log '" + path_ + "' has no topic of a type the player sends (" +
                                  topic_list() + "); " +
                                  reader_->status().describe(reader_->messages().size()));
  }

  void send(Context& ctx, const Item& item) {
    const McapChannel& c = reader_->channels().at(item.ref.channel_id);
    Packet pkt;
    try {
      pkt = decode_packet(ports()[item.port].type, reader_->read_data(item.ref),
                          static_cast<int64_t>(item.ref.log_time));
    } catch (const CodecError& e) {
      throw std::runtime_error("log '" + path_ + "' topic '" + c.topic + "', message at byte " +
                               std::to_string(item.ref.data_offset) + ": " + e.what());
    }
    switch (item.port) {
      case 0: ctx.send(image_, pkt.as<Image>()); break;
      case 1: ctx.send(depth_, pkt.as<DepthImage>()); break;
      case 2: ctx.send(target_, pkt.as<Target>()); break;
      case 3: ctx.send(window_, pkt.as<Window>()); break;
      case 4: ctx.send(estimate_, pkt.as<StateEstimate>()); break;
      case 5: ctx.send(velocity_, pkt.as<VelocityCommand>()); break;
      case 6: ctx.send(pantilt_, pkt.as<PanTiltCommand>()); break;
      case 7: ctx.send(odometry_, pkt.as<OdometryPose>()); break;
      case 8: ctx.send(truth_, pkt.as<GroundTruth>()); break;
      default: break;
    }
  }

  Output<Image> image_;
  Output<DepthImage> depth_;
  Output<Target> target_;
  Output<Window> window_;
  Output<StateEstimate> estimate_;
  Output<VelocityCommand> velocity_;
  Output<PanTiltCommand> pantilt_;
  Output<OdometryPose> odometry_;
  Output<GroundTruth> truth_;

  std::string path_;
  std::array<std::string, kPorts> chosen_;  ///< the `<port>_topic` params
  double rate_ = 1.0;
  bool replay_unverified_ = false;
  std::unique_ptr<McapReader> reader_;
  std::vector<Item> queue_;
  size_t next_ = 0;
  int64_t first_steady_ns_ = -1;
  uint64_t first_log_time_ = 0;
};

}  // namespace tether::record

TETHER_PLUGIN(tether::record::McapPlayer, "mcap_player")
