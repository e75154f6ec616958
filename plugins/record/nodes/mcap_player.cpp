// mcap_player: replays an MCAP log or a rosbag2 bag into a graph. Ports are typed before a graph
// runs, so the player has one output per framework type, and each output replays the topic
// named by its `<port>_topic` param (all empty: each output takes the log's only channel of its
// type). tether's JSON logs decode with the types' JSON forms; ROS 2 bags (a bag folder with
// metadata.yaml, or an .mcap file; what `ros2 bag record` or tether's profile: ros2 writes)
// decode their cdr messages with the registry's ROS 2 forms, after checking that the ros2msg
// definition in the file has the fields tether reads. A split bag's files play as one.
// Messages go out in log-time order, paced at `rate`
// times the recorded speed (0: as fast as possible; deterministic runs never pace), so a
// deterministic replay gives identical outputs every time. Their stamps are the recorded log
// times (tether's logs: the capture stamps), except a ROS 2 message with a header: its
// header.stamp, the sensor's time (a ROS bag's log time is when the recorder received it).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <array>
#include <stdexcept>

#include <tether/diagnostics.hpp>
#include <tether/plugin.hpp>
#include <tether/types.hpp>

#include <tether/framework_messages.hpp>

#include "mcap_reader.hpp"
#include "packet_codec.hpp"
#include "rosbag2.hpp"

namespace tether::record {

class McapPlayer : public Node {
 public:
  void declare(Spec& s) override {
    s.doc("Replays an MCAP log or a rosbag2 bag: one output per type, each fed by a topic.");
    image_ = s.output<Image>("image", "frames (foxglove.CompressedImage or RawImage)");
    depth_ = s.output<DepthImage>("depth", "depth images (foxglove.RawImage 32FC1)");
    target_ = s.output<Target>("target", "targets (tether.Target)");
    truth_ = s.output<GroundTruth>("truth", "ground truth (tether.GroundTruth)");
    window_ = s.output<Window>("window", "search windows (tether.Window)");
    estimate_ = s.output<StateEstimate>("estimate", "filter states (tether.StateEstimate)");
    velocity_ = s.output<VelocityCommand>("velocity", "base commands (tether.VelocityCommand)");
    pantilt_ = s.output<PanTiltCommand>("pantilt", "camera head commands (tether.PanTiltCommand)");
    odometry_ = s.output<OdometryPose>("odometry", "base poses (foxglove.Odometry)");
    s.param("path", &path_, "",
            "MCAP log, or rosbag2 bag folder (metadata.yaml + .mcap files), to replay")
        .required();
    for (size_t i = 0; i < kPorts; ++i)
      s.param(std::string(ports()[i].name) + "_topic", &chosen_[i], "",
              std::string("topic replayed on output '") + ports()[i].name + "' (" +
                  ports()[i].type + ")");
    s.param("rate", &rate_, 1.0,
            "replay speed: 1 recorded speed, 2 twice as fast, 0 as fast as possible")
        .range(0, 1e6);
    s.param("replay_unverified", &replay_unverified_, false,
            "damaged log: also replay the messages no CRC vouches for (they may hold the damage)");
    s.param("check_definitions", &check_definitions_, true,
            "ROS 2 bags: refuse a topic whose ros2msg definition in the file has other fields "
            "than the ROS type tether reads (another package version)");
  }

  void start(const Params&) override {
    register_framework_messages();
    for (const std::string& f : rosbag2::bag_files(path_)) {
      files_.push_back(f);
      readers_.push_back(std::make_unique<McapReader>(f));
    }

    std::array<std::string, kPorts> chosen = chosen_;
    if (std::all_of(chosen.begin(), chosen.end(), [](const std::string& t) { return t.empty(); }))
      auto_select(chosen);

    // For each file, which port each channel feeds and how it decodes.
    bindings_.assign(readers_.size(), {});
    for (size_t i = 0; i < kPorts; ++i) {
      if (chosen[i].empty()) continue;
      const Port& port = ports()[i];
      bool found = false;
      for (size_t f = 0; f < readers_.size(); ++f) {
        const McapChannel* c = readers_[f]->find_topic(chosen[i]);
        if (!c) continue;
        found = true;
        Binding b = bind(f, *c, port.type);
        if (b.port < 0) {
          const std::vector<std::string> types = channel_types(f, *c);
          throw std::invalid_argument(
              "param '" + std::string(port.name) + "_topic': topic '" + chosen[i] + "' holds " +
              (types.empty() ? "an unknown type" : join(types)) + ", output '" + port.name +
              "' sends " + port.type + " (topics: " + topic_list() + ")");
        }
        b.port = static_cast<int>(i);
        bindings_[f][c->id] = b;
      }
      if (!found)
        throw std::invalid_argument("param '" + std::string(port.name) + "_topic': " + where() +
                                    " has no topic '" + chosen[i] + "'" +
                                    did_you_mean(chosen[i], topic_names()) +
                                    " (topics: " + topic_list() + ")");
    }
    for (size_t f = 0; f < readers_.size(); ++f) {
      const size_t replayable = replayable_messages(f);
      for (size_t i = 0; i < replayable; ++i) {
        const McapMessageRef& m = readers_[f]->messages()[i];
        auto it = bindings_[f].find(m.channel_id);
        if (it != bindings_[f].end()) queue_.push_back({m, it->second.port, static_cast<int>(f)});
      }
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
    int file;
  };
  // How a channel of one file is replayed: its port and its decoder (a ROS 2 form for cdr
  // channels, else the JSON form of `type`).
  struct Binding {
    int port = -1;
    std::string type;
    const Ros2Codec* ros2 = nullptr;
  };

  static std::string join(const std::vector<std::string>& v) {
    std::string s;
    for (const std::string& x : v) s += (s.empty() ? "" : " or ") + x;
    return s;
  }

  std::string where() const {
    return (files_.size() == 1 && files_[0] == path_ ? "log '" : "bag '") + path_ + "'";
  }

  // The tether types a channel can be replayed as: a JSON channel's type; for a cdr channel,
  // each registered ROS 2 form of its schema that decodes the channel's first message (an
  // rgb8 sensor_msgs/msg/Image is an Image, not a DepthImage).
  std::vector<std::string> channel_types(size_t f, const McapChannel& c) const {
    const McapSchema* schema = readers_[f]->schema_of(c);
    if (c.message_encoding != "cdr") {
      const std::string t = channel_tether_type(c, schema);
      return t.empty() ? std::vector<std::string>{} : std::vector<std::string>{t};
    }
    std::vector<std::string> all, decoding;
    const McapMessageRef* first = nullptr;
    for (const McapMessageRef& m : readers_[f]->messages())
      if (m.channel_id == c.id) {
        first = &m;
        break;
      }
    for (const auto& [type, codec] : rosbag2::ros2_readers(c, schema)) {
      if (std::find(all.begin(), all.end(), type) != all.end()) continue;
      all.push_back(type);
      if (!first) continue;
      try {
        Ros2Header h;
        codec->decode(readers_[f]->read_data(*first), &h);
        decoding.push_back(type);
      } catch (const std::exception&) {
      }
    }
    // None decodes: keep them all, so that the choice and then the decoding say what is wrong.
    return all.size() > 1 && !decoding.empty() ? decoding : all;
  }

  // Binds channel `c` of file `f` to tether type `type` (port -1 when it cannot be read so).
  Binding bind(size_t f, const McapChannel& c, const std::string& type) const {
    Binding b;
    const std::vector<std::string> types = channel_types(f, c);
    if (std::find(types.begin(), types.end(), type) == types.end()) return b;
    b.port = 0;
    b.type = type;
    if (c.message_encoding != "cdr") return b;
    const McapSchema* schema = readers_[f]->schema_of(c);
    for (const auto& [t, codec] : rosbag2::ros2_readers(c, schema))
      if (t == type) {
        b.ros2 = codec;
        break;
      }
    if (check_definitions_ && schema && schema->encoding == "ros2msg" && !schema->data.empty()) {
      const std::string diff =
          rosbag2::compare_definitions(schema->data, b.ros2->definition, schema->name);
      if (!diff.empty())
        throw std::invalid_argument(
            where() + " topic '" + c.topic + "': the file's definition of " + schema->name +
            " is not the one tether reads (" + diff + "); it was recorded with another version "
            "of that package. Set param 'check_definitions: false' to replay it anyway (its "
            "messages may then fail to decode)");
    }
    return b;
  }

  // How many leading messages (file order) go out. A cut log: all it holds. A damaged one
  // (a CRC that does not match, a record that is not what it says): only those a matching CRC
  // vouches for, as `fit` does, since any other may hold the damage; none vouched for is an
  // error unless `replay_unverified` asks for them anyway.
  size_t replayable_messages(size_t f) const {
    const McapStatus& st = readers_[f]->status();
    const size_t read = readers_[f]->messages().size();
    const std::string& file = files_[f];
    if (!st.damaged) {
      if (st.complete) return read;
      spdlog::warn("mcap_player: '{}': {}; replaying the readable part", file, st.describe(read));
      return read;
    }
    const std::string what = "damaged log: " + st.problem + "; read " + std::to_string(read) +
                             " messages up to byte " + std::to_string(st.readable_bytes) + " of " +
                             std::to_string(st.file_size);
    if (st.intact_messages >= read) {
      spdlog::warn("mcap_player: '{}': {}; a matching CRC vouches for every message read "
                   "(before the damage), replaying all {}",
                   file, what, read);
      return read;
    }
    if (replay_unverified_) {
      spdlog::warn("mcap_player: '{}': {}; replay_unverified: replaying all {}, of which {} no "
                   "CRC vouches for and any may hold the damage",
                   file, what, read, read - st.intact_messages);
      return read;
    }
    if (st.intact_messages == 0)
      throw std::runtime_error(
          "log '" + file + "': " + what + ". No CRC that matched vouches for any message (an " +
          "unchunked log has only its data section's), so any of them may hold the damage: not " +
          "replaying it. `tether log info` shows the log; replay an undamaged copy, or set " +
          "param 'replay_unverified: true' to replay the " + std::to_string(read) +
          " messages anyway");
    spdlog::warn("mcap_player: '{}': {}; replaying only the {} messages before the damage (in "
                 "chunks whose CRC matches), leaving out the other {} (param "
                 "'replay_unverified: true' replays them too)",
                 file, what, st.intact_messages, read - st.intact_messages);
    return st.intact_messages;
  }

  std::vector<std::string> topic_names() const {
    std::vector<std::string> names;
    for (const auto& r : readers_)
      for (const auto& [id, c] : r->channels())
        if (std::find(names.begin(), names.end(), c.topic) == names.end()) names.push_back(c.topic);
    return names;
  }

  std::string topic_list() const {
    std::string s;
    std::vector<std::string> seen;
    for (size_t f = 0; f < readers_.size(); ++f)
      for (const auto& [id, c] : readers_[f]->channels()) {
        if (std::find(seen.begin(), seen.end(), c.topic) != seen.end()) continue;
        seen.push_back(c.topic);
        const std::vector<std::string> types = channel_types(f, c);
        const McapSchema* schema = readers_[f]->schema_of(c);
        const std::string type =
            !types.empty() ? join(types)
                           : (schema && !schema->name.empty() ? schema->name + ", not mapped" : "?");
        s += (s.empty() ? "" : ", ") + c.topic + " (" + type + ")";
      }
    return s.empty() ? "none" : s;
  }

  // No topic named: each output takes the only channel of its type; two of one type is
  // ambiguous and must be chosen.
  void auto_select(std::array<std::string, kPorts>& chosen) const {
    for (size_t i = 0; i < kPorts; ++i) {
      std::vector<std::string> matches;
      for (size_t f = 0; f < readers_.size(); ++f)
        for (const auto& [id, c] : readers_[f]->channels()) {
          const std::vector<std::string> types = channel_types(f, c);
          if (std::find(types.begin(), types.end(), ports()[i].type) != types.end() &&
              std::find(matches.begin(), matches.end(), c.topic) == matches.end())
            matches.push_back(c.topic);
        }
      if (matches.size() > 1)
        throw std::invalid_argument(where() + " has " + std::to_string(matches.size()) + " " +
                                    ports()[i].type + " topics (" + topic_list() +
                                    "); choose one with param '" + ports()[i].name + "_topic'");
      if (matches.size() == 1) chosen[i] = matches[0];
    }
    if (std::all_of(chosen.begin(), chosen.end(), [](const std::string& s) { return s.empty(); })) {
      std::string status;
      for (const auto& r : readers_) status += "; " + r->status().describe(r->messages().size());
      throw std::invalid_argument(where() + " has no topic of a type the player sends (" +
                                  topic_list() + ")" + status);
    }
  }

  void send(Context& ctx, const Item& item) {
    const McapReader& r = *readers_[item.file];
    const McapChannel& c = r.channels().at(item.ref.channel_id);
    const Binding& b = bindings_[item.file].at(item.ref.channel_id);
    Packet pkt;
    int64_t stamp = static_cast<int64_t>(item.ref.log_time);
    try {
      const std::string data = r.read_data(item.ref);
      if (b.ros2) {
        Ros2Header h;
        pkt = b.ros2->decode(data, &h);
        if (h.has_stamp) stamp = h.stamp_ns;
      } else {
        pkt = decode_packet(b.type, data, static_cast<int64_t>(item.ref.log_time));
      }
    } catch (const CodecError& e) {
      throw std::runtime_error("log '" + files_[item.file] + "' topic '" + c.topic +
                               "', message at byte " + std::to_string(item.ref.data_offset) +
                               ": " + e.what());
    }
    ctx.set_stamp(stamp);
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
  bool check_definitions_ = true;
  std::vector<std::string> files_;
  std::vector<std::unique_ptr<McapReader>> readers_;
  std::vector<std::map<uint16_t, Binding>> bindings_;  // per file, by channel id
  std::vector<Item> queue_;
  size_t next_ = 0;
  int64_t first_steady_ns_ = -1;
  uint64_t first_log_time_ = 0;
};

}  // namespace tether::record

TETHER_PLUGIN(tether::record::McapPlayer, "mcap_player")
